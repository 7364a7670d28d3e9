// Fault injection on loopback DDS (issue 10), each bounded in time, domains 177-179:
// the daemon SIGSTOPped (watchdog pings stop, resume after SIGCONT), a robot whose own clock
// jumps by +-1 h (freshness is judged on the daemon's receive clock only), and a 10 kHz goal
// flood (the loop keeps its deadlines), and the simulated robot SIGKILLed mid-episode (a safe
// stop within the stale timeout, domain 180).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include "tests/integration/daemon_fixture.hpp"
#include "tests/integration/test_clients.hpp"
#include "tests/support/domain_ids.hpp"

namespace fuzzynav::testing {
namespace {

std::size_t count_pings(const std::vector<NotifySocket::Message>& messages) {
  std::size_t n = 0;
  for (const auto& m : messages) {
    n += m.text.find("WATCHDOG=1") != std::string::npos ? 1 : 0;
  }
  return n;
}

TEST(FaultInjection, SigstoppedDaemonSendsNoWatchdogPingsAndResumesAfterSigcont) {
  constexpr int kDomain = domains::kFaultInjection[0];
  TempDir dir("sigstop");
  NotifySocket sock(dir.file("notify.sock"));
  auto daemon = start_daemon(dir, write_daemon_config(dir, kDomain),
                             {"NOTIFY_SOCKET=" + dir.file("notify.sock"), "WATCHDOG_USEC=300000"});
  ASSERT_GE(count_pings(sock.collect(2s)), 3U) << daemon->err();
  daemon->signal(SIGSTOP);
  std::this_thread::sleep_for(100ms);  // a ping already in the socket buffer is not news
  (void)sock.collect(100ms);
  EXPECT_EQ(count_pings(sock.collect(1500ms)), 0U) << "pings while stopped";
  daemon->signal(SIGCONT);
  EXPECT_GE(count_pings(sock.collect(1500ms)), 2U) << "no pings after SIGCONT";
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_exit(10s), 0) << daemon->err();
}

TEST(FaultInjection, RobotStampsJumpingAnHourNeitherStaleNorFreshenTheRobot) {
  constexpr int kDomain = domains::kFaultInjection[1];
  TempDir dir("stamps");
  auto daemon = start_daemon(dir, write_daemon_config(dir, kDomain));
  FakeRobot robot(kDomain, "clock_bot");
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon, 50.0));
  constexpr std::int64_t kHourNs = 3'600'000'000'000;
  int not_active = 0;
  int seen = 0;
  std::uint64_t last_seq = 0;
  for (int i = 0; i < 40; ++i) {  // 2 s at 20 Hz, stamps an hour ahead, then an hour behind
    SonarSample s = ring("clock_bot", robot.seq() + 1, 3.0);
    s.stamp_ns += (i % 2 == 0 ? 1 : -1) * kHourNs;
    robot.send(&s);
    std::this_thread::sleep_for(50ms);
    if (const CommandSample* c = robot.command(); c != nullptr && c->seq != last_seq) {
      last_seq = c->seq;
      ++seen;
      not_active += c->state == RobotState::kActive ? 0 : 1;
    }
  }
  EXPECT_GT(seen, 10);
  EXPECT_EQ(not_active, 0) << "a jumping sender clock changed the verdict\n" << daemon->err();
  // Stamps an hour in the future do not keep a silent robot fresh: stale within the timeout,
  // two periods and 200 ms for the daemon's wake-up on a loaded machine (a robot kept fresh by
  // its stamps would never be stale: the wait fails).
  const std::int64_t last_ns = now_ns();
  std::int64_t stale_at_ns = -1;
  wait_until(
      [&] {
        const CommandSample* c = robot.command();
        if (c != nullptr && c->state == RobotState::kStale) {
          stale_at_ns = c->stamp_ns;
          return true;
        }
        return false;
      },
      3s);
  ASSERT_GE(stale_at_ns, 0) << daemon->err();
  EXPECT_LE(stale_at_ns - last_ns, 500'000'000 + 2 * 50'000'000 + 200'000'000);
  EXPECT_EQ(daemon->err().find("invalid"), std::string::npos) << daemon->err();
}

TEST(FaultInjection, TenKilohertzGoalFloodKeepsTheLoopOnItsDeadlines) {
  constexpr int kDomain = domains::kFaultInjection[2];
  TempDir dir("goalflood");
  NotifySocket sock(dir.file("notify.sock"));
  auto daemon = start_daemon(dir, write_daemon_config(dir, kDomain),
                             {"NOTIFY_SOCKET=" + dir.file("notify.sock")});
  FakeRobot robot(kDomain, "flood_bot");
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon, 50.0));
  const long overruns_before = status_figure(sock.collect(1200ms), "overruns");
  ASSERT_GE(overruns_before, 0);
  // 20,000 goals at up to 10 kHz from an operator of its own (as a separate process would), the
  // robot driving at 20 Hz meanwhile. A fixed count, not a time window: a loaded machine sends
  // them more slowly, never fewer (bounded at 20 s).
  auto flooder = server::transport::make_transport(
      client_options(server::transport::Role::kOperator, kDomain, "it_goal_flood"));
  flooder->start();
  ASSERT_TRUE(wait_until([&] { return flooder->matched(Topic::kGoal) > 0; }, 10s));
  const auto start = std::chrono::steady_clock::now();
  int sent = 0;
  int not_active = 0;
  int commands = 0;
  std::uint64_t last_seq = 0;
  constexpr int kGoals = 20'000;
  for (int i = 0; i < kGoals && std::chrono::steady_clock::now() - start < 20s; ++i) {
    (void)flooder->outbox().publish(goal("flood_bot", 50.0 + 0.001 * (i % 100), 0.0));
    ++sent;
    if (i % 500 == 0) {
      robot.send_ring();
      if (const CommandSample* c = robot.command(); c != nullptr && c->seq != last_seq) {
        last_seq = c->seq;
        ++commands;
        not_active += c->state == RobotState::kActive ? 0 : 1;
      }
    }
    std::this_thread::sleep_until(start + std::chrono::microseconds(100 * (i + 1)));
  }
  const double flood_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  flooder->stop();
  const auto messages = sock.collect(1200ms);
  const long overruns_after = status_figure(messages, "overruns");
  // Not asserted (a known limitation, see server/README.md): on this 2-core machine the flood
  // can delay the robot's best-effort sonar past the stale timeout; the loop still commands it.
  std::printf(
      "goal flood: %d goals in %.2f s; overruns %ld -> %ld; robot commands %d, %d not active\n",
      sent, flood_s, overruns_before, overruns_after, commands, not_active);
  EXPECT_EQ(sent, kGoals);
  // A loop driven by the flood would overrun most of its 20 Hz cycles; one or two overruns
  // are what a loaded 2-core machine gives any SCHED_OTHER thread now and then.
  const long cycles = static_cast<long>(flood_s * 20.0) + 1;
  EXPECT_LE(overruns_after - overruns_before, std::max(2L, cycles / 20)) << cycles << " cycles\n"
                                                                         << daemon->err();
  EXPECT_GT(commands, 10) << daemon->err();
  // The loop's own lateness, as published in the robot's status, stays within the period.
  Operator op(kDomain);
  const auto status = op.status("flood_bot", 0, 3s);
  ASSERT_TRUE(status.has_value());
  EXPECT_LT(status->lateness.p99_us, 50'000.0);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_exit(10s), 0) << daemon->err();
}

TEST(FaultInjection, SimKilledMidEpisodeIsStoppedWithinTheStaleTimeout) {
  constexpr int kDomain = domains::kFaultInjection[3];
  TempDir dir("simkill");
  const std::string config = write_daemon_config(dir, kDomain);
  auto daemon = start_daemon(dir, config);
  // Listens to the commands for the sim's robot id; publishes nothing itself.
  FakeRobot observer(kDomain, "doomed");
  ASSERT_TRUE(observer.wait_for_daemon()) << daemon->err();
  ChildProcess sim({bin("fuzzynav-sim"), "run", "--world", src("config/worlds/corridor_bend.txt"),
                    "--link", "dds", "--robot-id", "doomed"},
                   logs_at(dir.file("sim")), {"FUZZYNAV_DAEMON_CONFIG=" + config});
  // Mid-episode: the daemon is driving the robot (moving commands for a while).
  int moving = 0;
  ASSERT_TRUE(wait_until(
      [&] {
        const CommandSample* c = observer.command();
        moving += c != nullptr && c->state == RobotState::kActive && c->command.linear_mps > 0.0;
        std::this_thread::sleep_for(50ms);
        return moving >= 20;
      },
      30s))
      << "the episode never got going\n"
      << sim.err() << daemon->err();
  sim.signal(SIGKILL);
  const std::int64_t killed_ns = now_ns();
  std::int64_t stopped_at_ns = -1;
  const CommandSample* stop = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        const CommandSample* c = observer.command();
        if (c != nullptr && c->state == RobotState::kStale) {
          stopped_at_ns = c->stamp_ns;  // the daemon's own decision time (same clock)
          stop = c;
          return true;
        }
        return false;
      },
      5s))
      << daemon->err();
  EXPECT_TRUE(stop->safe_stop);
  EXPECT_EQ(stop->command.linear_mps, 0.0);
  EXPECT_EQ(stop->command.angular_radps, 0.0);
  std::printf("sim killed: stale stop %.0f ms after the kill\n", (stopped_at_ns - killed_ns) / 1e6);
  // sonar_stale_timeout_s (0.5 s) after the last scan, plus two 50 ms periods and 300 ms for
  // the daemon's wake-up on a loaded 2-core machine or in a sanitizer build (measured quiet:
  // 467 ms). A daemon that never judged the robot stale fails the wait above.
  EXPECT_LE(stopped_at_ns - killed_ns, 500'000'000 + 2 * 50'000'000 + 300'000'000) << daemon->err();
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_exit(10s), 0) << daemon->err();
}

}  // namespace
}  // namespace fuzzynav::testing
