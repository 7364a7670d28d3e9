// The per-robot binding under DDS Security (SecurityOptions::bind_robots): robot1's identity
// may publish only in partition robot1 and robot2's may read only partition robot2, and the
// service refuses samples whose key is not the robot of the partition they came in. In this
// process: a secured service (fuzzynavd's identity) and the robots robot1 and robot2, on the
// pairings that work in one process (secure_transport_test.cpp says why; Cyclone against
// Cyclone is covered across processes by secure_episode_test.cpp).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>
#include <thread>

#include "server/transport/backends.hpp"
#include "tests/security/secure_fixture.hpp"

namespace fuzzynav::testing {
namespace {

using namespace std::chrono_literals;
using server::transport::Role;
using server::transport::Topic;

constexpr auto kIdx = [](Topic t) { return static_cast<std::size_t>(t); };
constexpr std::uint64_t kForgedSeq = 1'000'000;

// A robot identity may not publish goals: its refused goal writer is left out.
server::transport::SecurityOptions robot_identity(const std::string& name) {
  auto s = identity(name);
  s.skip_denied_writers = true;
  return s;
}

struct Pairing {
  const char* service;
  const char* robots;
};
// Keeps gtest's "GetParam() = ..." (and so the ctest name) free of pointer values.
void PrintTo(const Pairing& p, std::ostream* os) {
  *os << p.service << " service, " << p.robots << " robots";
}

class RobotBinding : public ::testing::TestWithParam<Pairing> {};

// A robot of `backend` whose endpoints matched the service's. Across vendors the PKI-DH
// handshake fails whenever Fast DDS initiates it against Cyclone DDS (README "Security"),
// which depends on the participants' GUIDs; a robot whose handshake failed is replaced by a
// fresh participant (new GUID), at most three times, and the attempts are reported. A
// same-vendor Fast DDS handshake stalled too, once in nine runs of the integration label at
// load 2-4 (nothing matched in 45 s): it gets the same three attempts, 20 s each.
std::unique_ptr<server::transport::Transport> matched_robot(const std::string& backend,
                                                            const std::string& name, bool mixed) {
  for (int attempt = 1;; ++attempt) {
    auto robot =
        start_transport(Role::kRobot, backend, name, robot_identity(name), kTransportDomain);
    // Secure discovery under a loaded ctest -j2 can take tens of seconds.
    const bool up = wait_until(
        [&] {
          return robot->matched(Topic::kCommand) == 1 && robot->matched(Topic::kSonar) == 1 &&
                 robot->matched(Topic::kPose) == 1;
        },
        mixed ? 15s : 20s);
    if (up || attempt == 3) {
      if (attempt > 1) {
        std::printf("%s: matched on attempt %d (%s handshake)\n", name.c_str(), attempt,
                    mixed ? "mixed-vendor" : "same-vendor");
      }
      return robot;
    }
    robot->stop();
  }
}

TEST_P(RobotBinding, RobotsReachOnlyTheirOwnData) {
  auto service = start_transport(Role::kService, GetParam().service, "svc", identity("fuzzynavd"),
                                 kTransportDomain);
  const bool mixed = std::string(GetParam().service) != GetParam().robots;
  auto robot1 = matched_robot(GetParam().robots, "robot1", mixed);
  auto robot2 = matched_robot(GetParam().robots, "robot2", mixed);
  // Each robot's writers match only its own partition's readers, and the reverse.
  ASSERT_TRUE(wait_until(
      [&] {
        return service->matched(Topic::kSonar) == 2 && service->matched(Topic::kPose) == 2 &&
               service->matched(Topic::kCommand) == 2 && robot1->matched(Topic::kCommand) == 1 &&
               robot2->matched(Topic::kCommand) == 1;
      },
      20s))
      << "secured discovery did not complete: service matched sonar "
      << service->matched(Topic::kSonar) << ", cmd " << service->matched(Topic::kCommand);
  EXPECT_EQ(robot1->matched(Topic::kSonar), 1U);
  EXPECT_EQ(robot2->matched(Topic::kSonar), 1U);

  // robot1, in its own partition, publishes sonar and pose keyed robot2 and its own sonar;
  // the service commands both robots.
  std::uint64_t forged = 0;
  std::uint64_t seq = 0;
  const auto until = std::chrono::steady_clock::now() + 1500ms;
  while (std::chrono::steady_clock::now() < until) {
    ++seq;
    if (robot1->outbox().publish(sonar_of("robot2", kForgedSeq + seq))) {
      ++forged;
    }
    server::transport::PoseSample p;
    p.robot_id.assign("robot2");
    p.seq = kForgedSeq + seq;
    if (robot1->outbox().publish(p)) {
      ++forged;
    }
    (void)robot1->outbox().publish(sonar_of("robot1", seq));
    for (const char* id : {"robot1", "robot2"}) {
      server::transport::CommandSample c;
      c.robot_id.assign(id);
      c.seq = seq;
      (void)service->outbox().publish(c);
    }
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);  // let anything in flight land
  ASSERT_GT(forged, 0U);

  // Refused and counted, and robot2 never had a sample in the service's tables (its planner
  // would have read them there).
  const std::uint64_t refused = service->counters().identity_mismatches;
  EXPECT_GT(refused, 0U) << "forged samples were not counted";
  EXPECT_LE(refused, forged);
  EXPECT_FALSE(service->inbox().robots().find("robot2").has_value())
      << "robot1's forged samples reached robot2's slot";
  const auto r1 = service->inbox().robots().find("robot1");
  ASSERT_TRUE(r1.has_value()) << "robot1's own sonar did not arrive";
  const auto* sonar = service->inbox().latest_sonar(*r1);
  ASSERT_NE(sonar, nullptr);
  EXPECT_LT(sonar->seq, kForgedSeq);
  const auto sc = service->counters();
  EXPECT_GT(sc.received[kIdx(Topic::kSonar)], 0U);
  EXPECT_EQ(sc.received[kIdx(Topic::kPose)], 0U) << "only forged poses were sent";

  // Each robot reads its own commands and never the other's.
  EXPECT_GT(robot1->counters().received[kIdx(Topic::kCommand)], 0U);
  EXPECT_GT(robot2->counters().received[kIdx(Topic::kCommand)], 0U);
  EXPECT_FALSE(robot1->inbox().robots().find("robot2").has_value())
      << "robot1 read robot2's commands";
  EXPECT_FALSE(robot2->inbox().robots().find("robot1").has_value())
      << "robot2 read robot1's commands";
  for (auto* t : {robot2.get(), robot1.get(), service.get()}) {
    t->stop();
  }
}

INSTANTIATE_TEST_SUITE_P(Pairings, RobotBinding,
                         ::testing::Values(Pairing{"fastdds", "fastdds"},
                                           Pairing{"cyclonedds", "fastdds"}),
                         [](const auto& p) {
                           return std::string(p.param.service) + "_service_" + p.param.robots +
                                  "_robots";
                         });

// dds.security.bind_robots: false with topic-level permissions (FUZZYNAV_BIND_ROBOTS=0
// make-dev-pki.sh): everything in the default partition, and robot1's identity may again
// publish sonar keyed robot2, which the service then takes as robot2's (the documented cost
// of turning the binding off).
TEST(RobotBindingOff, TopicLevelPermissionsOnly) {
  auto unbound = [](const std::string& name) {
    auto s = identity(name);
    const std::string dir = FUZZYNAV_TEST_PKI_UNBOUND_DIR;
    s.identity_ca = dir + "/identity_ca.pem";
    s.identity_certificate = dir + "/" + name + "/cert.pem";
    s.private_key = dir + "/" + name + "/key.pem";
    s.permissions_ca = dir + "/permissions_ca.pem";
    s.governance = dir + "/governance.p7s";
    s.permissions = dir + "/" + name + "/permissions.p7s";
    s.bind_robots = false;
    s.skip_denied_writers = name != "fuzzynavd";
    return s;
  };
  auto service =
      start_transport(Role::kService, "fastdds", "svc", unbound("fuzzynavd"), kTransportDomain);
  auto robot1 =
      start_transport(Role::kRobot, "fastdds", "robot1", unbound("robot1"), kTransportDomain);
  ASSERT_TRUE(wait_until(
      [&] { return service->matched(Topic::kSonar) == 1 && robot1->matched(Topic::kCommand) == 1; },
      45s));
  EXPECT_TRUE(wait_until(
      [&] {
        (void)robot1->outbox().publish(sonar_of("robot2", 1));
        return service->inbox().robots().find("robot2").has_value();
      },
      5s))
      << "without the binding the service takes any robot id from a robot identity";
  EXPECT_EQ(service->counters().identity_mismatches, 0U);
  robot1->stop();
  service->stop();
}

class RobotPartitionRefusal : public ::testing::TestWithParam<const char*> {};

// A robot identity's own stack refuses endpoints in another robot's partition (the remote
// side would refuse them as well): robot1 cannot publish sonar in robot2's partition, and
// robot2 cannot read robot1's commands even with its refused writers left out.
TEST_P(RobotPartitionRefusal, ForeignPartitionFailsStart) {
  struct Case {
    const char* identity;
    const char* partition;
    bool skip_denied_writers;
    const char* refused;  // the endpoint named in the error
  };
  for (const Case& c : {Case{"robot1", "robot2", false, "fuzzynav/sonar"},
                        Case{"robot2", "robot1", true, "fuzzynav/cmd"}}) {
    auto s = identity(c.identity);
    s.partition = c.partition;
    s.skip_denied_writers = c.skip_denied_writers;
    auto t = server::transport::make_transport(
        secure_options(Role::kRobot, GetParam(), c.identity, s, kTransportDomain));
    try {
      t->start();
      ADD_FAILURE() << c.identity << " started in partition " << c.partition;
    } catch (const server::transport::TransportError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("permissions"), std::string::npos) << what;
      EXPECT_NE(what.find(c.refused), std::string::npos) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, RobotPartitionRefusal,
                         ::testing::Values("fastdds", "cyclonedds"));

}  // namespace
}  // namespace fuzzynav::testing
