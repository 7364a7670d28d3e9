#include "core/planner/perception.hpp"

#include <algorithm>
#include <cmath>

namespace fuzzynav::core {

void perceive(const PlannerInput& input, std::span<BearingMemo> bearings,
              Perception& out) noexcept {
  out.point_count = 0;
  out.usable_readings = 0;
  out.invalid_readings = 0;
  out.cone_readings = false;
  out.min_clearance_m = 1e300;
  out.reading_count = std::min(input.readings.size(), kMaxReadings);
  const double radius = input.limits.radius_m;
  for (std::size_t i = 0; i < out.reading_count; ++i) {
    const RangeReading& r = input.readings[i];
    const bool finite = std::isfinite(r.range_m) && std::isfinite(r.bearing_rad) &&
                        std::isfinite(r.mount_x_m) && std::isfinite(r.mount_y_m) &&
                        std::isfinite(r.max_range_m) && std::isfinite(r.min_range_m);
    if (!r.valid || !finite || r.range_m < r.min_range_m || r.max_range_m <= 0.0) {
      ++out.invalid_readings;
      continue;
    }
    ++out.usable_readings;
    out.cone_readings =
        out.cone_readings || (std::isfinite(r.cone_width_rad) && r.cone_width_rad > 0.0);
    if (r.range_m >= r.max_range_m) continue;  // nothing seen within reach
    ObstaclePoint& p = out.points[out.point_count++];
    geometry::Vec2 direction;
    if (i < bearings.size()) {  // a fixed sensor's bearing repeats every step: cos/sin once
      BearingMemo& m = bearings[i];
      if (!(m.bearing_rad == r.bearing_rad)) {
        m.bearing_rad = r.bearing_rad;
        m.cos_bearing = std::cos(r.bearing_rad);
        m.sin_bearing = std::sin(r.bearing_rad);
      }
      direction = {m.cos_bearing, m.sin_bearing};
    } else {
      direction = geometry::unit_vector(r.bearing_rad);
    }
    p.position_m = geometry::Vec2{r.mount_x_m, r.mount_y_m} + r.range_m * direction;
    p.distance_m = p.position_m.norm();
    p.clearance_m = p.distance_m - radius;
    p.angle_rad = geometry::bearing_of(p.position_m);
    p.reading = static_cast<std::uint16_t>(i);
    p.mount_m = {r.mount_x_m, r.mount_y_m};
    p.bearing_rad = r.bearing_rad;
    p.range_m = r.range_m;
    p.half_cone_rad =
        std::isfinite(r.cone_width_rad) ? std::clamp(0.5 * r.cone_width_rad, 0.0, 1.5) : 0.0;
    out.min_clearance_m = std::min(out.min_clearance_m, p.clearance_m);
  }
  const geometry::Pose pose{{input.pose.x_m, input.pose.y_m}, input.pose.theta_rad};
  out.goal_m = geometry::world_to_robot(pose, {input.goal.x_m, input.goal.y_m});
  out.goal_distance_m = out.goal_m.norm();
  out.goal_angle_rad = geometry::bearing_of(out.goal_m);
}

bool goal_way_clear(const Perception& p, double radius_m, double margin_m,
                    double lookahead_m) noexcept {
  if (p.goal_distance_m <= 0.0) return true;
  const double along_max = std::min(1.0, lookahead_m / p.goal_distance_m);
  const geometry::Vec2 origin{0.0, 0.0};
  for (const ObstaclePoint& o : p.obstacles()) {
    const geometry::SegmentCoordinates s =
        geometry::segment_coordinates(origin, p.goal_m, o.position_m);
    if (s.along > 0.0 && s.along < along_max && std::abs(s.lateral_m) < radius_m + margin_m) {
      return false;
    }
  }
  return true;
}

}  // namespace fuzzynav::core
