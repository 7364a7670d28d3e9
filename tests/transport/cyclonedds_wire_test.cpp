// Cyclone DDS wire conversion (server/cyclonedds/wire.hpp): every sample type survives
// sample -> wire message -> sample unchanged, and the sonar and debug buffers are lent, not
// allocated; debug sequences beyond the bounds are truncated and enum octets out of range
// refused.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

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

// Full (the IDL bounds), small and empty debug samples round trip through the lent buffers
// without allocating; the heap keeps 17 kB samples and the 17 kB buffer off the test's stack.
TEST(CycloneDdsWire, DebugSamplesRoundTripAtEverySize) {
  const auto buffer = std::make_unique<PlannerDebugBuffer>();
  for (const auto& [points, cells] :
       {std::pair{256U, 1024U}, std::pair{3U, 2U}, std::pair{0U, 0U}}) {
    SCOPED_TRACE(std::to_string(points) + " points, " + std::to_string(cells) + " cells");
    const auto in = std::make_unique<transport::DebugSample>();
    fill_debug(*in, points, cells);
    {
      const fuzzynav::testing::AllocationScope scope;
      to_wire(*in, *buffer);
      EXPECT_EQ(scope.allocations(), 0U);
    }
    EXPECT_EQ(buffer->msg.points._length, points);
    EXPECT_EQ(buffer->msg.memory._length, cells);
    const auto out = std::make_unique<transport::DebugSample>();
    ASSERT_TRUE(from_wire(buffer->msg, *out));
    EXPECT_TRUE(same_wire(*in, *out));
  }
}

TEST(CycloneDdsWire, DebugSequencesBeyondTheBoundsAreTruncated) {
  std::vector<fuzzynav_msg_DebugPoint> points(core::kMaxReadings + 5);
  std::vector<fuzzynav_msg_MemoryCell> cells(transport::kMaxDebugMemoryCells + 7);
  fuzzynav_msg_PlannerDebug m{};
  m.points = {static_cast<std::uint32_t>(points.size()), static_cast<std::uint32_t>(points.size()),
              points.data(), false};
  m.memory = {static_cast<std::uint32_t>(cells.size()), static_cast<std::uint32_t>(cells.size()),
              cells.data(), false};
  const auto s = std::make_unique<transport::DebugSample>();
  ASSERT_TRUE(from_wire(m, *s));
  EXPECT_EQ(s->point_count, core::kMaxReadings);
  EXPECT_EQ(s->memory_count, transport::kMaxDebugMemoryCells);
}

TEST(CycloneDdsWire, DebugEnumOctetsThatNameNoValueMakeTheSampleUnusable) {
  const auto s = std::make_unique<transport::DebugSample>();
  fuzzynav_msg_PlannerDebug m{};
  m.planner_status = static_cast<std::uint8_t>(core::PlannerStatus::kNoPath);
  m.planner_mode = static_cast<std::uint8_t>(core::PlannerMode::kStopped);
  m.robot_state = static_cast<std::uint8_t>(transport::RobotState::kShutdown);
  EXPECT_TRUE(from_wire(m, *s));  // the last value of each is fine
  fuzzynav_msg_PlannerDebug bad = m;
  ++bad.planner_status;
  EXPECT_FALSE(from_wire(bad, *s));
  bad = m;
  ++bad.planner_mode;
  EXPECT_FALSE(from_wire(bad, *s));
  bad = m;
  bad.robot_state = 255;
  EXPECT_FALSE(from_wire(bad, *s));
}

}  // namespace
}  // namespace fuzzynav::server::cyclonedds
