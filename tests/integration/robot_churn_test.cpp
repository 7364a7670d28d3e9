// 10,000 distinct robot ids through the real Fast DDS transport on loopback (each id sends one
// scan and is unregistered, as a robot that came and went) while one live robot keeps driving:
// the daemon's memory stays bounded, its slots are recycled (expiry and eviction counted in the
// sd_notify STATUS line and logged) and the live robot is served throughout. Domain 176.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include "tests/integration/daemon_fixture.hpp"
#include "tests/integration/raw_sonar_writer.hpp"
#include "tests/integration/test_clients.hpp"
#include "tests/support/domain_ids.hpp"

namespace fuzzynav::testing {
namespace {

long vm_rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      return std::stol(line.substr(6));
    }
  }
  return -1;
}

TEST(DaemonRobotChurn, TenThousandIdsKeepMemoryBoundedRecycleSlotsAndTheLiveRobotIsServed) {
  constexpr int kDomain = domains::kRobotChurn[0];
  constexpr int kIds = 10'000;
  TempDir dir("churn");
  NotifySocket sock(dir.file("notify.sock"));
  const std::string config = write_daemon_config(dir, kDomain,
                                                 "loop:\n  period_s: 0.01\n"
                                                 "  deadline_budget_s: 0.008\n"
                                                 // 12 driver periods of slack: a loaded
                                                 // 2-core CI machine stalls the live robot's
                                                 // thread for 100 ms now and then
                                                 "inputs:\n  sonar_stale_timeout_s: 0.25\n"
                                                 "  pose_stale_timeout_s: 0.25\n"
                                                 "robots:\n  max_robots: 16\n"
                                                 "  expire_timeout_s: 0.6\n");
  auto daemon = start_daemon(dir, config, {"NOTIFY_SOCKET=" + dir.file("notify.sock")});
  FakeRobot robot(kDomain, "live_bot");
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon, 50.0));
  RawSonarWriter flood(kDomain, src("config/qos/fastdds_profiles.xml"));
  ASSERT_TRUE(wait_until([&] { return flood.matched(); }, 10s));

  // The live robot drives at 50 Hz from its own thread; we watch every command it gets. A
  // command that is not "active" fails the test unless the driver itself was held up: a gap
  // of more than 100 ms between its sends (a stalled test thread on a loaded 2-core machine)
  // within the stale timeout before it explains a stale verdict, which is then counted apart.
  constexpr auto kStale = 250ms;
  constexpr auto kStall = 100ms;
  std::atomic<bool> done{false};
  std::atomic<int> not_active{0};
  std::atomic<int> not_active_after_stall{0};
  std::atomic<int> commands{0};
  std::atomic<std::int64_t> longest_gap_ms{0};
  std::thread driver([&] {
    std::uint64_t last_seq = 0;
    auto last_send = std::chrono::steady_clock::now();
    auto last_stall_end = last_send - 10s;
    while (!done.load()) {
      robot.send_ring();
      const auto now = std::chrono::steady_clock::now();
      const auto gap = now - last_send;
      last_send = now;
      if (gap > kStall) {
        last_stall_end = now;
      }
      longest_gap_ms = std::max<std::int64_t>(
          longest_gap_ms.load(),
          std::chrono::duration_cast<std::chrono::milliseconds>(gap).count());
      std::this_thread::sleep_for(20ms);
      if (const CommandSample* c = robot.command(); c != nullptr && c->seq != last_seq) {
        last_seq = c->seq;
        ++commands;
        if (c->state != RobotState::kActive) {
          ++(std::chrono::steady_clock::now() - last_stall_end < kStale + kStall
                 ? not_active_after_stall
                 : not_active);
        }
      }
    }
  });
  std::this_thread::sleep_for(500ms);  // warm: DDS and the daemon at their working size
  const long rss_before_kb = vm_rss_kb(daemon->pid());
  const int commands_before = commands.load();
  for (int i = 0; i < kIds; ++i) {
    flood.write_ring("churn_" + std::to_string(i), 16, /*unregister=*/true);
    if (i % 50 == 49) {
      std::this_thread::sleep_for(10ms);  // ~5,000 ids/s: best effort must not drop them all
    }
  }
  std::this_thread::sleep_for(1s);  // the last ones expire (0.3 s)
  const long rss_after_kb = vm_rss_kb(daemon->pid());
  const std::string log = daemon->err();  // before the live robot stops (it then expires too)
  done.store(true);
  driver.join();
  const auto messages = sock.collect(1500ms);
  std::printf(
      "daemon VmRSS %ld kB before, %ld kB after %d ids; live robot: %d commands during, "
      "%d not active (%d more right after a driver stall; longest gap between its sends %lld ms)\n",
      rss_before_kb, rss_after_kb, kIds, commands.load() - commands_before, not_active.load(),
      not_active_after_stall.load(), static_cast<long long>(longest_gap_ms.load()));
  const long expired = status_figure(messages, "robots expired");
  const long evicted = status_figure(messages, "evicted");
  const long refused = status_figure(messages, "refused");
  std::printf("STATUS: robots expired %ld, evicted %ld, refused %ld\n", expired, evicted, refused);

  EXPECT_GT(rss_before_kb, 0);
  EXPECT_LT(rss_after_kb - rss_before_kb, 16 * 1024) << "daemon memory grew with the id churn";
  EXPECT_EQ(not_active.load(), 0) << "the live robot was stopped during the churn, though its "
                                     "driver kept sending";
  EXPECT_GT(commands.load() - commands_before, 50);
  EXPECT_GT(expired + evicted, 100) << daemon->err();
  EXPECT_NE(log.find("robot expired"), std::string::npos);
  EXPECT_NE(log.find("churn_"), std::string::npos);  // the log names the robots it forgot
  EXPECT_EQ(log.find("live_bot: robot expired"), std::string::npos);
  EXPECT_EQ(log.find("live_bot: robot evicted"), std::string::npos);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_exit(10s), 0);
}

}  // namespace
}  // namespace fuzzynav::testing
