// Fast DDS wire conversion (server/fastdds/wire.hpp): every sample type survives
// sample -> wire message -> sample unchanged; an oversized scan keeps its received count.
#include <gtest/gtest.h>

#include "server/fastdds/wire.hpp"
#include "tests/transport/wire_samples.hpp"

namespace fuzzynav::server::fastdds {
namespace {

using namespace server::testing;  // NOLINT(google-build-using-namespace): test samples

template <class Msg, class Sample>
void expect_round_trip(const Sample& in) {
  Msg m;
  to_wire(in, m);
  EXPECT_EQ(robot_id_of(m.robot_id()), in.robot_id.view());
  Sample out;
  ASSERT_TRUE(from_wire(m, out));
  EXPECT_TRUE(same_wire(in, out));
}

TEST(FastDdsWire, EverySampleTypeRoundTrips) {
  expect_round_trip<msg::SonarScan>(full_sonar());
  expect_round_trip<msg::Pose2D>(full_pose());
  expect_round_trip<msg::Goal>(full_goal());
  expect_round_trip<msg::SteeringCommand>(full_command());
  expect_round_trip<msg::PlannerStatus>(full_status());
}

TEST(FastDdsWire, AnOversizedScanIsTruncatedButKeepsItsReceivedCount) {
  msg::SonarScan m;
  m.readings().resize(core::kMaxReadings + 5);
  transport::SonarSample s;
  ASSERT_TRUE(from_wire(m, s));
  EXPECT_EQ(s.reading_count, core::kMaxReadings);
  EXPECT_EQ(s.received_count, core::kMaxReadings + 5);
}

}  // namespace
}  // namespace fuzzynav::server::fastdds
