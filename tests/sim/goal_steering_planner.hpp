#pragma once
// Test-only planner: turns towards the goal and drives, blind to obstacles. It makes episode
// tests independent of the real planners.
#include <algorithm>
#include <cmath>

#include "core/geometry/angle.hpp"
#include "core/planner/planner.hpp"

namespace fuzzynav::sim::testing {

class GoalSteeringPlanner final : public core::Planner {
 public:
  core::PlannerOutput step(const core::PlannerInput& in, core::PlannerState& state,
                           std::int64_t now_ns) const noexcept override {
    core::PlannerOutput out;
    const double bearing = core::geometry::normalize_angle(
        std::atan2(in.goal.y_m - in.pose.y_m, in.goal.x_m - in.pose.x_m) - in.pose.theta_rad);
    out.command.angular_radps =
        std::clamp(2.0 * bearing, -in.limits.max_angular_radps, in.limits.max_angular_radps);
    out.command.linear_mps = in.limits.max_linear_mps * std::max(0.0, std::cos(bearing));
    out.status = core::PlannerStatus::kOk;
    // Reflect the readings in the diagnostics, so noise changes what the episode records.
    for (const core::RangeReading& r : in.readings) {
      if (r.valid) {
        out.diag.max_danger = std::max(out.diag.max_danger, 1.0 / (1.0 + r.range_m));
      }
    }
    state.last_command = out.command;
    state.last_step_ns = now_ns;
    return out;
  }
  std::string_view name() const noexcept override { return "goal-steering"; }
};

}  // namespace fuzzynav::sim::testing
