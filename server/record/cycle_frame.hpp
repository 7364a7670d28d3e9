#pragma once
// One recorded robot cycle as the control thread hands it to the recorder (issue 20): a
// trivially copyable CycleFrame (head and planner output) followed by its readings, copied
// straight into a ByteRing frame (no copy on the control thread's stack). The writer thread turns
// it into a PlannerCycle message (planner_cycle.hpp).
//
// planner_calls says which planner calls the loop made for the robot since its last recorded
// cycle, in the order the loop makes them (fresh state, reset, new goal, then stopped or step),
// so that a replay makes the same calls on its own planner state.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <type_traits>

#include "core/planner/planner.hpp"
#include "server/record/byte_ring.hpp"

namespace fuzzynav::record {

// Bits of CycleFrame::planner_calls (and of fuzzynav_msgs/msg/PlannerCycle's planner_calls).
inline constexpr std::uint8_t kCallFreshState = 1;  // a new planner state (config swap)
inline constexpr std::uint8_t kCallReset = 2;       // planner.reset(state): a robot appeared
inline constexpr std::uint8_t kCallNewGoal = 4;     // planner.new_goal(state, goal, now_ns)
inline constexpr std::uint8_t kCallStopped = 8;     // planner.stopped(state): a safe stop
inline constexpr std::uint8_t kCallStep = 16;       // planner.step(input, state, now_ns)

inline constexpr std::size_t kMaxRecordedIdLength = 63;

// Everything of a recorded cycle but the planner's output.
struct CycleHead {
  std::int64_t now_ns = 0;
  std::uint32_t config_generation = 0;  // which configuration the loop ran (0: the first)
  std::uint32_t dropped_before = 0;     // this robot's cycles refused since its last frame
  std::uint16_t reading_count = 0;      // RangeReadings after the frame
  std::uint8_t planner_calls = 0;
  std::uint8_t robot_state = 0;  // the daemon's RobotState (fuzzynav_msgs constants)
  bool safe_stop = false;        // the command sent was a safe stop
  bool inputs_stale = false;
  std::uint8_t robot_id_length = 0;
  std::array<char, kMaxRecordedIdLength + 1> robot_id{};
  core::Pose2D pose;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  core::Goal goal;
  core::RobotLimits limits;
  core::Command sent;  // the command published (the planner's, or a safe stop)

  void set_robot_id(std::string_view id) noexcept {
    robot_id_length = static_cast<std::uint8_t>(std::min(id.size(), kMaxRecordedIdLength));
    std::copy_n(id.data(), robot_id_length, robot_id.begin());
  }
  [[nodiscard]] std::string_view robot_id_view() const noexcept {
    return {robot_id.data(), robot_id_length};
  }
};
// The ring's frame: the head, the output, then the readings.
struct CycleFrame {
  CycleHead head;
  core::PlannerOutput output;
};
static_assert(std::is_trivially_copyable_v<CycleFrame>);
static_assert(std::is_standard_layout_v<CycleFrame>);
static_assert(std::is_trivially_copyable_v<core::RangeReading>);

// Copies the head, the output and the readings (at most kMaxReadings) straight into the ring:
// false, with nothing written, when the ring is full. Real-time safe.
inline bool push_cycle(ByteRing& ring, const CycleHead& head, const core::PlannerOutput& output,
                       std::span<const core::RangeReading> readings) noexcept {
  const std::size_t n = std::min(readings.size(), core::kMaxReadings);
  std::uint8_t* p = ring.reserve(sizeof(CycleFrame) + n * sizeof(core::RangeReading));
  if (p == nullptr) {
    return false;
  }
  std::memcpy(p + offsetof(CycleFrame, head), &head, sizeof(CycleHead));
  std::memcpy(p + offsetof(CycleFrame, output), &output, sizeof(core::PlannerOutput));
  std::memcpy(p + sizeof(CycleFrame), readings.data(), n * sizeof(core::RangeReading));
  // The count written is the one copied.
  const auto count = static_cast<std::uint16_t>(n);
  std::memcpy(p + offsetof(CycleFrame, head) + offsetof(CycleHead, reading_count), &count,
              sizeof(count));
  ring.commit();
  return true;
}
inline bool push_cycle(ByteRing& ring, const CycleFrame& frame,
                       std::span<const core::RangeReading> readings) noexcept {
  return push_cycle(ring, frame.head, frame.output, readings);
}

}  // namespace fuzzynav::record
