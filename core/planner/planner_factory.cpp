#include "core/planner/planner_factory.hpp"

#include "core/planner/apf_planner.hpp"

namespace fuzzynav::core {

std::unique_ptr<Planner> make_planner(const PlannerConfig& config) {
  switch (config.kind) {
    case PlannerKind::kApf:
      return std::make_unique<ApfPlanner>(config);
    case PlannerKind::kVfh:
    case PlannerKind::kFuzzy:
      break;
  }
  throw std::runtime_error("make_planner: planner '" + std::string(to_string(config.kind)) +
                           "' is not available yet");
}

}  // namespace fuzzynav::core
