#pragma once
// VFH+ (Ulrich and Borenstein, ICRA 1998), the classical sonar peer: obstacle points enter a
// polar histogram with magnitude c^2 (a - b d^2) (c = 1; the sector keeps the largest), enlarged by
// the robot radius plus a safety distance; the binary histogram applies hysteresis (memory in
// PlannerState); the masked histogram (sectors fixed in the world frame) removes directions the
// robot cannot reach on its current turning circles; the candidate directions of the free valleys
// are scored by the cost
//   g = mu_target * D(c, target) + mu_heading * D(c, heading) + mu_previous * D(c, previous).
#include "core/planner/local_planner.hpp"

namespace fuzzynav::core {

class VfhPlanner final : public LocalPlanner {
 public:
  explicit VfhPlanner(const PlannerConfig& config) : LocalPlanner(config) {}
  std::string_view name() const noexcept override { return "vfh"; }

 protected:
  PlanResult plan(const Perception& perception, const PlannerInput& input, PlannerState& state,
                  Diagnostics& diag) const noexcept override;
};

}  // namespace fuzzynav::core
