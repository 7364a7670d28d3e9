#pragma once
// Test-only planner: turns towards the goal and drives, blind to obstacles. It makes episode
// tests independent of the real planners.
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/geometry/angle.hpp"
#include "core/planner/planner.hpp"

namespace fuzzynav::sim::testing {

class GoalSteeringPlanner final : public core::Planner {
 public:
  // The last command, which nothing reads: a state like a real planner's.
  struct State final : core::PlannerState {
    explicit State(const GoalSteeringPlanner& maker) : core::PlannerState(maker) {}
    core::Command last_command;
    std::int64_t last_step_ns = -1;
  };

  std::unique_ptr<core::PlannerState> make_state() const override {
    return std::make_unique<State>(*this);
  }
  core::PlannerOutput step(const core::PlannerInput& in, core::PlannerState& any_state,
                           std::int64_t now_ns) const noexcept override {
    core::PlannerOutput out;
    auto* state = own<State>(any_state);
    if (state == nullptr) {
      out.status = core::PlannerStatus::kInvalidInput;
      return out;
    }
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
    state->last_command = out.command;
    state->last_step_ns = now_ns;
    return out;
  }
  void new_goal(core::PlannerState& /*state*/, const core::Goal& /*goal*/,
                std::int64_t /*now_ns*/) const noexcept override {}
  void stopped(core::PlannerState& state) const noexcept override {
    if (auto* s = own<State>(state)) s->last_command = {};
  }
  void reset(core::PlannerState& state) const noexcept override {
    if (auto* s = own<State>(state)) {
      s->last_command = {};
      s->last_step_ns = -1;
    }
  }
  std::string_view name() const noexcept override { return "goal-steering"; }
};

}  // namespace fuzzynav::sim::testing
