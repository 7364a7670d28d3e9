#include "sim_client/episode/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/angle.hpp"

namespace fuzzynav::sim {

double path_length_m(std::span<const PathSample> path) noexcept {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    length += std::hypot(path[i].x_m - path[i - 1].x_m, path[i].y_m - path[i - 1].y_m);
  }
  return length;
}

double mean_squared_angular_acceleration(std::span<const PathSample> path) noexcept {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double dt = path[i].t_s - path[i - 1].t_s;
    if (dt <= 0.0) {
      continue;
    }
    const double accel = (path[i].angular_radps - path[i - 1].angular_radps) / dt;
    sum += accel * accel;
    ++n;
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

double heading_change_sq_sum(std::span<const PathSample> path) noexcept {
  double sum = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double d = core::geometry::normalize_angle(path[i].theta_rad - path[i - 1].theta_rad);
    sum += d * d;
  }
  return sum;
}

double barn_metric(bool success, double optimal_time_s, double time_s) noexcept {
  if (!success || !(optimal_time_s > 0.0) || !std::isfinite(time_s)) {
    return 0.0;
  }
  return optimal_time_s / std::clamp(time_s, 2.0 * optimal_time_s, 8.0 * optimal_time_s);
}

}  // namespace fuzzynav::sim
