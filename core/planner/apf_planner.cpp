#include "core/planner/apf_planner.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/angle.hpp"

namespace fuzzynav::core {

PlanResult ApfPlanner::plan(const Perception& perception, const PlannerInput& /*input*/,
                            LocalState& /*state*/, Diagnostics& diag) const noexcept {
  const ApfParams& p = config().apf;
  // Attraction: -grad of k/2 |x - g|^2, with constant magnitude beyond the saturation distance.
  const double d = perception.goal_distance_m;
  geometry::Vec2 force = p.attractive_gain * perception.goal_m;
  if (d > p.attractive_saturation_m) force *= p.attractive_saturation_m / d;

  // Repulsion: -grad of eta/2 (1/rho - 1/rho0)^2 = eta (1/rho - 1/rho0) / rho^2 * (away).
  bool repelled = false;
  double ahead_clearance = 1e300;
  for (const ObstaclePoint& o : perception.obstacles()) {
    const double rho = std::max(o.clearance_m, p.min_clearance_m);
    if (std::abs(o.angle_rad) < geometry::kPi / 3.0) {
      ahead_clearance = std::min(ahead_clearance, o.clearance_m);
    }
    if (rho >= p.influence_distance_m || o.distance_m <= 0.0) continue;
    repelled = true;
    const double magnitude =
        p.repulsive_gain * (1.0 / rho - 1.0 / p.influence_distance_m) / (rho * rho);
    force -= magnitude * (o.position_m / o.distance_m);
    // Diagnostic analogue of dangerousness: 1 at contact, 0 at rho0.
    const double danger = 1.0 - rho / p.influence_distance_m;
    if (o.reading < diag.point_danger.size())
      diag.point_danger[o.reading] = static_cast<float>(danger);
    diag.max_danger = std::max(diag.max_danger, danger);
  }
  diag.goal_danger = 0.0;
  diag.goal_attention = 1.0;

  PlanResult r;
  const double heading = geometry::bearing_of(force);
  r.request.steering = heading_to_steering(heading, config().command);
  r.request.speed_fraction =
      std::clamp(ahead_clearance / p.slow_clearance_m, 0.0, 1.0) * std::max(0.0, std::cos(heading));
  r.mode = repelled ? PlannerMode::kAvoiding : PlannerMode::kGoalSeeking;
  return r;
}

}  // namespace fuzzynav::core
