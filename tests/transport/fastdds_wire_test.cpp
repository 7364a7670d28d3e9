// Fast DDS wire conversion (server/fastdds/wire.hpp): every sample type survives
// sample -> wire message -> sample unchanged; an oversized scan keeps its received count; debug
// sequences beyond the bounds are truncated and enum octets out of range refused.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>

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

// Full (the IDL bounds), small and empty debug samples round trip; the heap keeps 17 kB off the
// test's stack.
TEST(FastDdsWire, DebugSamplesRoundTripAtEverySize) {
  for (const auto& [points, cells] :
       {std::pair{256U, 1024U}, std::pair{3U, 2U}, std::pair{0U, 0U}}) {
    SCOPED_TRACE(std::to_string(points) + " points, " + std::to_string(cells) + " cells");
    const auto in = std::make_unique<transport::DebugSample>();
    fill_debug(*in, points, cells);
    msg::PlannerDebug m;
    to_wire(*in, m);
    EXPECT_EQ(m.points().size(), points);
    EXPECT_EQ(m.memory().size(), cells);
    const auto out = std::make_unique<transport::DebugSample>();
    ASSERT_TRUE(from_wire(m, *out));
    EXPECT_TRUE(same_wire(*in, *out));
  }
}

TEST(FastDdsWire, DebugSequencesBeyondTheBoundsAreTruncated) {
  msg::PlannerDebug m;
  m.points().resize(core::kMaxReadings + 5);
  m.memory().resize(transport::kMaxDebugMemoryCells + 7);
  const auto s = std::make_unique<transport::DebugSample>();
  ASSERT_TRUE(from_wire(m, *s));
  EXPECT_EQ(s->point_count, core::kMaxReadings);
  EXPECT_EQ(s->memory_count, transport::kMaxDebugMemoryCells);
}

TEST(FastDdsWire, DebugEnumOctetsThatNameNoValueMakeTheSampleUnusable) {
  const auto s = std::make_unique<transport::DebugSample>();
  msg::PlannerDebug m;
  m.planner_status(static_cast<std::uint8_t>(core::PlannerStatus::kNoPath));
  m.planner_mode(static_cast<std::uint8_t>(core::PlannerMode::kStopped));
  m.robot_state(static_cast<std::uint8_t>(transport::RobotState::kShutdown));
  EXPECT_TRUE(from_wire(m, *s));  // the last value of each is fine
  msg::PlannerDebug bad = m;
  bad.planner_status(static_cast<std::uint8_t>(core::PlannerStatus::kNoPath) + 1);
  EXPECT_FALSE(from_wire(bad, *s));
  bad = m;
  bad.planner_mode(static_cast<std::uint8_t>(core::PlannerMode::kStopped) + 1);
  EXPECT_FALSE(from_wire(bad, *s));
  bad = m;
  bad.robot_state(255);
  EXPECT_FALSE(from_wire(bad, *s));
}

}  // namespace
}  // namespace fuzzynav::server::fastdds
