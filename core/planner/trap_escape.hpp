#pragma once
// Beyond the paper: detection of being trapped in a local minimum, and an escape by boundary
// following (Bug-like): the robot keeps the obstacle on one side until it is closer to the
// goal than where it was trapped and the near part of the straight way to the goal is clear.
// The escape hands the robot back to the planner, with a fresh progress window, when it
// loses the boundary (open space: nothing to follow) or times out; the next trap takes the
// other side. A stall with no boundary near starts no escape. (The first version flipped
// sides on timeout and required the whole way to be clear: it followed boundaries back into
// the trap and almost never left; see the final report of issue 4 / README for BARN figures.)
#include <cstdint>

#include "core/planner/command_mapping.hpp"
#include "core/planner/perception.hpp"
#include "core/planner/planner.hpp"
#include "core/planner/planner_config.hpp"

namespace fuzzynav::core {

// Updates the trap bookkeeping in `state` for one step; returns true while escaping.
// Trapped = the goal distance has not dropped by progress_m for stall_time_s, or the robot
// has turned more than spin_limit_rad net without such progress (loops, oscillation), and
// some obstacle is near enough to follow.
bool update_trap(const Perception& perception, const PlannerInput& input, PlannerState& state,
                 const TrapParams& params, double barrier_margin_m, std::int64_t now_ns,
                 double dt_s) noexcept;

// Clears the trap bookkeeping (goal reached, no goal).
void reset_trap(PlannerState& state, std::int64_t now_ns) noexcept;

// Boundary following on side state.escape_side (+1: obstacle on the left).
MotionRequest follow_boundary(const Perception& perception, const PlannerState& state,
                              const TrapParams& params, const CommandParams& command) noexcept;

}  // namespace fuzzynav::core
