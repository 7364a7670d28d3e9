// Operators bound to their robots (dds.security.bind_robots): goals and status travel in each
// robot's partition, and an operator identity's permissions grant only its robots' partitions.
// `operator` is bound to robot1 and robot2, `operator2` to robot2 only; here operator2 is the
// intruder that tries to set robot1's goal and read robot1's status:
//   (a) with its own honest config (robots: [robot2]): fuzzynav-ctl refuses robot1, and a goal
//       keyed robot1 sent through its robot2 writer is refused by the daemon (identity
//       mismatch, counted and logged);
//   (b) with a config naming robot1: its own stack refuses the goal writer and the status
//       reader in partition robot1, so it never starts.
// Throughout, robot1's status keeps the bound operator's goal (its goal_seq and x), while
// operator2's goal for robot2 and operator's goal for robot1 are acknowledged. fuzzynavd and
// fuzzynav-ctl run as processes, one participant each; this process holds one at a time (a
// refused reader, then the forger). No mixed pairing: a Fast DDS operator2 never authenticates
// with a Cyclone DDS fuzzynavd (README "Security", mixed vendors).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/security/secure_fixture.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::testing {
namespace {

using namespace std::chrono_literals;
using server::transport::Role;
using server::transport::Topic;

constexpr double kOperatorGoalX = 10.0;  // operator's goal for robot1
constexpr double kIntruderGoalX = 5.0;   // operator2's goal for robot2
constexpr double kForgedGoalX = -50.0;   // operator2's goal for robot1, never taken

struct Pairing {
  const char* daemon;
  const char* clients;  // fuzzynav-ctl and the forger in this process
  int domain;
};
void PrintTo(const Pairing& p, std::ostream* os) {
  *os << p.daemon << " daemon, " << p.clients << " clients";
}

// What fuzzynav-ctl said and how it ended (rc -1: it hung and was killed).
struct Ctl {
  int rc = -1;
  std::string out;
  std::string err;
};

// A robot's fields in one `fuzzynav-ctl status --json` line; nullopt when no line is its.
struct GoalEcho {
  unsigned long long goal_seq = 0;
  double goal_x_m = 0.0;
};
// The number after `"key":` in a JSON line (fuzzynav-ctl writes no spaces there); nullopt when
// the key is not in it.
std::optional<double> json_number(const std::string& line, const std::string& key) {
  const std::string tag = "\"" + key + "\":";
  const std::size_t at = line.find(tag);
  if (at == std::string::npos) {
    return std::nullopt;
  }
  const char* begin = line.c_str() + at + tag.size();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin) {
    return std::nullopt;
  }
  return v;
}

std::optional<GoalEcho> goal_echo(const std::string& json_lines, const std::string& robot) {
  std::istringstream in(json_lines);
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"robot_id\":\"" + robot + "\"") == std::string::npos) {
      continue;
    }
    const std::optional<double> seq = json_number(line, "goal_seq");
    const std::optional<double> x = json_number(line, "goal_x_m");
    if (seq && x && *seq >= 0.0) {
      return GoalEcho{static_cast<unsigned long long>(*seq), *x};
    }
  }
  return std::nullopt;
}

class OperatorBinding : public ::testing::TestWithParam<Pairing> {
 protected:
  // fuzzynav-ctl --config <config> ARGS..., bounded.
  Ctl ctl(const std::string& config, const std::vector<std::string>& args, const std::string& tag) {
    std::vector<std::string> argv = {bin("fuzzynav-ctl"), "--config", config};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess p(argv, logs_at(dir_->file("ctl_" + tag)));
    Ctl c;
    c.rc = p.wait_exit(45s).value_or(-1);
    c.out = p.out();
    c.err = p.err();
    return c;
  }
  // The operator's view of both robots' goals (status --json, one line per robot).
  std::string statuses(const std::string& tag) {
    const Ctl c = ctl(operator_, {"status", "--json", "--timeout", "20"}, tag);
    EXPECT_EQ(c.rc, 0) << c.err;
    return c.out;
  }
  std::string operator_config(const std::string& file, const std::string& identity,
                              const std::string& robots) {
    return write_file(*dir_, file,
                      secure_dds_section(GetParam().clients, GetParam().domain, identity,
                                         "    robots: " + robots + "\n"));
  }

  void SetUp() override {
    dir_ = std::make_unique<TempDir>(std::string("operator_binding_") + GetParam().daemon + "_" +
                                     GetParam().clients);
    // Goal-only robots: they must not expire during the test (no sonar, no pose).
    const std::string daemon_config =
        write_file(*dir_, "fuzzynavd.yaml",
                   "planner:\n  config: " + src("config/planner.yaml") +
                       "\nloop:\n  status_rate_hz: 5\nrobots:\n  expire_timeout_s: 120\n" +
                       secure_dds_section(GetParam().daemon, GetParam().domain, "fuzzynavd",
                                          "    robots: [robot1, robot2]\n"));
    daemon_ = start_daemon(*dir_, daemon_config);
    operator_ = operator_config("operator.yaml", "operator", "[robot1, robot2]");
    intruder_ = operator_config("operator2.yaml", "operator2", "[robot2]");
    forced_ = operator_config("operator2_robot1.yaml", "operator2", "[robot1]");
  }
  void TearDown() override {
    if (daemon_) {
      daemon_->signal(SIGTERM);
      EXPECT_EQ(daemon_->wait_exit(10s), 0) << daemon_->err();
    }
  }

  std::unique_ptr<TempDir> dir_;
  std::unique_ptr<ChildProcess> daemon_;
  std::string operator_;
  std::string intruder_;
  std::string forced_;
};

TEST_P(OperatorBinding, AnOperatorSetsGoalsAndReadsStatusOnlyForItsRobots) {
  auto goal = [&](const std::string& config, const std::string& robot, double x_m,
                  const std::string& tag) {
    return ctl(config,
               {"goal", robot, std::to_string(x_m), "0", "--timeout", "30", "--ack-timeout", "10"},
               tag);
  };
  // The bound operator's goal for robot1 and the intruder's for its own robot2 (at once).
  Ctl op_goal;
  std::thread op_thread([&] { op_goal = goal(operator_, "robot1", kOperatorGoalX, "op_goal"); });
  const Ctl own_goal = goal(intruder_, "robot2", kIntruderGoalX, "intruder_goal_robot2");
  op_thread.join();
  ASSERT_EQ(op_goal.rc, 0) << op_goal.err << "\ndaemon:\n" << daemon_->err();
  ASSERT_EQ(own_goal.rc, 0) << own_goal.err << "\ndaemon:\n" << daemon_->err();
  const std::string before = statuses("status_before");
  const auto robot1_before = goal_echo(before, "robot1");
  ASSERT_TRUE(robot1_before.has_value()) << before;
  EXPECT_DOUBLE_EQ(robot1_before->goal_x_m, kOperatorGoalX);
  const auto robot2_before = goal_echo(before, "robot2");
  ASSERT_TRUE(robot2_before.has_value()) << before;
  EXPECT_DOUBLE_EQ(robot2_before->goal_x_m, kIntruderGoalX) << "operator2's own goal";

  // (a) The honest config: fuzzynav-ctl has no endpoint for robot1, for goals or status.
  const Ctl honest = goal(intruder_, "robot1", kForgedGoalX, "intruder_goal_robot1");
  EXPECT_EQ(honest.rc, 64) << honest.err;
  EXPECT_NE(honest.err.find("not one of this operator's robots"), std::string::npos) << honest.err;
  const Ctl honest_status =
      ctl(intruder_, {"status", "robot1", "--timeout", "3"}, "intruder_status_robot1");
  EXPECT_EQ(honest_status.rc, 64) << honest_status.err;
  // Its status reader of robot2 reads robot2's status only.
  const Ctl own_status =
      ctl(intruder_, {"status", "--json", "--timeout", "20"}, "intruder_status_all");
  EXPECT_EQ(own_status.rc, 0) << own_status.err;
  EXPECT_TRUE(goal_echo(own_status.out, "robot2").has_value()) << own_status.out;
  EXPECT_FALSE(goal_echo(own_status.out, "robot1").has_value())
      << "operator2 read robot1's status:\n"
      << own_status.out;

  // (b) A config naming robot1: operator2's permissions refuse its goal writer in partition
  // robot1 (and, with refused writers left out, its status reader there), so it never starts.
  const Ctl forced = goal(forced_, "robot1", kForgedGoalX, "forced_goal_robot1");
  EXPECT_EQ(forced.rc, 78) << forced.err;
  EXPECT_NE(forced.err.find("fuzzynav/goal writer"), std::string::npos) << forced.err;
  EXPECT_NE(forced.err.find("partition 'robot1'"), std::string::npos) << forced.err;
  const Ctl forced_status =
      ctl(forced_, {"status", "robot1", "--timeout", "3"}, "forced_status_robot1");
  EXPECT_EQ(forced_status.rc, 78) << forced_status.err;
  {
    auto s = identity("operator2");
    s.robots = {"robot1"};
    s.skip_denied_writers = true;
    auto reader = server::transport::make_transport(secure_options(
        Role::kOperator, GetParam().clients, "operator2_reader", s, GetParam().domain));
    try {
      reader->start();
      ADD_FAILURE() << "operator2 read partition robot1";
    } catch (const server::transport::TransportError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("fuzzynav/status reader"), std::string::npos) << what;
      EXPECT_NE(what.find("partition 'robot1'"), std::string::npos) << what;
    }
  }

  // The forger: operator2's identity with one goal writer in partition robot2 that sends any
  // robot id it is given (a robot role's writers are not routed by id). Its goals keyed robot1
  // reach the daemon's robot2 reader, which refuses them.
  auto forger_identity = identity("operator2");
  forger_identity.partition = "robot2";
  forger_identity.skip_denied_writers = true;  // operator2 may not publish sonar or pose
  auto forger = start_transport(Role::kRobot, GetParam().clients, "operator2_forger",
                                forger_identity, GetParam().domain);
  ASSERT_TRUE(wait_until([&] { return forger->matched(Topic::kGoal) == 1; }, 30s))
      << "the forger's goal writer did not match the daemon's robot2 reader";
  std::uint64_t forged = 0;
  for (std::uint64_t seq = 1; seq <= 50; ++seq) {
    server::transport::GoalSample g;
    g.robot_id.assign("robot1");
    g.seq = robot1_before->goal_seq + seq;
    g.stamp_ns = static_cast<std::int64_t>(g.seq);
    g.goal = {kForgedGoalX, 0.0, 0.5, true};
    if (forger->outbox().publish(g)) {
      ++forged;
    }
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GT(forged, 0U);
  EXPECT_TRUE(wait_until(
      [&] { return daemon_->err().find("refused goal keyed 'robot1'") != std::string::npos; }, 5s))
      << "the daemon did not log the forged goals:\n"
      << daemon_->err();
  EXPECT_NE(daemon_->err().find("from robot partition 'robot2' (identity mismatch"),
            std::string::npos)
      << daemon_->err();
  forger->stop();

  // robot1 kept the bound operator's goal; robot2 kept operator2's.
  const std::string after = statuses("status_after");
  const auto robot1_after = goal_echo(after, "robot1");
  ASSERT_TRUE(robot1_after.has_value()) << after;
  EXPECT_EQ(robot1_after->goal_seq, robot1_before->goal_seq) << "robot1 took another goal";
  EXPECT_DOUBLE_EQ(robot1_after->goal_x_m, kOperatorGoalX) << "robot1 took operator2's goal";
  const auto robot2_after = goal_echo(after, "robot2");
  ASSERT_TRUE(robot2_after.has_value()) << after;
  EXPECT_EQ(robot2_after->goal_seq, robot2_before->goal_seq);
}

INSTANTIATE_TEST_SUITE_P(
    Pairings, OperatorBinding,
    ::testing::Values(Pairing{"fastdds", "fastdds", domains::kOperatorBinding[0]},
                      Pairing{"cyclonedds", "cyclonedds", domains::kOperatorBinding[1]}),
    [](const auto& p) {
      return std::string(p.param.daemon) + "_daemon_" + p.param.clients + "_clients";
    });

}  // namespace
}  // namespace fuzzynav::testing
