// Two processes: a robot (interop_peer) of one vendor feeds a service of the other (or the
// same) vendor, then dies without a goodbye (SIGKILL). The service must see its inputs, then
// count the robot's writers losing liveliness and the sonar deadline being missed: the events
// the daemon reports, across vendors.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <ostream>
#include <string>

#include "server/transport/transport.hpp"
#include "tests/interop/interop_support.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/domain_ids.hpp"

namespace fuzzynav::interop {

using fuzzynav::testing::ChildLogs;
using fuzzynav::testing::ChildProcess;
using fuzzynav::testing::CommandResult;
using fuzzynav::testing::read_file;
using fuzzynav::testing::run_command;
namespace {

namespace tr = server::transport;
using tr::Topic;

class TwoProcesses : public ::testing::TestWithParam<Pairing> {};

TEST_P(TwoProcesses, KilledRobotLosesLivelinessAtTheService) {
  const Pairing& p = GetParam();
  auto service = tr::make_transport(options_for(p.service_backend, Role::kService, p.domain));
  service->start();
  const std::string id = unique_robot_id("peer-" + p.robot_backend);
  ChildProcess peer(
      {std::string(FUZZYNAV_BINARY_DIR) + "/bin/interop_peer", p.robot_backend,
       std::to_string(p.domain), id},
      ChildLogs{::testing::TempDir() + "peer_" + std::to_string(::getpid()) + ".log"});
  ASSERT_TRUE(wait_until(
      [&] {
        const auto slot = service->inbox().robots().find(id);
        return slot && service->inbox().latest_sonar(*slot) != nullptr &&
               service->inbox().latest_pose(*slot) != nullptr;
      },
      std::chrono::seconds(15)))
      << "no input from the robot process: " << peer.out();
  EXPECT_GE(service->matched(Topic::kSonar), 1U);
  const tr::EventCounters before = service->counters();
  EXPECT_EQ(before.liveliness_changed, 0U);

  ASSERT_TRUE(peer.stop(SIGKILL, std::chrono::seconds(5)).has_value());
  const auto sonar = static_cast<std::size_t>(Topic::kSonar);
  // Writer lease 2 s offered, 3 s requested; the participant lease (10 s) bounds it anyway.
  EXPECT_TRUE(wait_until(
      [&] {
        const tr::EventCounters c = service->counters();
        return c.liveliness_changed > before.liveliness_changed &&
               c.deadline_missed[sonar] > before.deadline_missed[sonar];
      },
      std::chrono::seconds(15)))
      << "liveliness changed " << service->counters().liveliness_changed
      << ", sonar deadline missed " << service->counters().deadline_missed[sonar];
  service->stop();
}

INSTANTIATE_TEST_SUITE_P(
    AllPairings, TwoProcesses,
    ::testing::Values(Pairing{"cyclonedds", "cyclonedds",
                              fuzzynav::testing::domains::kLiveliness[0]},
                      Pairing{"fastdds", "cyclonedds", fuzzynav::testing::domains::kLiveliness[1]},
                      Pairing{"cyclonedds", "fastdds", fuzzynav::testing::domains::kLiveliness[2]},
                      Pairing{"fastdds", "fastdds", fuzzynav::testing::domains::kLiveliness[3]}),
    pairing_name<::testing::TestParamInfo<Pairing>>);

}  // namespace
}  // namespace fuzzynav::interop
