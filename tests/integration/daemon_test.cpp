// fuzzynavd as a process on loopback DDS, driven by test-owned robot and operator endpoints:
// staleness, invalid samples, SIGTERM, SIGHUP reload, sd_notify and the watchdog, --check,
// fuzzynav-ctl. Each test has its own DDS domain so ctest -j2 can run them side by side.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <thread>

#include "server/transport/transport.hpp"
#include "tests/integration/daemon_fixture.hpp"
#include "tests/integration/raw_sonar_writer.hpp"
#include "tests/integration/test_clients.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/domain_ids.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::testing {
namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

TEST(Daemon, StoppedSonarMeansStopWithinStaleTimeoutPlusTwoPeriodsAndStatusSaysStale) {
  constexpr int kDomain = domains::kDaemon[0];
  TempDir dir("stale");
  auto daemon = start_daemon(dir, write_daemon_config(dir, kDomain));
  FakeRobot robot(kDomain, "stale_bot");
  Operator op(kDomain);
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon));

  const std::int64_t stale_ns = 500'000'000;  // config defaults: stale 0.5 s, period 50 ms
  const std::int64_t period_ns = 50'000'000;
  const std::int64_t last_sonar_ns = now_ns();
  robot.send_ring();
  std::int64_t stopped_ns = -1;
  wait_until(
      [&] {
        robot.send(nullptr);  // pose only: the sonar has stopped
        const CommandSample* c = robot.command();
        if (c != nullptr && c->state == RobotState::kStale) {
          stopped_ns = c->stamp_ns;  // the daemon's decision (same CLOCK_MONOTONIC as ours)
          EXPECT_EQ(c->command.linear_mps, 0.0);
          EXPECT_EQ(c->command.angular_radps, 0.0);
          EXPECT_TRUE(c->safe_stop);
          return true;
        }
        std::this_thread::sleep_for(5ms);
        return false;
      },
      5s);
  ASSERT_GE(stopped_ns, 0) << "no stale stop; daemon log:\n" << daemon->err();
  EXPECT_LE(stopped_ns - last_sonar_ns, stale_ns + 2 * period_ns);
  // Pose keeps coming while the statuses are awaited (else it turns stale too).
  std::atomic<bool> done{false};
  std::thread poses([&] {
    while (!done.load()) {
      robot.send(nullptr);
      std::this_thread::sleep_for(50ms);
    }
  });
  const auto status = op.status("stale_bot", 0, 3s);
  const auto later = status ? op.status("stale_bot", status->seq, 3s) : std::nullopt;
  done.store(true);
  poses.join();
  ASSERT_TRUE(status.has_value());
  ASSERT_TRUE(later.has_value());
  EXPECT_EQ(later->state.view(), "stale");
  EXPECT_TRUE(later->sonar_stale);
  EXPECT_FALSE(later->pose_stale);
  EXPECT_GE(later->stale_events, 1U);
}

TEST(Daemon, InvalidSampleStreamGivesSafeCommandsRisingCountersAndTheDaemonStaysUp) {
  constexpr int kDomain = domains::kDaemon[1];
  TempDir dir("invalid");
  auto daemon = start_daemon(dir, write_daemon_config(dir, kDomain));
  FakeRobot robot(kDomain, "bad_bot");
  Operator op(kDomain);
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon));

  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double kInf = std::numeric_limits<double>::infinity();
  std::uint64_t previous_invalid = 0;
  for (const double bad : {kNan, kInf, -1.0, 1e9}) {
    SonarSample s = ring("bad_bot", 0, 3.0);
    s.readings[5].range_m = bad;
    bool safe = wait_until(
        [&] {
          robot.send(&s);
          std::this_thread::sleep_for(60ms);
          const CommandSample* c = robot.command();
          return c != nullptr && c->state == RobotState::kInvalidInput && c->safe_stop &&
                 c->command.linear_mps == 0.0;
        },
        5s);
    EXPECT_TRUE(safe) << "range " << bad;
    const auto st = op.status("bad_bot", 0, 3s);
    ASSERT_TRUE(st.has_value());
    const auto newer = op.status("bad_bot", st->seq, 3s);
    ASSERT_TRUE(newer.has_value());
    EXPECT_GT(newer->invalid_samples, previous_invalid) << "range " << bad;
    previous_invalid = newer->invalid_samples;
  }
  // An empty scan is a wrong length too.
  SonarSample empty = ring("bad_bot", 0, 3.0);
  empty.reading_count = 0;
  empty.received_count = 0;
  EXPECT_TRUE(wait_until(
      [&] {
        robot.send(&empty);
        std::this_thread::sleep_for(60ms);
        const CommandSample* c = robot.command();
        return c != nullptr && c->state == RobotState::kInvalidInput;
      },
      5s));
  // More readings than the wire bound: the Transport cannot even express it; a raw DDS writer
  // can try. Fast DDS refuses to serialise past the IDL bound, so it never reaches the wire
  // (the daemon's own check of received_count is covered by the unit tests). At the bound,
  // the same raw writer is planned on: the refusal is about the size, not the writer.
  RawSonarWriter raw(kDomain, src("config/qos/fastdds_profiles.xml"));
  ASSERT_TRUE(wait_until([&] { return raw.matched(); }, 10s));
  EXPECT_FALSE(raw.write_ring("bad_bot", 300));
  EXPECT_TRUE(wait_until(
      [&] {
        robot.send(nullptr);  // a fresh pose
        EXPECT_TRUE(raw.write_ring("bad_bot", 256));
        std::this_thread::sleep_for(60ms);
        const CommandSample* c = robot.command();
        return c != nullptr && c->state == RobotState::kActive;
      },
      5s));
  EXPECT_TRUE(daemon->running());
  // Valid input again: planning resumes.
  EXPECT_TRUE(robot.drive_until(RobotState::kActive, 5s));
  EXPECT_TRUE(daemon->running());

  // Goals with a NaN or infinite coordinate or a tolerance that is not positive: each is
  // counted and refused, and the robot drives on to the goal it had, with finite commands.
  const auto before_goals = op.status("bad_bot", 0, 3s);
  ASSERT_TRUE(before_goals.has_value());
  previous_invalid = before_goals->invalid_samples;
  std::uint64_t goal_seq = 100;
  for (const core::Goal& bad : {core::Goal{kNan, 0.0, 0.3, true}, core::Goal{1.0, kInf, 0.3, true},
                                core::Goal{-kInf, kNan, 0.3, true}, core::Goal{1.0, 0.0, 0.0, true},
                                core::Goal{1.0, 0.0, -0.3, true}}) {
    GoalSample g = goal("bad_bot", 0.0, 0.0);
    g.seq = ++goal_seq;
    g.goal = bad;
    (void)robot.transport().outbox().publish(g);
    std::optional<StatusSample> counted;
    EXPECT_TRUE(wait_until(
        [&] {
          robot.send_ring();
          std::this_thread::sleep_for(60ms);
          counted = op.status("bad_bot", 0, 200ms);
          return counted.has_value() && counted->invalid_samples > previous_invalid;
        },
        5s))
        << "goal (" << bad.x_m << ", " << bad.y_m << ") tolerance " << bad.tolerance_m;
    ASSERT_TRUE(counted.has_value());
    previous_invalid = counted->invalid_samples;
    EXPECT_TRUE(counted->goal_active);
    EXPECT_TRUE(std::isfinite(counted->goal_distance_m));
    const CommandSample* c = robot.command();
    ASSERT_NE(c, nullptr);
    EXPECT_TRUE(std::isfinite(c->command.linear_mps) && std::isfinite(c->command.angular_radps));
    EXPECT_EQ(c->state, RobotState::kActive) << "the goal it had was lost";
  }
  EXPECT_TRUE(daemon->running());
}

TEST(Daemon, SigtermSendsAStopToEveryRobotThenExitsZeroAndWritesTheTimingReport) {
  constexpr int kDomain = domains::kDaemon[2];
  TempDir dir("sigterm");
  auto daemon =
      start_daemon(dir, write_daemon_config(dir, kDomain, "loop:\n  timing_report: timing.json\n"));
  FakeRobot robot(kDomain, "term_bot");
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon));
  const CommandSample* before = robot.command();
  ASSERT_NE(before, nullptr);
  EXPECT_GT(before->command.linear_mps, 0.0);
  // A timing window of about 0.5 s (20 Hz: some 10 cycles) between two SIGUSR1.
  daemon->signal(SIGUSR1);
  ASSERT_TRUE(wait_until(
      [&] { return daemon->err().find("timing window opened") != std::string::npos; }, 5s));
  EXPECT_TRUE(robot.drive_until(RobotState::kActive, 1s));
  std::this_thread::sleep_for(500ms);
  daemon->signal(SIGUSR1);
  ASSERT_TRUE(wait_until(
      [&] { return daemon->err().find("timing window closed") != std::string::npos; }, 5s));
  std::this_thread::sleep_for(200ms);  // the loop takes the mark at its next cycle's end

  daemon->signal(SIGTERM);
  const auto rc = daemon->wait_exit(10s);
  ASSERT_TRUE(rc.has_value()) << "daemon did not exit";
  EXPECT_EQ(*rc, 0) << daemon->err();
  // The stop was acknowledged before exit (reliable, waited for): it is already here.
  const CommandSample* last = robot.command();
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->state, RobotState::kShutdown);
  EXPECT_EQ(last->command.linear_mps, 0.0);
  EXPECT_EQ(last->command.angular_radps, 0.0);
  EXPECT_NE(daemon->err().find("stop requested"), std::string::npos);
  // loop.timing_report (relative to the config): every cycle's lateness and compute.
  const YAML::Node report = YAML::LoadFile(dir.file("timing.json"));
  const auto cycles = report["cycles"].as<std::uint64_t>();
  EXPECT_GT(cycles, 0U);  // the robot was driven to active: at least one cycle
  for (const char* h : {"lateness", "compute"}) {
    EXPECT_EQ(report[h]["count"].as<std::uint64_t>(), cycles) << h;
    std::uint64_t sum = 0;
    for (const YAML::Node& b : report[h]["buckets"]) {
      sum += b[1].as<std::uint64_t>();
    }
    EXPECT_EQ(sum, cycles) << h;
    EXPECT_LE(report[h]["p999_ns"].as<std::int64_t>(), report[h]["max_ns"].as<std::int64_t>());
  }
  EXPECT_GT(report["reaction"]["count"].as<std::uint64_t>(), 0U);
  const YAML::Node window = report["window"];
  ASSERT_TRUE(window.IsDefined()) << "no timing window after two SIGUSR1";
  EXPECT_FALSE(window["open"].as<bool>());
  const auto window_cycles = window["cycles"].as<std::uint64_t>();
  EXPECT_GE(window_cycles, 8U);
  EXPECT_LT(window_cycles, cycles);
  EXPECT_EQ(window["lateness"]["count"].as<std::uint64_t>(), window_cycles);
}

TEST(Daemon, SighupWithABrokenRuleFileKeepsTheOldRulesLogsAndMissesNoCycle) {
  constexpr int kDomain = domains::kDaemon[3];
  TempDir dir("sighup");
  const std::string config = write_daemon_config(dir, kDomain, "", /*copy_planner=*/true);
  auto daemon = start_daemon(dir, config);
  FakeRobot robot(kDomain, "hup_bot");
  Operator op(kDomain);
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon));
  const auto before = op.status("hup_bot", 0, 3s);
  ASSERT_TRUE(before.has_value());

  // Break every rule base the planner uses.
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "rules")) {
    std::ofstream(entry.path())
        << "Engine: broken\nInputVariable: x\n  range: 1 0\nRuleBlock:\n  rule: if nonsense\n";
  }
  daemon->signal(SIGHUP);
  ASSERT_TRUE(
      wait_until([&] { return daemon->err().find("reload failed") != std::string::npos; }, 10s))
      << daemon->err();
  // Still planning with the old rules, on every cycle. The robot keeps publishing while the
  // status is awaited: a status read after it fell silent would rightly say "stale".
  EXPECT_TRUE(robot.drive_until(RobotState::kActive, 3s));
  std::optional<StatusSample> after;
  EXPECT_TRUE(wait_until(
      [&] {
        robot.send_ring();
        after = op.status("hup_bot", before->seq, 100ms);
        return after.has_value() && after->state.view() == "active";
      },
      5s));
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(after->state.view(), "active");
  EXPECT_EQ(after->skipped_slots, before->skipped_slots) << "a cycle was missed during the reload";
  EXPECT_GT(after->cycles, before->cycles);
  EXPECT_TRUE(daemon->running());
  EXPECT_EQ(daemon->err().find("configuration swapped"), std::string::npos);
}

TEST(Daemon, SighupWithAValidConfigSwapsIt) {
  constexpr int kDomain = domains::kDaemon[4];
  TempDir dir("reload");
  const std::string config = write_daemon_config(dir, kDomain);
  auto daemon = start_daemon(dir, config);
  FakeRobot robot(kDomain, "swap_bot");
  ASSERT_TRUE(robot.wait_for_daemon()) << daemon->err();
  std::ofstream(config, std::ios::app) << "inputs:\n  sonar_stale_timeout_s: 0.8\n";
  daemon->signal(SIGHUP);
  EXPECT_TRUE(wait_until(
      [&] { return daemon->err().find("configuration swapped") != std::string::npos; }, 10s))
      << daemon->err();
  EXPECT_TRUE(daemon->running());
}

// Whether the robot's sonar may fall silent for `silence` (pose still coming every 50 ms)
// without the daemon calling it stale; the sonar resumes afterwards.
bool survives_sonar_silence(FakeRobot& robot, std::chrono::milliseconds silence) {
  bool stale = false;
  const auto end = std::chrono::steady_clock::now() + silence;
  while (std::chrono::steady_clock::now() < end) {
    robot.send(nullptr);
    std::this_thread::sleep_for(50ms);
    const CommandSample* c = robot.command();
    stale = stale || (c != nullptr && c->state == RobotState::kStale);
  }
  return !stale;
}

TEST(Daemon, SighupWithABrokenConfigFileKeepsTheOldOneAndNamesFileAndLine) {
  constexpr int kDomain = domains::kDaemon[6];
  TempDir dir("hup_yaml");
  const std::string config = write_daemon_config(dir, kDomain);
  auto daemon = start_daemon(dir, config);
  FakeRobot robot(kDomain, "yaml_bot");
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon));

  // A value out of its bounds on line 4, then YAML that does not parse.
  for (const std::string& broken : {std::string("dds:\n  domain_id: ") + std::to_string(kDomain) +
                                        "\ninputs:\n  sonar_stale_timeout_s: -3\n",
                                    std::string("inputs: [unclosed\n")}) {
    std::ofstream(config) << broken;
    const std::size_t failures_before = count_of(daemon->err(), "reload failed");
    daemon->signal(SIGHUP);
    ASSERT_TRUE(
        wait_until([&] { return count_of(daemon->err(), "reload failed") > failures_before; }, 10s))
        << daemon->err();
    EXPECT_NE(daemon->err().find("fuzzynavd.yaml:"), std::string::npos) << daemon->err();
    EXPECT_TRUE(daemon->running());
    EXPECT_TRUE(robot.drive_until(RobotState::kActive, 3s)) << "the old configuration was lost";
  }
  if (daemon->err().find("fuzzynavd.yaml:4:") == std::string::npos) {
    ADD_FAILURE() << "the out-of-bounds value's line is not named:\n" << daemon->err();
  }
  EXPECT_EQ(daemon->err().find("configuration swapped"), std::string::npos);
  // Still the old stale timeout (0.5 s), not a broken one.
  EXPECT_FALSE(survives_sonar_silence(robot, 1500ms));
}

TEST(Daemon, SighupWithARestartOnlyKeyWarnsAndAppliesTheRest) {
  constexpr int kDomain = domains::kDaemon[8];
  TempDir dir("hup_restart");
  const std::string config = write_daemon_config(dir, kDomain);
  auto daemon = start_daemon(dir, config);
  FakeRobot robot(kDomain, "restart_bot");
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon));
  // The share too is restart-only: restart_bot (FNV-1a 0x2ee2118a, even) is outside shard 1 of
  // 2, and the daemon keeps serving it.
  write_daemon_config(dir, kDomain,
                      "loop:\n  period_s: 0.02\n  deadline_budget_s: 0.015\n"
                      "robots:\n  shard: {count: 2, index: 1}\n");
  daemon->signal(SIGHUP);
  ASSERT_TRUE(wait_until(
      [&] { return daemon->err().find("takes effect at the next restart") != std::string::npos; },
      10s))
      << daemon->err();
  EXPECT_NE(daemon->err().find("loop period/budget"), std::string::npos) << daemon->err();
  EXPECT_TRUE(wait_until(
      [&] { return daemon->err().find("configuration swapped") != std::string::npos; }, 10s));
  EXPECT_NE(daemon->err().find("robots.serve/robots.shard"), std::string::npos) << daemon->err();
  EXPECT_TRUE(robot.drive_until(RobotState::kActive, 3s));
  EXPECT_TRUE(daemon->running());
}

TEST(Daemon, SighupsInARowEndWithTheLastFileAndItsValueTakesEffect) {
  constexpr int kDomain = domains::kDaemon[9];
  TempDir dir("hup_row");
  const std::string config = write_daemon_config(dir, kDomain);
  auto daemon = start_daemon(dir, config);
  FakeRobot robot(kDomain, "row_bot");
  ASSERT_NO_FATAL_FAILURE(drive_to_active(robot, *daemon));
  // Shipped: 0.5 s. A silence of 1.5 s is stale.
  EXPECT_FALSE(survives_sonar_silence(robot, 1500ms));
  ASSERT_TRUE(robot.drive_until(RobotState::kActive, 5s));

  // A first file and a SIGHUP, then the final file and two more SIGHUPs at once: those arrive
  // while the first reload runs, and the file the daemon ends with is the last one.
  write_daemon_config(dir, kDomain, "inputs:\n  sonar_stale_timeout_s: 0.8\n");
  daemon->signal(SIGHUP);
  write_daemon_config(dir, kDomain, "inputs:\n  sonar_stale_timeout_s: 3.0\n");
  daemon->signal(SIGHUP);
  daemon->signal(SIGHUP);
  // Every reload that started has ended: as many "applied" lines as reloads begun, and at
  // least two (the first, and the one that read the final file).
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string err = daemon->err();
        return count_of(err, "reload: ") >= 2 && count_of(err, " applied (planner") >= 2;
      },
      20s))
      << daemon->err();
  std::this_thread::sleep_for(500ms);  // a last coalesced reload, if one was still due
  ASSERT_TRUE(robot.drive_until(RobotState::kActive, 5s));
  EXPECT_TRUE(survives_sonar_silence(robot, 1500ms))
      << "the final file's stale timeout (3 s) did not take effect:\n"
      << daemon->err();
  EXPECT_TRUE(daemon->running());
}

// A stuck loop silencing the watchdog is fault_injection_test.cpp's SIGSTOP case.
TEST(Daemon, NotifySocketGetsReadyPeriodicWatchdogsAndStopping) {
  constexpr int kDomain = domains::kDaemon[5];
  TempDir dir("notify");
  NotifySocket sock(dir.file("notify.sock"));
  const std::string config = write_daemon_config(dir, kDomain);
  const std::int64_t start = now_ns();
  auto daemon = start_daemon(dir, config,
                             {"NOTIFY_SOCKET=" + dir.file("notify.sock"), "WATCHDOG_USEC=300000"});
  const auto messages = sock.collect(3s);
  ASSERT_FALSE(messages.empty()) << daemon->err();
  std::vector<std::int64_t> pings;
  bool ready = false;
  bool status = false;
  for (const auto& m : messages) {
    ready = ready || m.text.find("READY=1") != std::string::npos;
    status = status || m.text.find("STATUS=") != std::string::npos;
    if (m.text.find("WATCHDOG=1") != std::string::npos) {
      EXPECT_TRUE(ready) << "WATCHDOG before READY";
      pings.push_back(m.at_ns - start);
    }
  }
  EXPECT_TRUE(ready);
  EXPECT_TRUE(status);
  ASSERT_GE(pings.size(), 6U);
  for (std::size_t i = 1; i < pings.size(); ++i) {  // every ~150 ms
    EXPECT_LE(pings[i] - pings[i - 1], 400'000'000) << "pings not periodic";
  }
  daemon->signal(SIGTERM);
  const auto tail = sock.collect(2s);
  bool stopping = false;
  for (const auto& m : tail) {
    stopping = stopping || m.text.find("STOPPING=1") != std::string::npos;
  }
  EXPECT_TRUE(stopping);
  EXPECT_EQ(daemon->wait_exit(10s), 0);
}

TEST(DaemonCli, CheckExitsZeroOrSeventyEightNamingFileLineAndKey) {
  TempDir dir("check");
  const std::string good = write_daemon_config(dir, 167);
  ChildProcess ok({bin("fuzzynavd"), "--config", good, "--check"}, logs_at(dir.file("check_ok")));
  EXPECT_EQ(ok.wait_exit(30s), 0) << ok.err();
  const std::string bad = dir.file("bad.yaml");
  std::ofstream(bad) << "loop:\n  period_s: 0.05\n  deadline_budget_s: 7\n";
  ChildProcess ko({bin("fuzzynavd"), "--config", bad, "--check"}, logs_at(dir.file("check_bad")));
  EXPECT_EQ(ko.wait_exit(30s), 78);
  EXPECT_NE(ko.err().find(bad + ":3: loop.deadline_budget_s: "), std::string::npos) << ko.err();
}

TEST(DaemonCli, CtlSendsAGoalAndShowsStatus) {
  constexpr int kDomain = domains::kDaemon[7];
  TempDir dir("ctl");
  const std::string config = write_daemon_config(dir, kDomain);
  auto daemon = start_daemon(dir, config);
  FakeRobot robot(kDomain, "ctl_bot");
  ASSERT_TRUE(robot.wait_for_daemon()) << daemon->err();
  ASSERT_TRUE(robot.drive_until(RobotState::kNoGoal, 10s));
  ChildProcess goal_cmd(
      {bin("fuzzynav-ctl"), "--config", config, "goal", "ctl_bot", "4", "1", "--tolerance", "0.4"},
      logs_at(dir.file("ctl_goal")));
  ASSERT_EQ(goal_cmd.wait_exit(30s), 0) << goal_cmd.err();
  // It exited 0 only once the robot's status echoed the goal (goal_seq and stamp).
  EXPECT_NE(goal_cmd.out().find("acknowledged by fuzzynavd"), std::string::npos) << goal_cmd.out();
  EXPECT_TRUE(robot.drive_until(RobotState::kActive, 5s)) << daemon->err();
  ChildProcess status_cmd({bin("fuzzynav-ctl"), "--config", config, "status", "ctl_bot", "--json"},
                          logs_at(dir.file("ctl_status")));
  // The robot keeps streaming while the operator looks (else it would turn stale).
  wait_until(
      [&] {
        robot.send_ring();
        std::this_thread::sleep_for(50ms);
        return !status_cmd.running();
      },
      30s);
  ASSERT_EQ(status_cmd.wait_exit(1s), 0) << status_cmd.err();
  const std::string out = status_cmd.out();
  EXPECT_NE(out.find("\"robot_id\":\"ctl_bot\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"goal_active\":true"), std::string::npos) << out;
  EXPECT_NE(out.find("\"state\":\"active\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"goal_x_m\":4.000,\"goal_y_m\":1.000"), std::string::npos) << out;
  EXPECT_EQ(out.find("\"goal_seq\":0,"), std::string::npos) << out;
  EXPECT_NE(
      out.find("\"service_name\":\"fuzzynavd\",\"ownership_strength\":0,\"owner\":\"shared\""),
      std::string::npos)
      << out;
  ChildProcess table({bin("fuzzynav-ctl"), "--config", config, "status"},
                     logs_at(dir.file("ctl_table")));
  ASSERT_EQ(table.wait_exit(30s), 0) << table.err();
  EXPECT_NE(table.out().find("ctl_bot"), std::string::npos) << table.out();
}

// fuzzynav-ctl goal without a daemon: a clear message and a non-zero exit, in bounded time.
TEST(DaemonCli, CtlGoalWithoutADaemonFailsWithAMessage) {
  constexpr int kDomain = domains::kHotStandby[1];
  TempDir dir("ctl_nodaemon");
  const std::string config = write_daemon_config(dir, kDomain);
  const auto start = std::chrono::steady_clock::now();
  ChildProcess goal_cmd({bin("fuzzynav-ctl"), "--config", config, "--timeout", "2", "goal",
                         "nobody", "1", "1", "--ack-timeout", "2"},
                        logs_at(dir.file("ctl_goal")));
  const std::optional<int> rc = goal_cmd.wait_exit(20s);
  ASSERT_TRUE(rc.has_value()) << "fuzzynav-ctl goal hung";
  EXPECT_EQ(*rc, 69);
  EXPECT_NE(goal_cmd.err().find("no fuzzynavd found"), std::string::npos) << goal_cmd.err();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 15s);
}

// A goal reader that never answers (a service-role participant that publishes no status): the
// goal goes out but nothing echoes it, so fuzzynav-ctl says so and exits 75 after
// --ack-timeout; with --no-wait it exits 0 as soon as the goal is delivered.
TEST(DaemonCli, CtlGoalNotAcknowledgedExitsNonZero) {
  constexpr int kDomain = domains::kHotStandby[2];
  TempDir dir("ctl_noack");
  const std::string config = write_daemon_config(dir, kDomain);
  auto silent = server::transport::make_transport(
      client_options(server::transport::Role::kService, kDomain, "silent_service"));
  silent->start();
  const auto start = std::chrono::steady_clock::now();
  ChildProcess goal_cmd({bin("fuzzynav-ctl"), "--config", config, "--timeout", "10", "goal",
                         "quiet_bot", "2", "3", "--ack-timeout", "1.5"},
                        logs_at(dir.file("ctl_goal")));
  const std::optional<int> rc = goal_cmd.wait_exit(30s);
  ASSERT_TRUE(rc.has_value()) << "fuzzynav-ctl goal hung";
  EXPECT_EQ(*rc, 75) << goal_cmd.err();
  EXPECT_NE(goal_cmd.err().find("goal of quiet_bot not acknowledged within 1.5 s"),
            std::string::npos)
      << goal_cmd.err();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 25s);
  // The goal did reach the goal reader: only the echo was missing.
  EXPECT_TRUE(wait_until(
      [&] {
        const auto slot = silent->inbox().robots().find("quiet_bot");
        return slot && silent->inbox().latest_goal(*slot) != nullptr;
      },
      5s));
  ChildProcess no_wait({bin("fuzzynav-ctl"), "--config", config, "--timeout", "10", "goal",
                        "quiet_bot", "2", "3", "--no-wait"},
                       logs_at(dir.file("ctl_nowait")));
  EXPECT_EQ(no_wait.wait_exit(30s), 0) << no_wait.err();
  silent->stop();
}

}  // namespace
}  // namespace fuzzynav::testing
