// fuzzynavd with loop.trigger: event on loopback DDS: each scan is answered by a cycle of its
// own instead of waiting for the next period slot, and the period still acts as the watchdog
// (a robot whose sonar stops is stopped as stale). Domain 175.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "tests/integration/daemon_fixture.hpp"
#include "tests/integration/test_clients.hpp"
#include "tests/support/domain_ids.hpp"

namespace fuzzynav::testing {
namespace {

TEST(DaemonEventMode, EachScanIsAnsweredAtOnceAndTheWatchdogStillStopsAStaleRobot) {
  constexpr int kDomain = domains::kEventMode[0];
  constexpr std::int64_t kPeriodNs = 1'000'000'000;
  constexpr std::int64_t kStaleNs = 2'000'000'000;
  TempDir dir("event");
  // A 1 s period: periodic slots would answer a scan after 0.5 s on average.
  const std::string config = write_daemon_config(dir, kDomain,
                                                 "loop:\n  trigger: event\n  period_s: 1.0\n"
                                                 "  deadline_budget_s: 0.5\n"
                                                 "inputs:\n  sonar_stale_timeout_s: 2.0\n"
                                                 "  pose_stale_timeout_s: 2.0\n");
  auto daemon = start_daemon(dir, config);
  FakeRobot robot(kDomain, "event_bot");
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon));

  constexpr int kScans = 20;
  std::vector<std::int64_t> reaction_ns;
  for (int i = 0; i < kScans; ++i) {
    robot.send_ring();
    const std::uint64_t seq = robot.seq();
    const std::int64_t sent_ns = now_ns();
    std::int64_t answered_ns = -1;
    // Polled every 100 us (wait_until() polls every 10 ms: too coarse for this).
    while (answered_ns < 0 && now_ns() - sent_ns < 2'000'000'000) {
      const CommandSample* c = robot.command();
      if (c != nullptr && c->sonar_seq == seq) {
        answered_ns = now_ns();
      } else {
        std::this_thread::sleep_for(100us);
      }
    }
    if (answered_ns >= 0) {
      reaction_ns.push_back(answered_ns - sent_ns);
    }
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(reaction_ns.size(), static_cast<std::size_t>(kScans)) << daemon->err();
  std::sort(reaction_ns.begin(), reaction_ns.end());
  std::printf(
      "event mode, scan -> command over DDS (polled at 100 us): median %.0f us, max %.0f us\n",
      static_cast<double>(reaction_ns[kScans / 2]) / 1e3,
      static_cast<double>(reaction_ns.back()) / 1e3);
  // Functional, not a benchmark: a slot-bound answer would have a median near period / 2.
  EXPECT_LT(reaction_ns[kScans / 2], kPeriodNs / 4)
      << "median scan -> command " << reaction_ns[kScans / 2] / 1000 << " us";
  EXPECT_NE(daemon->err().find("event-triggered"), std::string::npos) << daemon->err();

  // Silence: only the watchdog cycles can notice, within stale timeout + one period.
  const std::int64_t last_sonar_ns = now_ns();
  std::int64_t stopped_ns = -1;
  wait_until(
      [&] {
        const CommandSample* c = robot.command();
        if (c != nullptr && c->state == RobotState::kStale) {
          stopped_ns = c->stamp_ns;  // the daemon's decision (same CLOCK_MONOTONIC as ours)
          EXPECT_TRUE(c->safe_stop);
          EXPECT_EQ(c->command.linear_mps, 0.0);
          return true;
        }
        return false;
      },
      std::chrono::milliseconds((kStaleNs + 3 * kPeriodNs) / 1'000'000));
  ASSERT_GE(stopped_ns, 0) << daemon->err();
  EXPECT_LE(stopped_ns - last_sonar_ns, kStaleNs + 2 * kPeriodNs);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_exit(10s), 0) << daemon->err();
}

}  // namespace
}  // namespace fuzzynav::testing
