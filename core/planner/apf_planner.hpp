#pragma once
// Khatib's artificial potential field (1986), the paper's baseline: an attractive goal
// potential (quadratic near the goal, conic beyond a saturation distance) plus a repulsive
// potential per obstacle point, active within the influence distance rho0 of its clearance.
// The force direction becomes a heading error, mapped to (v, omega) like every planner.
#include "core/planner/local_planner.hpp"

namespace fuzzynav::core {

class ApfPlanner final : public LocalPlanner {
 public:
  explicit ApfPlanner(const PlannerConfig& config) : LocalPlanner(config) {}
  std::string_view name() const noexcept override { return "apf"; }

 protected:
  PlanResult plan(const Perception& perception, const PlannerInput& input, LocalState& state,
                  Diagnostics& diag) const noexcept override;
};

}  // namespace fuzzynav::core
