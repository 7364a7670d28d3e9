#include "sim_client/sensor/range_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fuzzynav::sim {

void validate(const SensorLayout& layout) {
  const std::string where = "sensor layout '" + layout.name + "': ";
  if (layout.sensors.empty()) {
    throw std::invalid_argument(where + "no sensors");
  }
  if (layout.sensors.size() > core::kMaxReadings) {
    throw std::invalid_argument(where + std::to_string(layout.sensors.size()) +
                                " sensors, at most " + std::to_string(core::kMaxReadings));
  }
  if (!(layout.cone_width_rad >= 0.0 && layout.cone_width_rad < std::numbers::pi)) {
    throw std::invalid_argument(where + "cone width must be in [0, 180) degrees");
  }
  if (!(layout.min_range_m >= 0.0 && layout.min_range_m < layout.max_range_m &&
        std::isfinite(layout.max_range_m))) {
    throw std::invalid_argument(where + "ranges must satisfy 0 <= min < max");
  }
  const SensorNoise& n = layout.noise;
  if (!(n.range_stddev_m >= 0.0 && n.range_stddev_fraction >= 0.0 && n.dropout_probability >= 0.0 &&
        n.dropout_probability <= 1.0)) {
    throw std::invalid_argument(where + "noise must be >= 0 and dropout in [0, 1]");
  }
  for (const SensorSpec& s : layout.sensors) {
    if (!std::isfinite(s.bearing_rad) || !std::isfinite(s.mount_x_m) ||
        !std::isfinite(s.mount_y_m)) {
      throw std::invalid_argument(where + "sensor bearing and mount must be finite");
    }
  }
}

SensorLayout make_beam_ring(std::string name, std::size_t beams, double fov_rad) {
  SensorLayout layout;
  layout.name = std::move(name);
  const bool full_circle = fov_rad >= 2.0 * std::numbers::pi - 1e-3;  // 6.2832 in a file
  // A full circle has no end beams to share; a partial fan includes both edges.
  const double step = beams <= 1    ? 0.0
                      : full_circle ? fov_rad / static_cast<double>(beams)
                                    : fov_rad / static_cast<double>(beams - 1);
  const double first =
      full_circle || beams <= 1 ? (beams <= 1 ? 0.0 : -std::numbers::pi + step) : -0.5 * fov_rad;
  for (std::size_t i = 0; i < beams; ++i) {
    layout.sensors.push_back({first + step * static_cast<double>(i), 0.0, 0.0});
  }
  return layout;
}

RangeSensor::RangeSensor(SensorLayout layout, std::uint64_t seed)
    : layout_(std::move(layout)), rng_(seed) {
  validate(layout_);
  for (const SensorSpec& s : layout_.sensors) {
    mount_reach_m_ = std::max(mount_reach_m_, std::hypot(s.mount_x_m, s.mount_y_m));
  }
}

double RangeSensor::true_range(const ObstacleMap& map, const MovingObstacles* movers,
                               const core::Pose2D& pose, std::size_t i) {
  gather(map, pose);
  return cast(map, movers, pose, i);
}

void RangeSensor::gather(const ObstacleMap& map, const core::Pose2D& pose) {
  if (layout_.cone_width_rad > 0.0) {
    map.gather({pose.x_m, pose.y_m}, layout_.max_range_m + mount_reach_m_, candidates_);
  }
}

double RangeSensor::cast(const ObstacleMap& map, const MovingObstacles* movers,
                         const core::Pose2D& pose, std::size_t i) const {
  const SensorSpec& s = layout_.sensors[i];
  const double c = std::cos(pose.theta_rad);
  const double sn = std::sin(pose.theta_rad);
  const Eigen::Vector2d origin(pose.x_m + c * s.mount_x_m - sn * s.mount_y_m,
                               pose.y_m + sn * s.mount_x_m + c * s.mount_y_m);
  const double axis = pose.theta_rad + s.bearing_rad;
  const bool moving = movers != nullptr && !movers->empty();
  if (layout_.cone_width_rad == 0.0) {
    const Eigen::Vector2d dir(std::cos(axis), std::sin(axis));
    const double fixed = map.ray_cast(origin, dir, layout_.max_range_m);
    return moving ? std::min(fixed, movers->ray_cast(origin, dir, fixed)) : fixed;
  }
  const double half = 0.5 * layout_.cone_width_rad;
  const double fixed = map.cone_cast(candidates_, origin, axis, half, layout_.max_range_m);
  return moving ? std::min(fixed, movers->cone_cast(origin, axis, half, fixed)) : fixed;
}

void RangeSensor::sense(const ObstacleMap& map, const MovingObstacles* movers,
                        const core::Pose2D& pose, std::span<core::RangeReading> out) {
  gather(map, pose);
  const SensorNoise& noise = layout_.noise;
  for (std::size_t i = 0; i < layout_.sensors.size() && i < out.size(); ++i) {
    const SensorSpec& s = layout_.sensors[i];
    const double truth = cast(map, movers, pose, i);
    // Draw every random number on every reading, so one sensor's outcome never shifts the
    // stream of the others: the same seed gives the same noise whatever the world.
    const double g = gauss_(rng_);
    const double u = uniform_(rng_);
    core::RangeReading& r = out[i];
    r.bearing_rad = s.bearing_rad;
    r.mount_x_m = s.mount_x_m;
    r.mount_y_m = s.mount_y_m;
    r.min_range_m = layout_.min_range_m;
    r.max_range_m = layout_.max_range_m;
    r.cone_width_rad = layout_.cone_width_rad;
    if (u < noise.dropout_probability) {
      r.range_m = layout_.max_range_m;
      r.valid = false;
      continue;
    }
    if (truth >= layout_.max_range_m) {
      r.range_m = layout_.max_range_m;  // no echo within reach
    } else {
      const double sigma = noise.range_stddev_m + noise.range_stddev_fraction * truth;
      r.range_m = std::clamp(truth + sigma * g, 0.0, layout_.max_range_m);
    }
    r.valid = true;
  }
}

}  // namespace fuzzynav::sim
