// Who may talk to whom under DDS Security, with transports in this process: the service
// (fuzzynavd's identity), a robot (robot1) and an operator, next to two intruders that try
// to inject sonar, pose and goals and to read commands: one without security at all, and one
// with a genuine certificate but permissions it signed itself. Each pairing of service and
// client backends runs the same scenario, mixed vendors included.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "tests/security/secure_fixture.hpp"

namespace fuzzynav::testing {
namespace {

using namespace std::chrono_literals;
using server::transport::Role;
using server::transport::Topic;
using server::transport::Transport;

constexpr auto kIdx = [](Topic t) { return static_cast<std::size_t>(t); };

server::transport::GoalSample goal_of(const std::string& robot, std::uint64_t seq, double x_m) {
  server::transport::GoalSample g;
  g.robot_id.assign(robot);
  g.seq = seq;
  g.goal = {x_m, 4.0, 0.5, true};
  return g;
}

// Backends per participant. Cyclone DDS 0.10 checks the topic permissions of every secured
// participant of a process against those of the first one, and refuses an unsecured one next
// to them, so this process holds at most one Cyclone participant; Cyclone against Cyclone is
// tested across processes (secure_episode_test.cpp). A Fast DDS service with a Cyclone robot
// or operator fails the handshake (README "Security": mixed vendors), so it is not here.
struct Pairing {
  const char* service;
  const char* robot;
  const char* op;
  const char* rogue;
  const char* plain;
};

class SecureTransport : public ::testing::TestWithParam<Pairing> {};

TEST_P(SecureTransport, OnlyPermittedIdentitiesExchangeData) {
  const Pairing& pairing = GetParam();
  auto service = start_transport(Role::kService, pairing.service, "svc", identity("fuzzynavd"),
                                 kTransportDomain);
  auto robot_identity = identity("robot1");
  robot_identity.skip_denied_writers = true;  // a robot may not publish goals
  auto robot =
      start_transport(Role::kRobot, pairing.robot, "robot1", robot_identity, kTransportDomain);
  auto op = start_transport(Role::kOperator, pairing.op, "operator", identity("operator"),
                            kTransportDomain);
  auto plain = start_transport(Role::kRobot, pairing.plain, "plain_intruder", std::nullopt,
                               kTransportDomain);
  // The rogue claims robot1's partition (its self-signed permissions allow every partition).
  auto rogue_security = rogue_identity();
  rogue_security.partition = "robot1";
  auto rogue = start_transport(Role::kRobot, pairing.rogue, "rogue_intruder", rogue_security,
                               kTransportDomain);

  // The permitted endpoints find each other through authentication and access control.
  ASSERT_TRUE(wait_until(
      [&] {
        return service->matched(Topic::kSonar) > 0 && service->matched(Topic::kPose) > 0 &&
               service->matched(Topic::kGoal) > 0 && robot->matched(Topic::kCommand) > 0;
      },
      20s))
      << "secured discovery did not complete";
  ASSERT_TRUE(op->outbox().publish(goal_of("robot1", 1, 3.0)));

  // Two seconds of intrusion: sonar, pose and goals for robot1 (a far goal) and for a robot
  // "victim", while the service commands both robot1 and victim.
  const auto until = std::chrono::steady_clock::now() + 2s;
  std::uint64_t seq = 0;
  while (std::chrono::steady_clock::now() < until) {
    ++seq;
    for (Transport* intruder : {plain.get(), rogue.get()}) {
      (void)intruder->outbox().publish(sonar_of("victim", seq));
      (void)intruder->outbox().publish(sonar_of("robot1", seq));
      server::transport::PoseSample p;
      p.robot_id.assign("victim");
      p.seq = seq;
      (void)intruder->outbox().publish(p);
      (void)intruder->outbox().publish(goal_of("robot1", seq + 100, -50.0));
      (void)intruder->outbox().publish(goal_of("victim", seq, -50.0));
    }
    for (const char* id : {"robot1", "victim"}) {
      server::transport::CommandSample c;
      c.robot_id.assign(id);
      c.seq = seq;
      c.command = {0.3, 0.1, 0.0};
      (void)service->outbox().publish(c);
    }
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);  // let anything in flight land

  const auto sc = service->counters();
  EXPECT_EQ(sc.received[kIdx(Topic::kSonar)], 0U) << "intruder sonar reached the service";
  EXPECT_EQ(sc.received[kIdx(Topic::kPose)], 0U) << "intruder pose reached the service";
  EXPECT_EQ(sc.received[kIdx(Topic::kGoal)], 1U) << "only the operator's goal may arrive";
  EXPECT_FALSE(service->inbox().robots().find("victim").has_value());
  const auto slot = service->inbox().robots().find("robot1");
  ASSERT_TRUE(slot.has_value());
  const auto* goal = service->inbox().latest_goal(*slot);
  ASSERT_NE(goal, nullptr);
  EXPECT_DOUBLE_EQ(goal->goal.x_m, 3.0) << "the intruders' goal replaced the operator's";
  // Only the permitted writers matched the service's readers: robot1 (sonar, pose) and the
  // operator (goal, one writer in each robot's partition); robot1's goal writer was refused
  // locally.
  EXPECT_EQ(service->matched(Topic::kSonar), 1U);
  EXPECT_EQ(service->matched(Topic::kGoal), 2U);
  EXPECT_EQ(service->matched(Topic::kGoal, "robot1"), 1U);
  EXPECT_EQ(service->matched(Topic::kCommand), 1U) << "only robot1 may read commands";

  // Commands reach robot1 and neither intruder.
  EXPECT_GT(robot->counters().received[kIdx(Topic::kCommand)], 0U);
  for (Transport* intruder : {plain.get(), rogue.get()}) {
    EXPECT_EQ(intruder->counters().received[kIdx(Topic::kCommand)], 0U)
        << intruder->options().participant_name << " read commands";
    EXPECT_EQ(intruder->matched(Topic::kCommand), 0U) << intruder->options().participant_name;
    EXPECT_EQ(intruder->matched(Topic::kSonar), 0U) << intruder->options().participant_name;
  }

  // The secured path itself carries robot1's sonar (the zero above is not a dead link).
  EXPECT_TRUE(wait_until(
      [&] {
        (void)robot->outbox().publish(sonar_of("robot1", ++seq));
        return service->counters().received[kIdx(Topic::kSonar)] > 0;
      },
      5s));
  for (Transport* t : {rogue.get(), plain.get(), op.get(), robot.get(), service.get()}) {
    t->stop();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Pairings, SecureTransport,
    ::testing::Values(Pairing{"fastdds", "fastdds", "fastdds", "fastdds", "fastdds"},
                      // mixed vendors: a Cyclone service with Fast DDS clients and intruders
                      Pairing{"cyclonedds", "fastdds", "fastdds", "fastdds", "fastdds"},
                      // a secured Cyclone intruder against a Fast DDS service
                      Pairing{"fastdds", "fastdds", "fastdds", "cyclonedds", "fastdds"}),
    [](const auto& param_info) {
      const Pairing& q = param_info.param;
      auto tag = [](const char* b) { return std::string(b) == "cyclonedds" ? "C" : "F"; };
      return std::string("service") + tag(q.service) + "_robot" + tag(q.robot) + "_operator" +
             tag(q.op) + "_rogue" + tag(q.rogue) + "_plain" + tag(q.plain);
    });

// A viewer on the operator's identity reads what the permissions grant it: robot1's sonar in
// robot1's partition, and fuzzynavd's commands there, its status and its planner_debug in the
// default partition. Fast DDS throughout (one secured Cyclone participant per process).
TEST(SecureViewer, TheOperatorIdentityReadsEveryTopicOfABoundRobot) {
  auto service =
      start_transport(Role::kService, "fastdds", "svc", identity("fuzzynavd"), kTransportDomain);
  auto robot_identity = identity("robot1");
  robot_identity.skip_denied_writers = true;  // a robot may not publish goals
  auto robot = start_transport(Role::kRobot, "fastdds", "robot1", robot_identity, kTransportDomain);
  auto viewer_identity = identity("operator");
  viewer_identity.robots = {"robot1"};
  auto viewer =
      start_transport(Role::kViewer, "fastdds", "viewer", viewer_identity, kTransportDomain);
  ASSERT_TRUE(wait_until(
      [&] {
        return viewer->matched(Topic::kSonar) > 0 && viewer->matched(Topic::kCommand) > 0 &&
               viewer->matched(Topic::kStatus) > 0 && viewer->matched(Topic::kDebug) > 0;
      },
      20s))
      << "secured discovery did not complete: viewer sonar/cmd/status/planner_debug "
      << viewer->matched(Topic::kSonar) << "/" << viewer->matched(Topic::kCommand) << "/"
      << viewer->matched(Topic::kStatus) << "/" << viewer->matched(Topic::kDebug);
  server::transport::CommandSample c;
  c.robot_id.assign("robot1");
  server::transport::StatusSample st;
  st.robot_id.assign("robot1");
  const auto debug = std::make_unique<server::transport::DebugSample>();  // 17 kB
  debug->robot_id.assign("robot1");
  debug->point_count = 1;
  std::uint64_t seq = 0;
  EXPECT_TRUE(wait_until(
      [&] {
        ++seq;
        (void)robot->outbox().publish(sonar_of("robot1", seq));
        c.seq = st.seq = debug->seq = seq;
        (void)service->outbox().publish(c);
        (void)service->outbox().publish(st);
        (void)service->outbox().publish(*debug);
        std::this_thread::sleep_for(20ms);
        const server::transport::EventCounters n = viewer->counters();
        return n.received[kIdx(Topic::kSonar)] > 0 && n.received[kIdx(Topic::kCommand)] > 0 &&
               n.received[kIdx(Topic::kStatus)] > 0 && n.received[kIdx(Topic::kDebug)] > 0;
      },
      10s))
      << "the viewer did not receive every topic";
  EXPECT_EQ(viewer->counters().identity_mismatches, 0U);
  for (Transport* t : {viewer.get(), robot.get(), service.get()}) {
    t->stop();
  }
}

class SecurityRefusal : public ::testing::TestWithParam<const char*> {};

// The message of the TransportError that start() throws; empty (and a failure) if it starts.
std::string start_error(Role role, const std::string& name,
                        const server::transport::SecurityOptions& security) {
  auto t = server::transport::make_transport(
      secure_options(role, SecurityRefusal::GetParam(), name, security, kTransportDomain));
  try {
    t->start();
  } catch (const server::transport::TransportError& e) {
    return e.what();
  }
  ADD_FAILURE() << name << " started";
  return {};
}

// Access control refuses locally too, with a clear error: the intruder's genuine permissions
// allow nothing (both stacks refuse its participant: no rule allows the domain), and a robot
// identity may not publish goals (the operator role).
TEST_P(SecurityRefusal, UnpermittedIdentitiesFailStart) {
  const std::string intruder = start_error(Role::kOperator, "intruder", identity("intruder"));
  EXPECT_NE(intruder.find("permissions"), std::string::npos) << intruder;
  const std::string robot = start_error(Role::kOperator, "robot2", identity("robot2"));
  EXPECT_NE(robot.find("permissions"), std::string::npos) << robot;
  EXPECT_NE(robot.find("goal"), std::string::npos) << robot;
}

TEST_P(SecurityRefusal, MissingDocumentFailsStart) {
  auto s = identity("robot1");
  s.private_key = pki("robot1/no_such_key.pem");
  const std::string e = start_error(Role::kRobot, "missing_key", s);
  EXPECT_NE(e.find("private_key: cannot read"), std::string::npos) << e;
}

// A governance document signed by a CA that the participant does not trust: the access
// control plugin refuses the participant itself.
TEST_P(SecurityRefusal, UntrustedGovernanceFailsStart) {
  auto s = identity("robot1");
  s.governance = pki("rogue/governance.p7s");
  const std::string e = start_error(Role::kRobot, "bad_governance", s);
  EXPECT_NE(e.find("DDS Security refused"), std::string::npos) << e;
}

INSTANTIATE_TEST_SUITE_P(Backends, SecurityRefusal, ::testing::Values("fastdds", "cyclonedds"));

}  // namespace
}  // namespace fuzzynav::testing
