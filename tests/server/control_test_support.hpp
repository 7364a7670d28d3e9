#pragma once
// Shared fixtures of the control-loop tests: the shipped configuration with a chosen planner,
// and samples of a robot standing in a BARN world.
#include <memory>
#include <string>

#include "core/planner/planner_factory.hpp"
#include "server/config/daemon_config.hpp"
#include "server/transport/samples.hpp"
#include "tests/support/sonar_ring.hpp"

namespace fuzzynav::server::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(FUZZYNAV_SOURCE_DIR) + "/" + relative;
}

// config/fuzzynavd.yaml as shipped, with the given planner kind.
inline config::LoadedConfig shipped_config(core::PlannerKind kind) {
  config::LoadedConfig loaded;
  loaded.config = config::load_daemon_config(source_path("config/fuzzynavd.yaml"));
  loaded.config.planner.kind = kind;
  loaded.planner = core::make_planner(loaded.config.planner);
  return loaded;
}

inline transport::PoseSample pose_sample(const char* id, std::uint64_t seq, double x_m,
                                         double y_m) {
  transport::PoseSample p;
  p.robot_id = id;
  p.seq = seq;
  p.pose = {x_m, y_m, 0.0};
  return p;
}

inline transport::GoalSample goal_sample(const char* id, double x_m, double y_m) {
  transport::GoalSample g;
  g.robot_id = id;
  g.seq = 1;
  g.goal = {x_m, y_m, 0.5, true};
  return g;
}

using fuzzynav::testing::sonar_ring;

}  // namespace fuzzynav::server::testing
