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

// Stopping distance from full speed plus the stop margin: free travel beyond it does not limit
// the speed.
double stopping_horizon_m(const RobotLimits& limits, const CommandParams& params) noexcept {
  return limits.max_linear_mps * limits.max_linear_mps / (2.0 * limits.max_linear_accel_mps2) +
         params.stop_margin_m;
}

// The largest speed fraction that stops within free_m less the stop margin (1e300: no limit).
double fraction_for_free_travel(double free_m, const RobotLimits& limits,
                                const CommandParams& params) noexcept {
  if (free_m > 1e299) return 1.0;
  const double room_m = std::max(0.0, free_m - params.stop_margin_m);
  return std::min(1.0,
                  std::sqrt(2.0 * limits.max_linear_accel_mps2 * room_m) / limits.max_linear_mps);
}

// Half-width of the band swept by the disc that a point must stay out of: the radius plus a
// margin for how well the point's place is known. A sonar return (a cone) may come from
// anywhere across its arc, so its margin is wider than a narrow beam's; a memory point was
// fused from the scan's kind of readings: from cones if any reading has one (its own margin:
// a fused cell is placed better than one cone's arc), else from beams.
double band_of(const ObstaclePoint& o, const Perception& perception, const RobotLimits& limits,
               const CommandParams& params) noexcept {
  if (o.reading == kMemoryPoint) {
    return limits.radius_m +
           (perception.cone_readings ? params.memory_side_margin_m : params.beam_side_margin_m);
  }
  return limits.radius_m +
         (o.half_cone_rad == 0.0 ? params.beam_side_margin_m : params.side_margin_m);
}

// The widest band of any point (for the cheap skip tests).
double widest_band(const RobotLimits& limits, const CommandParams& params) noexcept {
  return limits.radius_m +
         std::max({params.side_margin_m, params.beam_side_margin_m, params.memory_side_margin_m});
}

// reach(q, band) for every obstacle point that skip(o) keeps: the perceived point and, for a
// cone, both edges (the return may come from anywhere across it: assume the worst of the
// three), with the point's band (band_of).
template <typename Skip, typename Reach>
void for_each_return(const Perception& perception, const RobotLimits& limits,
                     const CommandParams& params, Skip skip, Reach reach) noexcept {
  for (const ObstaclePoint& o : perception.obstacles()) {
    if (o.reading == kPredictedPoint || skip(o)) continue;
    const double band_m = band_of(o, perception, limits, params);
    reach(o.position_m, band_m);
    if (o.half_cone_rad == 0.0) continue;
    for (const double side : {-1.0, 1.0}) {
      reach(geometry::reading_point(o.mount_m, o.bearing_rad + side * o.half_cone_rad, o.range_m),
            band_m);
    }
  }
}

}  // namespace

double step_dt_s(const LocalMemory& state, std::int64_t now_ns,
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
  const double widest_m = widest_band(limits, params);
  double free_m = 1e300;  // travel before the disc (plus side margin) touches a point
  const double enough_m = stopping_horizon_m(limits, params);
  // Points that cannot be closer are skipped (a point of the band is at least
  // sqrt(|q|^2 - band^2) ahead, |q| >= range - |mount|); a narrow beam's edges are its axis.
  for_each_return(
      perception, limits, params,
      [&](const ObstaclePoint& o) {
        const double reach_m = std::max(0.0, o.range_m - o.mount_m.norm());
        return reach_m * reach_m - widest_m * widest_m >=
               (enough_m + widest_m) * (enough_m + widest_m);
      },
      [&](const geometry::Vec2& q, double band_m) {
        if (q.x() <= 0.0 || std::abs(q.y()) >= band_m) return;
        free_m = std::min(free_m, q.x() - std::sqrt(band_m * band_m - q.y() * q.y()));
      });
  return fraction_for_free_travel(free_m, limits, params);
}

double arc_braking_speed_fraction(const Perception& perception, const RobotLimits& limits,
                                  const CommandParams& params, double curvature) noexcept {
  if (!std::isfinite(curvature) || std::abs(curvature) < 1e-3) {
    return braking_speed_fraction(perception, limits, params);
  }
  const double widest_m = widest_band(limits, params);
  const double radius_of_arc = 1.0 / curvature;  // signed: centre at (0, R)
  const double r_abs = std::abs(radius_of_arc);
  const double enough_m = stopping_horizon_m(limits, params);
  double free_m = 1e300;  // arc length before the disc touches a point
  const auto reach = [&](const geometry::Vec2& q, double band_m) {
    // Lateral distance from the arc the centre follows, and the arc length to the point.
    const geometry::Vec2 d{q.x(), q.y() - radius_of_arc};
    const double lateral = std::abs(d.norm() - r_abs);
    if (lateral >= band_m) return;
    // Angle swept from the start (centre at (0, R), start at the origin) to the point.
    double phi = std::atan2(q.x(), curvature > 0.0 ? radius_of_arc - q.y() : q.y() - radius_of_arc);
    if (phi < 0.0) phi += 2.0 * M_PI;
    const double s = r_abs * phi - std::sqrt(band_m * band_m - lateral * lateral);
    if (s > enough_m + band_m) return;
    free_m = std::min(free_m, std::max(0.0, s));
  };
  for_each_return(
      perception, limits, params,
      [&](const ObstaclePoint& o) { return o.distance_m - widest_m > enough_m + widest_m; }, reach);
  return fraction_for_free_travel(free_m, limits, params);
}

Command map_command(const MotionRequest& request, const PlannerInput& input,
                    const LocalMemory& state, const CommandParams& params, double goal_distance_m,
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
  // Exact limits whatever the rounding above (Ackermann: max_angular / |curvature| * curvature
  // may land one ulp beyond the limit); the curvature changes by at most that ulp.
  cmd.linear_mps = std::clamp(cmd.linear_mps, 0.0, lim.max_linear_mps);
  cmd.angular_radps = std::clamp(cmd.angular_radps, -lim.max_angular_radps, lim.max_angular_radps);
  return cmd;
}

}  // namespace fuzzynav::core
