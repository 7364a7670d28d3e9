#pragma once
// The state of the local planners (LocalPlanner: fuzzy, APF, VFH+): what their shared step
// keeps between steps for one robot. APF keeps nothing more; the fuzzy planner and VFH+ derive
// their own states from it (FuzzyPlanner::State, VfhPlanner::State). Only the planner makes
// them (LocalPlanner::make_state()).
//
// What make_state() allocates per robot (x86-64, shipped rules; sizeof bounds checked and
// the totals printed by tests/planner/planner_state_test.cpp):
//   APF: LocalState 6.2 kB;  VFH+: VfhPlanner::State 6.4 kB;
//   fuzzy: FuzzyPlanner::State 24.8 kB (of it the per-reading evaluations 16 kB), and the
//   buffers of its four fuzzy::Workspace 4.6 kB: 29.4 kB.
// Mode navigator adds the NavigationState the state owns, 0.55 MB (the obstacle memory's grid
// and the search's arrays); modes paper and escape have none.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>

#include "core/planner/planner.hpp"

namespace fuzzynav::core {

struct NavigationState;  // navigator.hpp

// The cos and sin of a reading's bearing: a sensor fixed on the robot repeats its bearing, so
// perception computes them once (valid while the reading's bearing equals bearing_rad).
struct BearingMemo {
  double bearing_rad = std::numeric_limits<double>::quiet_NaN();
  double cos_bearing = 1.0;
  double sin_bearing = 0.0;
};

// The plain memory of the shared step, restored to these defaults by LocalPlanner::reset().
struct LocalMemory {
  Command last_command;            // for acceleration limits
  std::int64_t last_step_ns = -1;  // -1: first step
  // Trap detection (progress to the goal stalls, or oscillation) and escape.
  double best_goal_distance_m = 1e300;
  std::int64_t best_progress_ns = 0;
  double heading_integral_rad = 0.0;
  std::uint32_t trap_events = 0;
  bool escaping = false;
  std::int8_t escape_side = 0;  // +1 follow the boundary on the left, -1 on the right
  double escape_start_goal_distance_m = 0.0;
  std::int64_t escape_start_ns = 0;
  // mode navigator: when the braking governor began blocking the way ahead (-1: it does not).
  std::int64_t blocked_since_ns = -1;
  // Perception's per-reading bearings (24 bytes per reading, 6 kB).
  std::array<BearingMemo, kMaxReadings> bearings{};
};

class LocalPlanner;

struct LocalState : PlannerState, LocalMemory {
  ~LocalState() override;

  // mode navigator: this robot's obstacle memory and way search, made with the state; null
  // in the other modes. The navigator resets it itself on a new goal.
  std::unique_ptr<NavigationState> navigation;

 protected:
  explicit LocalState(const LocalPlanner& maker) noexcept;

 private:
  friend class LocalPlanner;
};

}  // namespace fuzzynav::core
