#pragma once
// Events the control thread reports without doing I/O: pushed into a lock-free SPSC queue,
// formatted and rate-limited by a non-real-time logging thread (lifecycle/event_logger).
#include <cstdint>
#include <string_view>

#include "server/control/input_validation.hpp"
#include "server/transport/samples.hpp"

namespace fuzzynav::server::control {

enum class LoopEventKind : std::uint8_t {
  kRobotAppeared,
  kRobotExpired,  // age_ns: since last heard; its slot is free again
  kInputStale,    // input (sonar or pose), age_ns; count: repeats of seq (stuck sensor)
  kInputFresh,
  kInvalidSample,  // input, fault
  kGoalSet,        // goal (active false: cleared)
  kGoalReached,
  kOverrun,       // compute_ns, lateness_ns
  kSkippedSlots,  // count: slots skipped
  kOverrunStop,   // count: consecutive misses; a safe stop to every robot
  kOverrunRecovered,
  kOutboxFull,
  kConfigSwapped,
  kRobotTableFull,  // a new robot was refused: every slot live, none stale enough to evict
  kRobotEvicted,    // age_ns: since last heard; its slot went to a new robot
  kSeqRegressed,    // input; count: the previous seq, seq: the new one (taken as a restart)
};
inline constexpr std::size_t kLoopEventKindCount = 16;

std::string_view to_string(LoopEventKind k) noexcept;

enum class InputKind : std::uint8_t { kSonar, kPose, kGoal };
std::string_view to_string(InputKind k) noexcept;

// Which fields a kind sets is noted at LoopEventKind; the rest stay zero.
struct LoopEvent {
  LoopEventKind kind = LoopEventKind::kRobotAppeared;
  std::int64_t stamp_ns = 0;
  InputKind input = InputKind::kSonar;
  InputFault fault = InputFault::kNone;
  std::int64_t age_ns = 0;
  std::int64_t compute_ns = 0;
  std::int64_t lateness_ns = 0;
  std::uint64_t count = 0;
  std::uint64_t seq = 0;
  core::Goal goal{};
  transport::RobotId robot_id{};  // set by the loop from the event's slot
};

}  // namespace fuzzynav::server::control
