#pragma once
// Frames: the world (pose, goal) and the robot (sensor mounts, bearings), 2-D rigid motions.
#include <Eigen/Core>
#include <cmath>

#include "core/geometry/angle.hpp"

namespace fuzzynav::core::geometry {

using Vec2 = Eigen::Vector2d;

struct Pose {
  Vec2 position_m{0.0, 0.0};
  double heading_rad = 0.0;
};

inline Vec2 unit_vector(double angle_rad) noexcept {
  return {std::cos(angle_rad), std::sin(angle_rad)};
}

// A point seen by a sensor mounted at `mount_m` (robot frame) along `bearing_rad` at
// `range_m`, expressed in the robot frame.
inline Vec2 reading_point(const Vec2& mount_m, double bearing_rad, double range_m) noexcept {
  return mount_m + range_m * unit_vector(bearing_rad);
}

inline Vec2 robot_to_world(const Pose& robot, const Vec2& p_robot) noexcept {
  const double c = std::cos(robot.heading_rad);
  const double s = std::sin(robot.heading_rad);
  return robot.position_m +
         Vec2{c * p_robot.x() - s * p_robot.y(), s * p_robot.x() + c * p_robot.y()};
}

inline Vec2 world_to_robot(const Pose& robot, const Vec2& p_world) noexcept {
  const double c = std::cos(robot.heading_rad);
  const double s = std::sin(robot.heading_rad);
  const Vec2 d = p_world - robot.position_m;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

// Bearing of a robot-frame point, in (-pi, pi]; 0 for the origin.
inline double bearing_of(const Vec2& p) noexcept {
  return (p.x() == 0.0 && p.y() == 0.0) ? 0.0 : std::atan2(p.y(), p.x());
}

// Position of `p` relative to the segment origin -> end: `along` as a fraction of the segment
// length (0 at the origin, 1 at the end; may be outside [0, 1]) and the signed lateral
// distance (positive to the left of the direction of travel). A zero-length segment gives
// along = 0 and lateral = |p - origin|.
struct SegmentCoordinates {
  double along = 0.0;
  double lateral_m = 0.0;
};

inline SegmentCoordinates segment_coordinates(const Vec2& origin, const Vec2& end,
                                              const Vec2& p) noexcept {
  const Vec2 d = end - origin;
  const double length = d.norm();
  const Vec2 q = p - origin;
  if (length <= 0.0) return {0.0, q.norm()};
  const Vec2 u = d / length;
  return {q.dot(u) / length, u.x() * q.y() - u.y() * q.x()};
}

}  // namespace fuzzynav::core::geometry
