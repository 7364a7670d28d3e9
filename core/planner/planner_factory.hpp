#pragma once
// Loading a planner: YAML (config/planner.yaml) -> PlannerConfig -> Planner.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "core/params/schema.hpp"
#include "core/planner/planner.hpp"
#include "core/planner/planner_config.hpp"

namespace fuzzynav::core {

// The schema of the planner configuration (keys, units, bounds, defaults, docs).
const params::Schema& planner_schema();

// Throws params::ConfigError ("FILE:LINE: key: what") on any invalid value or unknown key.
// Rule-base paths are resolved relative to the YAML file's folder.
PlannerConfig load_planner_config(const std::string& yaml_path);
// Same for a node embedded in another file (e.g. fuzzynavd.yaml's `planner:` section).
PlannerConfig parse_planner_config(const YAML::Node& node, const std::string& file,
                                   const std::string& base_dir);

// Builds the configured planner; loads and checks the rule bases (throws fuzzy::LoadError or
// params::ConfigError). Allocates; call it off the real-time path.
std::unique_ptr<Planner> make_planner(const PlannerConfig& config);

}  // namespace fuzzynav::core
