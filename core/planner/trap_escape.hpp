#pragma once
// Beyond the paper: detection of being trapped in a local minimum, and an escape. Trapped =
// no progress to the goal for stall_time_s (or spinning) with an obstacle near. Escaping,
// the robot drives (trap.behaviour) either with the planner itself towards the goal turned by
// side_goal_angle_rad to the escape side (side_goal, the default), or by Bug-like boundary
// following (boundary). It leaves once closer to the goal than where it was trapped and the
// near part of the straight way is clear; it hands back to the planner, with a fresh progress
// window, when it loses the boundary (open space) or times out; the next trap takes the other
// side. BARN, 200 worlds, ring16 / lidar72 success: first version (side flip on timeout, whole
// way clear to leave) 66 / 66 %; these rules with boundary following 78 / 74.5 %; side_goal
// 80 / 81 % (paper mode 82 / 82 %; seed 7: 78.5 / 82.5 % against 81.5 / 82 %).
#include <cstdint>

#include "core/planner/command_mapping.hpp"
#include "core/planner/local_state.hpp"
#include "core/planner/perception.hpp"
#include "core/planner/planner.hpp"
#include "core/planner/planner_config.hpp"

namespace fuzzynav::core {

// Updates the trap bookkeeping in `state` for one step; returns true while escaping.
// Trapped = the goal distance has not dropped by progress_m for stall_time_s, or the robot
// has turned more than spin_limit_rad net without such progress (loops, oscillation), and
// some obstacle is near enough to follow.
bool update_trap(const Perception& perception, const PlannerInput& input, LocalMemory& state,
                 const TrapParams& params, double barrier_margin_m, std::int64_t now_ns,
                 double dt_s) noexcept;

// Clears the trap bookkeeping (goal reached, no goal).
void reset_trap(LocalMemory& state, std::int64_t now_ns) noexcept;

// Boundary following on side state.escape_side (+1: obstacle on the left).
MotionRequest follow_boundary(const Perception& perception, const LocalMemory& state,
                              const TrapParams& params, const CommandParams& command) noexcept;

}  // namespace fuzzynav::core
