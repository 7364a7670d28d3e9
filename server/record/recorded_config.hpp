#pragma once
// The planner configuration of a recording (issue 20): what fuzzynav-replay needs to rebuild
// the same planner, kept in the MCAP file as one Metadata record (kConfigMetadataName):
//   planner.yaml        the text of the planner.yaml loaded ("" for built-in defaults)
//   planner.yaml.path   where it was
//   rules.<key>         each rule file's text, <key> its planner.yaml key (fuzzy.level1_rules...)
//   rules.<key>.path    where it was
//   kind, mode          the planner kind and mode used (the simulator may override the file's)
//   limits.<field>      the robot limits used, as C hex floats (exact)
#include <map>
#include <string>

#include "core/planner/planner_config.hpp"

namespace fuzzynav::record {

using ConfigMetadata = std::map<std::string, std::string>;

// Reads the files `used` came from. Throws std::runtime_error when one cannot be read.
ConfigMetadata planner_config_metadata(const core::PlannerConfig& used);

struct RebuildOptions {
  std::string planner_config;  // non-empty: this planner.yaml instead of the recorded one
  std::string rules_dir;       // non-empty: rule files by their recorded names from here
  std::string work_dir;        // where the recorded rule texts are written (must exist)
};

// The configuration to replay with: the recorded one (its planner.yaml text and rule texts),
// or with opts.planner_config that file as loaded (its own kind, mode and rules), and with
// opts.rules_dir the rule files of that folder named as the recorded ones. The recorded robot
// limits always apply (they are the robot's); the recorded kind and mode apply unless
// opts.planner_config is given. Throws core::params::ConfigError or std::runtime_error.
core::PlannerConfig rebuild_planner_config(const ConfigMetadata& recorded,
                                           const RebuildOptions& opts);

}  // namespace fuzzynav::record
