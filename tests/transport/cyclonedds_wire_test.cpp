// Cyclone DDS wire conversion (server/cyclonedds/wire.hpp): every sample type survives
// sample -> wire message -> sample unchanged, and the sonar buffer is lent, not allocated.
#include <gtest/gtest.h>

#include "server/cyclonedds/wire.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/transport/wire_samples.hpp"

namespace fuzzynav::server::cyclonedds {
namespace {

using namespace server::testing;  // NOLINT(google-build-using-namespace): test samples

template <class Msg, class Sample>
void expect_round_trip(const Sample& in) {
  Msg m{};
  to_wire(in, m);
  Sample out;
  ASSERT_TRUE(from_wire(m, out));
  EXPECT_TRUE(same_wire(in, out));
}

TEST(CycloneDdsWire, EverySampleTypeRoundTrips) {
  expect_round_trip<fuzzynav_msg_Pose2D>(full_pose());
  expect_round_trip<fuzzynav_msg_Goal>(full_goal());
  expect_round_trip<fuzzynav_msg_SteeringCommand>(full_command());
  expect_round_trip<fuzzynav_msg_PlannerStatus>(full_status());
  const SonarScanBuffer m;  // not copyable: by hand
  auto& buffer = const_cast<SonarScanBuffer&>(m);
  const transport::SonarSample in = full_sonar();
  {
    const fuzzynav::testing::AllocationScope scope;
    to_wire(in, buffer);
    EXPECT_EQ(scope.allocations(), 0U);
  }
  transport::SonarSample out;
  ASSERT_TRUE(from_wire(buffer.msg, out));
  EXPECT_TRUE(same_wire(in, out));
  EXPECT_EQ(view(buffer.msg.robot_id), "robot-7");
}

}  // namespace
}  // namespace fuzzynav::server::cyclonedds
