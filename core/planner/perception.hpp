#pragma once
// What every planner sees in one step: the range readings turned into obstacle points in the
// robot frame (clearances, i.e. the robot radius subtracted), and the goal in the robot frame.
// A reading at or beyond its max range means "nothing seen": usable, but not an obstacle.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/geometry/frames.hpp"
#include "core/planner/local_state.hpp"
#include "core/planner/planner.hpp"

namespace fuzzynav::core {

// No default member values: a step's Perception holds kMaxReadings of them and fills only
// point_count (zeroing them all cost more than the fuzzy planner's per-point work at 16 readings).
struct ObstaclePoint {
  geometry::Vec2 position_m;  // robot frame: reading_point(mount_m, bearing_rad, range_m)
  double distance_m;          // from the robot centre
  double clearance_m;         // distance - radius; <= 0 means contact
  double angle_rad;           // bearing from the robot centre, (-pi, pi]
  std::uint16_t reading;      // index of the reading it came from (kMemoryPoint: the navigator's)
  // The reading itself: a sonar return may come from anywhere across its cone.
  geometry::Vec2 mount_m;
  double bearing_rad;
  double range_m;
  double half_cone_rad;
};

// ObstaclePoint::reading of a point the navigator adds from its obstacle memory.
inline constexpr std::uint16_t kMemoryPoint = 0xFFFF;
// ... and of one it predicts for a moving obstacle (moving_obstacles.hpp): the fuzzy obstacle
// unit judges it, the braking governor does not (it judges where things are).
inline constexpr std::uint16_t kPredictedPoint = 0xFFFE;

// A point the navigator adds (kMemoryPoint, kPredictedPoint) at q (robot frame), as if a narrow
// beam from the robot's centre had seen it; `shrink_m` more is taken off its clearance.
inline ObstaclePoint added_point(const geometry::Vec2& q, double radius_m, double shrink_m,
                                 std::uint16_t reading) noexcept {
  ObstaclePoint o;
  o.position_m = q;
  o.distance_m = q.norm();
  o.clearance_m = o.distance_m - radius_m - shrink_m;
  o.angle_rad = geometry::bearing_of(q);
  o.reading = reading;
  o.mount_m = {0.0, 0.0};
  o.bearing_rad = o.angle_rad;
  o.range_m = o.distance_m;
  o.half_cone_rad = 0.0;
  return o;
}

// points beyond point_count are uninitialised (`Perception p{};` zeroes them, for tests).
struct Perception {
  std::array<ObstaclePoint, kMaxReadings> points;
  std::size_t point_count = 0;
  std::size_t reading_count = 0;     // readings considered (at most kMaxReadings)
  std::size_t usable_readings = 0;   // valid, obstacle or "nothing seen"
  std::size_t invalid_readings = 0;  // invalid flag, NaN/inf, or below min range
  bool cone_readings = false;        // a usable reading has a cone (sonar), not a narrow beam
  double min_clearance_m = 1e300;
  geometry::Vec2 goal_m{0.0, 0.0};  // goal in the robot frame
  double goal_distance_m = 0.0;
  double goal_angle_rad = 0.0;

  std::span<const ObstaclePoint> obstacles() const noexcept { return {points.data(), point_count}; }
};

// Fills `out` from the input (pose and goal must be finite; checked by the caller).
// `bearings` (LocalState::bearings) keeps the cos and sin of the readings' bearings across steps.
void perceive(const PlannerInput& input, std::span<BearingMemo> bearings, Perception& out) noexcept;

// True when no obstacle point bars the straight way from the robot to the goal within
// lookahead_m: none lies on that part of the way closer laterally than radius + margin.
// (The near part is what the robot can judge: far points are few and sparse with sonar, and
// the whole way across a cluttered field is almost never seen clear.)
bool goal_way_clear(const Perception& p, double radius_m, double margin_m,
                    double lookahead_m) noexcept;

}  // namespace fuzzynav::core
