#include "core/planner/trap_escape.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/angle.hpp"

namespace fuzzynav::core {

namespace {

constexpr double kNsPerS = 1e9;
// Beyond this many follow clearances the boundary counts as lost.
constexpr double kLostBoundaryFactor = 3.0;

// Which side to keep the boundary on: the one whose direction of travel along the nearest
// obstacle (its tangent) points closer to the goal, as a Bug algorithm turns towards it.
std::int8_t choose_side(const Perception& p) noexcept {
  const ObstaclePoint* nearest = nullptr;
  for (const ObstaclePoint& o : p.obstacles()) {
    if (nearest == nullptr || o.clearance_m < nearest->clearance_m) nearest = &o;
  }
  if (nearest == nullptr) return p.goal_angle_rad >= 0.0 ? std::int8_t{-1} : std::int8_t{1};
  // Boundary on the left (+1): travel along nearest - pi/2; on the right: nearest + pi/2.
  const double left =
      std::abs(geometry::angle_diff(p.goal_angle_rad, nearest->angle_rad - geometry::kPi / 2.0));
  const double right =
      std::abs(geometry::angle_diff(p.goal_angle_rad, nearest->angle_rad + geometry::kPi / 2.0));
  return left <= right ? std::int8_t{1} : std::int8_t{-1};
}

}  // namespace

void reset_trap(LocalMemory& state, std::int64_t now_ns) noexcept {
  state.best_goal_distance_m = 1e300;
  state.best_progress_ns = now_ns;
  state.heading_integral_rad = 0.0;
  state.escaping = false;
  state.escape_side = 0;
}

namespace {

// A fresh progress window from the current goal distance.
void restart_window(LocalMemory& state, double goal_distance_m, std::int64_t now_ns) noexcept {
  state.best_goal_distance_m = goal_distance_m;
  state.best_progress_ns = now_ns;
  state.heading_integral_rad = 0.0;
}

// A boundary to follow: some point within the distance at which follow_boundary still
// tracks one (beyond it, it has lost the boundary).
bool boundary_near(const Perception& p, const TrapParams& params) noexcept {
  return p.min_clearance_m < kLostBoundaryFactor * params.follow_clearance_m;
}

}  // namespace

bool update_trap(const Perception& perception, const PlannerInput& input, LocalMemory& state,
                 const TrapParams& params, double barrier_margin_m, std::int64_t now_ns,
                 double dt_s) noexcept {
  const double d = perception.goal_distance_m;
  if (state.best_goal_distance_m > 1e299 || state.last_step_ns < 0) {
    restart_window(state, d, now_ns);
  }
  if (state.last_step_ns >= 0)
    state.heading_integral_rad += state.last_command.angular_radps * dt_s;

  if (state.escaping) {
    const bool closer = d < state.escape_start_goal_distance_m - params.leave_margin_m;
    const bool leave = closer && goal_way_clear(perception, input.limits.radius_m, barrier_margin_m,
                                                params.leave_lookahead_m);
    // Timed out: the planner gets the robot back with a fresh window (rather than the
    // boundary being followed back the other way, which returns the robot to the trap); a
    // new trap takes the other side.
    const bool timed_out =
        (static_cast<double>(now_ns) - static_cast<double>(state.escape_start_ns)) >
        params.escape_timeout_s * kNsPerS;
    // Lost the boundary (open space): following it no longer leads anywhere.
    if (!leave && !timed_out && boundary_near(perception, params)) return true;
    state.escaping = false;
    restart_window(state, d, now_ns);
    return false;
  }

  if (d < state.best_goal_distance_m - params.progress_m) {
    restart_window(state, d, now_ns);
    return false;
  }
  const bool stalled = (static_cast<double>(now_ns) - static_cast<double>(state.best_progress_ns)) >
                       params.stall_time_s * kNsPerS;
  const bool spinning = std::abs(state.heading_integral_rad) > params.spin_limit_rad;
  if (!stalled && !spinning) return false;
  if (!boundary_near(perception, params)) {
    // Stalled in the open: there is no boundary to follow, the planner keeps the robot.
    state.best_progress_ns = now_ns;
    state.heading_integral_rad = 0.0;
    return false;
  }

  state.escaping = true;
  ++state.trap_events;
  state.escape_start_goal_distance_m = std::min(d, state.best_goal_distance_m);
  state.escape_start_ns = now_ns;
  // Alternate the preferred side on repeated traps so a bad first choice is not repeated.
  const std::int8_t side = choose_side(perception);
  state.escape_side = (state.trap_events % 2 == 1) ? side : static_cast<std::int8_t>(-side);
  return true;
}

MotionRequest follow_boundary(const Perception& perception, const LocalMemory& state,
                              const TrapParams& params, const CommandParams& command) noexcept {
  const double s = state.escape_side >= 0 ? 1.0 : -1.0;
  // The nearest point on the boundary side (and ahead of the robot's beam), and whether the
  // front is blocked.
  const ObstaclePoint* nearest = nullptr;
  bool front_blocked = false;
  for (const ObstaclePoint& o : perception.obstacles()) {
    const double side_angle = s * o.angle_rad;  // > 0 on the boundary side
    if (std::abs(o.angle_rad) < geometry::kPi / 6.0 && o.clearance_m < params.follow_clearance_m) {
      front_blocked = true;
    }
    if (side_angle > -geometry::kPi / 6.0 &&
        (nearest == nullptr || o.clearance_m < nearest->clearance_m)) {
      nearest = &o;
    }
  }
  double heading;
  double speed = 0.6;
  if (front_blocked) {
    heading = -s * geometry::kPi / 2.0;  // turn away from the boundary side
    speed = 0.0;
  } else if (nearest == nullptr ||
             nearest->clearance_m > kLostBoundaryFactor * params.follow_clearance_m) {
    heading = s * geometry::kPi / 4.0;  // lost the boundary: curve back towards it
  } else {
    // Tangent to the boundary, bent towards it when too far and away when too close.
    const double error_m = nearest->clearance_m - params.follow_clearance_m;
    const double bend = std::clamp(2.0 * error_m, -geometry::kPi / 4.0, geometry::kPi / 4.0);
    heading = geometry::normalize_angle(nearest->angle_rad - s * geometry::kPi / 2.0 + s * bend);
    speed *= std::clamp(nearest->clearance_m / params.follow_clearance_m, 0.2, 1.0);
  }
  MotionRequest r;
  r.steering = heading_to_steering(heading, command);
  r.speed_fraction = speed * std::max(0.0, std::cos(heading));
  return r;
}

}  // namespace fuzzynav::core
