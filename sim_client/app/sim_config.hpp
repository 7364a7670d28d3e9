#pragma once
// fuzzynav-sim's configuration (config/sim.yaml): episode rules, sensor layouts, bench defaults
// and the planner configuration to use. Robot limits come from the planner configuration
// (the simulated robot is the robot the planner is configured for); a world's robot_radius
// overrides the radius.
#include <string>
#include <vector>

#include "core/planner/planner_config.hpp"
#include "sim_client/episode/episode.hpp"
#include "sim_client/sensor/range_sensor.hpp"

namespace fuzzynav::sim {

struct SimConfig {
  std::string source_file;
  std::string planner_config_path;  // resolved against sim.yaml's folder
  EpisodeConfig episode;
  SensorLayout sonar_ring;  // named "ring<N>" after its sonar count
  SensorLayout beam_ring;   // template for "lidar<N>": everything but the beams
  double beam_fov_rad = 0.0;
  std::string default_sensor;
  std::vector<std::string> bench_sensors;
  std::vector<std::string> bench_planners;  // "fuzzy/paper", "fuzzy/escape", "apf", "vfh"
  std::uint64_t seed = 1;
};

// Throws core::params::ConfigError ("FILE:LINE: key: what").
SimConfig load_sim_config(const std::string& path);

// --config, else /etc/fuzzynav/sim.yaml, else the source tree's config/sim.yaml.
std::string find_sim_config(const std::string& explicit_path);

// "ring16" (the configured sonar ring; the number must match) or "lidar<N>", 1 <= N <= 256.
// Throws std::invalid_argument naming the accepted forms.
SensorLayout sensor_layout(const SimConfig& config, const std::string& name);

// A planner configuration label: kind[/mode], e.g. "fuzzy/escape", "apf". Without a mode the
// fuzzy planner takes `fuzzy_default`; the baselines run as published (paper).
struct PlannerChoice {
  core::PlannerKind kind = core::PlannerKind::kFuzzy;
  core::TrapMode mode = core::TrapMode::kEscape;
  std::string label;
};
PlannerChoice parse_planner_choice(const std::string& label,
                                   core::TrapMode fuzzy_default = core::TrapMode::kEscape);

// Splits "a,b,c"; empty items are dropped.
std::vector<std::string> split_list(const std::string& text);

}  // namespace fuzzynav::sim
