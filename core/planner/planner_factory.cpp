#include "core/planner/planner_factory.hpp"

#include <stdexcept>

#include "core/planner/apf_planner.hpp"
#include "core/planner/fuzzy_planner.hpp"
#include "core/planner/vfh_planner.hpp"

namespace fuzzynav::core {

std::unique_ptr<Planner> make_planner(const PlannerConfig& config) {
  switch (config.kind) {
    case PlannerKind::kApf:
      return std::make_unique<ApfPlanner>(config);
    case PlannerKind::kVfh:
      return std::make_unique<VfhPlanner>(config);
    case PlannerKind::kFuzzy:
      return std::make_unique<FuzzyPlanner>(config);
  }
  throw std::logic_error("make_planner: unknown planner kind");
}

}  // namespace fuzzynav::core
