#pragma once
// Shared fixtures of the control-loop tests: the shipped configuration with a chosen planner,
// and samples of a robot standing in a BARN world.
#include <memory>
#include <string>

#include "core/planner/planner_factory.hpp"
#include "server/config/daemon_config.hpp"
#include "server/transport/samples.hpp"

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

// A 16-reading ring that sees a wall `range_m` away in every direction.
inline transport::SonarSample ring_sample(const char* id, std::uint64_t seq, double range_m) {
  transport::SonarSample s;
  s.robot_id = id;
  s.seq = seq;
  s.stamp_ns = static_cast<std::int64_t>(seq) * 1000;
  s.reading_count = 16;
  s.received_count = 16;
  for (std::size_t i = 0; i < 16; ++i) {
    core::RangeReading& r = s.readings[i];
    r.bearing_rad = -3.14159 + 0.3926991 * static_cast<double>(i);
    r.range_m = range_m;
    r.min_range_m = 0.1;
    r.max_range_m = 5.0;
    r.cone_width_rad = 0.26;
    r.valid = true;
  }
  return s;
}

}  // namespace fuzzynav::server::testing
