#include "sim_client/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/geometry/angle.hpp"

namespace fuzzynav::sim {
namespace {

double approach(double current, double target, double max_delta) {
  return current + std::clamp(target - current, -max_delta, max_delta);
}

}  // namespace

Kinematics::Kinematics(const core::RobotLimits& limits) : limits_(limits) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(limits.radius_m) || !positive(limits.max_linear_mps) ||
      !positive(limits.max_angular_radps) || !positive(limits.max_linear_accel_mps2) ||
      !positive(limits.max_angular_accel_radps2)) {
    throw std::invalid_argument("robot limits must be finite and > 0");
  }
  if (limits.drive == core::DriveType::kAckermann &&
      (!positive(limits.wheelbase_m) || !positive(limits.max_steer_rad) ||
       limits.max_steer_rad >= 0.5 * std::numbers::pi)) {
    throw std::invalid_argument("car-like robot needs wheelbase > 0 and 0 < max steer < 90 deg");
  }
}

bool Kinematics::step(RobotState& state, const core::Command& command, double dt_s) const noexcept {
  const bool usable = std::isfinite(command.linear_mps) && std::isfinite(command.angular_radps);
  const double v_cmd =
      usable ? std::clamp(command.linear_mps, -limits_.max_linear_mps, limits_.max_linear_mps)
             : 0.0;
  double w_cmd = usable ? std::clamp(command.angular_radps, -limits_.max_angular_radps,
                                     limits_.max_angular_radps)
                        : 0.0;
  const double v = approach(state.linear_mps, v_cmd, limits_.max_linear_accel_mps2 * dt_s);
  if (limits_.drive == core::DriveType::kAckermann) {
    // The car follows the commanded curvature as far as the steering allows: w = v tan(d) / L.
    const double max_curvature = std::tan(limits_.max_steer_rad) / limits_.wheelbase_m;
    const double curvature =
        std::abs(v_cmd) > 1e-6 ? std::clamp(w_cmd / v_cmd, -max_curvature, max_curvature) : 0.0;
    w_cmd = curvature * v;
  }
  double w = approach(state.angular_radps, w_cmd, limits_.max_angular_accel_radps2 * dt_s);
  if (limits_.drive == core::DriveType::kAckermann) {
    const double max_w = std::abs(v) * std::tan(limits_.max_steer_rad) / limits_.wheelbase_m;
    w = std::clamp(w, -max_w, max_w);
  }
  // Exact integration of constant (v, w) over the step: an arc, or a line when w ~ 0.
  const double theta = state.pose.theta_rad;
  const double dtheta = w * dt_s;
  if (std::abs(dtheta) > 1e-9) {
    const double r = v / w;
    state.pose.x_m += r * (std::sin(theta + dtheta) - std::sin(theta));
    state.pose.y_m -= r * (std::cos(theta + dtheta) - std::cos(theta));
  } else {
    state.pose.x_m += v * dt_s * std::cos(theta + 0.5 * dtheta);
    state.pose.y_m += v * dt_s * std::sin(theta + 0.5 * dtheta);
  }
  state.pose.theta_rad = core::geometry::normalize_angle(theta + dtheta);
  state.linear_mps = v;
  state.angular_radps = w;
  return usable;
}

}  // namespace fuzzynav::sim
