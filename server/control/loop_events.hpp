#pragma once
// Events the control thread reports without doing I/O: pushed into a lock-free SPSC queue,
// formatted and rate-limited by a non-real-time logging thread (lifecycle/event_logger).
#include <cstdint>
#include <string_view>

#include "server/control/input_validation.hpp"
#include "server/transport/fixed_string.hpp"

namespace fuzzynav::server::control {

enum class LoopEventKind : std::uint8_t {
  kRobotAppeared,
  kRobotExpired,  // value_a: ns since last heard; its slot is free again
  kInputStale,    // detail: 0 sonar, 1 pose; value_a: age ns
  kInputFresh,
  kInvalidSample,  // fault; detail: 0 sonar, 1 pose, 2 goal
  kGoalSet,        // value_a, value_b: goal x, y in mm; detail: 1 set, 0 cleared
  kGoalReached,
  kOverrun,       // value_a: compute ns, value_b: lateness ns
  kSkippedSlots,  // value_a: slots skipped
  kOverrunStop,   // K consecutive misses: safe stop to every robot
  kOverrunRecovered,
  kOutboxFull,
  kConfigSwapped,
  kRobotTableFull,  // a new robot was refused: every slot live, none stale enough to evict
  kRobotEvicted,    // value_a: ns since last heard; its slot went to a new robot
};
inline constexpr std::size_t kLoopEventKindCount = 15;

std::string_view to_string(LoopEventKind k) noexcept;

struct LoopEvent {
  LoopEventKind kind = LoopEventKind::kRobotAppeared;
  transport::RobotId robot_id;
  std::int64_t stamp_ns = 0;
  std::int64_t value_a = 0;
  std::int64_t value_b = 0;
  std::uint8_t detail = 0;
  InputFault fault = InputFault::kNone;
};

}  // namespace fuzzynav::server::control
