// A scan that really reaches the wire with more readings than the IDL bound (256), sent by a
// raw Cyclone DDS writer (raw_sonar_writer_cyclonedds.hpp), and fuzzynavd's answer on each
// backend: the daemon stays up, another robot is planned on throughout, the oversized robot
// gets a clear, counted verdict and is never planned on with the oversized scan; at the bound,
// the same writer is planned on again. (Fast DDS' own serialiser refuses to send past the
// bound: daemon_test.cpp.)
//
// What happens, found by running it (Fast DDS 2.9.1 and Cyclone DDS 0.10.2, Debian 12): on
// neither backend does the scan reach the daemon's code. The middleware of the daemon's sonar
// reader drops it on receipt, and says so in its own log:
// - Fast DDS: the reader history's payloads are sized for the bounded type (16483 bytes), so
//   the 19240-byte sample "is larger than the history payload size ... and cannot be resized"
//   (an RTPS_READER_HISTORY error on stdout);
// - Cyclone DDS: its deserialiser checks the sequence against the descriptor's bound (256) and
//   fails: "deserialization fuzzynav/sonar/fuzzynav::msg::SonarScan failed" (a warning on
//   stderr).
// So for the daemon the robot's sonar simply stops: it goes Stale (safe stop, status "stale",
// sonar_stale, stale_events +1) and its sonar reader misses its deadline (deadline_missed
// rises), while invalid_samples stays where it was: no sample was seen, so none is called
// invalid. The daemon's own oversize check (received_count > bound: InvalidInput and
// invalid_samples) is the second line for a middleware that would deliver it; the unit tests
// cover it (tests/server/input_validation_test.cpp, tests/transport/fastdds_wire_test.cpp).
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "server/transport/transport.hpp"
#include "tests/integration/daemon_fixture.hpp"
#include "tests/integration/raw_sonar_writer_cyclonedds.hpp"
#include "tests/integration/test_clients.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/domain_ids.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::testing {
namespace {

constexpr std::size_t kOversized = 300;
constexpr std::size_t kAtBound = 256;

struct Backend {
  std::string name;
  int domain;
  bool log_on_stdout;       // where the daemon's middleware logs the drop
  std::string drop_logged;  // what it logs, once per dropped scan
};

void PrintTo(const Backend& b, std::ostream* os) {
  *os << b.name << " daemon";
}

// fuzzynavd.yaml with the daemon on `backend` (write_daemon_config knows Fast DDS only).
std::string write_config(const TempDir& dir, const Backend& backend) {
  const std::string path = dir.file("fuzzynavd.yaml");
  std::ofstream(path) << "planner:\n  config: " << src("config/planner.yaml") << "\n"
                      << "dds:\n  domain_id: " << backend.domain << "\n  backend: " << backend.name
                      << "\n  fastdds_profiles: " << src("config/qos/fastdds_profiles.xml")
                      << "\n  cyclonedds_config: " << src("config/qos/cyclonedds.xml") << "\n";
  return path;
}

std::string backend_name(const ::testing::TestParamInfo<Backend>& p) {
  return p.param.name;
}

class OversizedScan : public ::testing::TestWithParam<Backend> {};

TEST_P(OversizedScan, FromACycloneWriterIsRefusedCountedAndTheDaemonServesTheOthers) {
  const Backend& backend = GetParam();
  TempDir dir("oversized_" + backend.name);
  auto daemon = start_daemon(dir, write_config(dir, backend));
  FakeRobot good(backend.domain, "good_bot");  // planned on throughout
  FakeRobot big(backend.domain, "big_bot");    // poses and goal of the oversized robot
  Operator op(backend.domain);
  ASSERT_NO_FATAL_FAILURE(drive_to_active(good, *daemon));
  ASSERT_TRUE(big.wait_for_daemon()) << daemon->err();
  big.send_goal(5.0, 0.0);

  // Both robots' Fast DDS inputs at 10 Hz from here on; every command of good_bot seen once it
  // is Active must be Active too.
  std::atomic<bool> done{false};
  std::atomic<int> good_commands{0};
  std::atomic<int> good_not_active{0};
  std::thread driver([&] {
    while (!done.load()) {
      good.send_ring();
      big.send(nullptr);  // a pose only: big_bot's scans come from the raw writer
      std::this_thread::sleep_for(100ms);
      const CommandSample* c = good.command();
      ++good_commands;
      if (c == nullptr || c->state != RobotState::kActive) {
        ++good_not_active;
      }
    }
  });
  struct StopDriver {
    std::atomic<bool>& done;
    std::thread& t;
    void operator()() {
      done.store(true);
      if (t.joinable()) {
        t.join();
      }
    }
    ~StopDriver() { (*this)(); }
  } stop_driver{done, driver};

  RawCycloneSonarWriter raw(backend.domain, src("config/qos/cyclonedds.xml"), 512);
  ASSERT_TRUE(wait_until([&] { return raw.matched() > 0; }, 10s)) << daemon->err();
  // At the bound first: the raw writer is planned on like any robot.
  auto active_at_bound = [&] {
    return wait_until(
        [&] {
          EXPECT_TRUE(raw.write_ring("big_bot", kAtBound));
          std::this_thread::sleep_for(60ms);
          const CommandSample* c = big.command();
          return c != nullptr && c->state == RobotState::kActive && c->sonar_seq == raw.last_seq();
        },
        5s);
  };
  ASSERT_TRUE(active_at_bound()) << daemon->err();
  // The counters before: a status from Active, while scans at the bound keep it fresh.
  std::optional<StatusSample> before;
  ASSERT_TRUE(wait_until(
      [&] {
        EXPECT_TRUE(raw.write_ring("big_bot", kAtBound));
        std::this_thread::sleep_for(60ms);
        before = op.status("big_bot", 0, 50ms);
        return before.has_value() && before->state.view() == "active";
      },
      5s));

  // 300 readings, on the wire: the raised bound lets Cyclone serialise them. Cyclone's writer
  // enforces the descriptor's bound (dds_write of 300 readings with the generated descriptor
  // returns BAD_PARAMETER), as it does past the raised one:
  EXPECT_FALSE(raw.write_ring("big_bot", 600));
  const std::uint64_t first_oversized = raw.last_seq() + 1;
  std::optional<StatusSample> verdict;
  int planned_on_oversized = 0;
  const int good_before = good_commands.load();
  const bool refused = wait_until(
      [&] {
        EXPECT_TRUE(raw.write_ring("big_bot", kOversized));
        std::this_thread::sleep_for(60ms);
        const CommandSample* c = big.command();
        if (c != nullptr && c->state == RobotState::kActive && c->sonar_seq >= first_oversized) {
          ++planned_on_oversized;
        }
        return c != nullptr && c->state != RobotState::kActive;
      },
      5s);
  ASSERT_TRUE(refused) << daemon->err();
  const CommandSample* c = big.command();
  ASSERT_NE(c, nullptr);
  // A status after the verdict that also shows the deadline the daemon's sonar reader missed.
  EXPECT_TRUE(wait_until(
      [&] {
        EXPECT_TRUE(raw.write_ring("big_bot", kOversized));
        verdict = op.status("big_bot", before->seq, 100ms);
        return verdict.has_value() && verdict->state.view() != "active" &&
               verdict->deadline_missed > before->deadline_missed;
      },
      5s));
  ASSERT_TRUE(verdict.has_value());
  std::printf(
      "[ %s daemon ] %zu readings: state '%s', sonar_stale %d, stale_events %llu -> %llu, "
      "deadline_missed %llu -> %llu, invalid_samples %llu -> %llu, last_error '%s'\n",
      backend.name.c_str(), kOversized, verdict->state.c_str(), verdict->sonar_stale,
      static_cast<unsigned long long>(before->stale_events),
      static_cast<unsigned long long>(verdict->stale_events),
      static_cast<unsigned long long>(before->deadline_missed),
      static_cast<unsigned long long>(verdict->deadline_missed),
      static_cast<unsigned long long>(before->invalid_samples),
      static_cast<unsigned long long>(verdict->invalid_samples), verdict->last_error.c_str());
  // Dropped by the middleware (see the top): Stale, never Active on an oversized scan.
  EXPECT_EQ(planned_on_oversized, 0);
  EXPECT_EQ(c->state, RobotState::kStale);
  EXPECT_LT(c->sonar_seq, first_oversized);
  EXPECT_TRUE(c->safe_stop);
  EXPECT_EQ(c->command.linear_mps, 0.0);
  EXPECT_EQ(c->command.angular_radps, 0.0);
  EXPECT_EQ(verdict->state.view(), "stale");
  EXPECT_TRUE(verdict->sonar_stale);
  EXPECT_FALSE(verdict->pose_stale);
  EXPECT_EQ(verdict->stale_events, before->stale_events + 1);
  EXPECT_GT(verdict->deadline_missed, before->deadline_missed);
  EXPECT_EQ(verdict->invalid_samples, before->invalid_samples);
  EXPECT_TRUE(daemon->running());
  EXPECT_GT(good_commands.load(), good_before);

  // At the bound again, from the same writer: planned on, so the refusal was about the size.
  EXPECT_TRUE(active_at_bound()) << daemon->err();
  EXPECT_TRUE(daemon->running());
  stop_driver();
  EXPECT_GT(good_commands.load(), 0);
  EXPECT_EQ(good_not_active.load(), 0) << "good_bot was not planned on in every cycle seen";

  // The middleware's log, complete once the daemon has exited (Fast DDS' stdout is buffered
  // into the file): the scans were on the wire and dropped on receipt, not lost on the way.
  EXPECT_EQ(daemon->stop(SIGTERM, 5s), 0);
  const std::string log = backend.log_on_stdout ? daemon->out() : daemon->err();
  EXPECT_NE(log.find(backend.drop_logged), std::string::npos) << log;
}

INSTANTIATE_TEST_SUITE_P(
    Daemon, OversizedScan,
    ::testing::Values(Backend{"fastdds", domains::kOversizedScan[0], true,
                              "larger than the history payload size"},
                      Backend{"cyclonedds", domains::kOversizedScan[1], false,
                              "deserialization fuzzynav/sonar/fuzzynav::msg::SonarScan "
                              "failed"}),
    backend_name);

}  // namespace
}  // namespace fuzzynav::testing
