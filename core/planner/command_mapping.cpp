#include "core/planner/command_mapping.hpp"

#include <algorithm>
#include <cmath>

namespace fuzzynav::core {

namespace {

double finite_or(double v, double fallback) noexcept {
  return std::isfinite(v) ? v : fallback;
}

double rate_limit(double target, double previous, double max_rate, double dt_s) noexcept {
  const double step = max_rate * dt_s;
  return std::clamp(target, previous - step, previous + step);
}

}  // namespace

double step_dt_s(const PlannerState& state, std::int64_t now_ns,
                 const CommandParams& params) noexcept {
  if (state.last_step_ns < 0) return std::clamp(params.first_step_dt_s, kMinStepDtS, kMaxStepDtS);
  // In double: the difference of two arbitrary stamps may not fit an int64.
  const double dt = (static_cast<double>(now_ns) - static_cast<double>(state.last_step_ns)) * 1e-9;
  return std::clamp(dt, kMinStepDtS, kMaxStepDtS);
}

double heading_to_steering(double heading_error_rad, const CommandParams& params) noexcept {
  return std::clamp(finite_or(heading_error_rad, 0.0) / params.heading_full_turn_rad, -1.0, 1.0);
}

double braking_speed_fraction(const Perception& perception, const RobotLimits& limits,
                              const CommandParams& params) noexcept {
  const double band_m = limits.radius_m + params.side_margin_m;
  double free_m = 1e300;  // travel before the disc (plus side margin) touches a point
  // Free travel beyond this does not limit the speed; points that cannot be closer are skipped
  // (a point of the band is at least sqrt(|q|^2 - band^2) ahead, |q| >= range - |mount|).
  const double enough_m =
      limits.max_linear_mps * limits.max_linear_mps / (2.0 * limits.max_linear_accel_mps2) +
      params.stop_margin_m;
  for (const ObstaclePoint& o : perception.obstacles()) {
    const double reach_m = std::max(0.0, o.range_m - o.mount_m.norm());
    if (reach_m * reach_m - band_m * band_m >= (enough_m + band_m) * (enough_m + band_m)) continue;
    // The return may come from the cone's axis or either edge: assume the worst of the three
    // (a narrow beam's edges are its axis, and the axis point is the perceived point).
    const auto reach = [&](const geometry::Vec2& q) {
      if (q.x() <= 0.0 || std::abs(q.y()) >= band_m) return;
      free_m = std::min(free_m, q.x() - std::sqrt(band_m * band_m - q.y() * q.y()));
    };
    reach(o.position_m);
    if (o.half_cone_rad == 0.0) continue;
    for (const double side : {-1.0, 1.0}) {
      reach(geometry::reading_point(o.mount_m, o.bearing_rad + side * o.half_cone_rad, o.range_m));
    }
  }
  if (free_m > 1e299) return 1.0;
  const double room_m = std::max(0.0, free_m - params.stop_margin_m);
  return std::min(1.0,
                  std::sqrt(2.0 * limits.max_linear_accel_mps2 * room_m) / limits.max_linear_mps);
}

Command map_command(const MotionRequest& request, const PlannerInput& input,
                    const PlannerState& state, const CommandParams& params, double goal_distance_m,
                    double dt_s) noexcept {
  const RobotLimits& lim = input.limits;
  const double tau = std::clamp(finite_or(request.steering, 0.0), -1.0, 1.0);
  double fraction = std::clamp(finite_or(request.speed_fraction, 0.0), 0.0, 1.0);
  fraction *= 1.0 - params.turn_slowdown * std::abs(tau);
  if (params.goal_slowdown_m > 0.0 && goal_distance_m < params.goal_slowdown_m) {
    fraction *= std::max(params.min_goal_speed_fraction, goal_distance_m / params.goal_slowdown_m);
  }
  // The previous command is the reference for acceleration limits; on the first step, the
  // measured velocity.
  const bool first = state.last_step_ns < 0;
  const double v_prev = first ? finite_or(input.linear_mps, 0.0) : state.last_command.linear_mps;
  const double w_prev =
      first ? finite_or(input.angular_radps, 0.0) : state.last_command.angular_radps;

  Command cmd;
  cmd.steering = tau;
  const double v_target = fraction * lim.max_linear_mps;
  if (lim.drive == DriveType::kAckermann) {
    // Fixed curvature from the steering angle; speed is reduced if the turn rate would exceed
    // its limit, so the path curvature is what the planner asked for.
    const double curvature = std::tan(tau * lim.max_steer_rad) / lim.wheelbase_m;
    double v = rate_limit(v_target, v_prev, lim.max_linear_accel_mps2, dt_s);
    v = std::clamp(v, 0.0, lim.max_linear_mps);
    if (std::abs(curvature * v) > lim.max_angular_radps) {
      v = lim.max_angular_radps / std::abs(curvature);
    }
    cmd.linear_mps = v;
    cmd.angular_radps = curvature * v;
  } else {
    const double w_target = tau * lim.max_angular_radps;
    cmd.linear_mps = std::clamp(rate_limit(v_target, v_prev, lim.max_linear_accel_mps2, dt_s), 0.0,
                                lim.max_linear_mps);
    cmd.angular_radps = std::clamp(rate_limit(w_target, w_prev, lim.max_angular_accel_radps2, dt_s),
                                   -lim.max_angular_radps, lim.max_angular_radps);
  }
  if (!std::isfinite(cmd.linear_mps) || !std::isfinite(cmd.angular_radps)) return Command{};
  return cmd;
}

}  // namespace fuzzynav::core
