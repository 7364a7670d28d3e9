#pragma once
// A static 2-D world: obstacles plus the episode's start, goal and limits.
// File format: /work/shared/data/barn/README.md (BARN keywords, `circle x y r`), extended with
// `segment x1 y1 x2 y2` and `polygon x1 y1 x2 y2 x3 y3 ...`; unknown keywords are skipped.
#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/planner/planner.hpp"

namespace fuzzynav::sim {

struct Circle {
  Eigen::Vector2d center_m;
  double radius_m = 0.0;
};

struct Segment {
  Eigen::Vector2d a_m;
  Eigen::Vector2d b_m;
};

// A simple polygon (closed implicitly, at least 3 vertices); its interior is solid.
struct Polygon {
  std::vector<Eigen::Vector2d> vertices_m;
};

struct Bounds {
  Eigen::Vector2d min_m{0.0, 0.0};
  Eigen::Vector2d max_m{0.0, 0.0};
};

struct World {
  std::string name;              // file stem, e.g. "world_001"
  std::string source_path;       // as given to load_world
  std::optional<Bounds> bounds;  // a drawing/simulation window, not walls
  core::Pose2D start;
  Eigen::Vector2d goal_m{0.0, 0.0};
  double goal_tolerance_m = 1.0;
  double timeout_s = 100.0;
  std::optional<double> robot_radius_m;  // overrides the configured radius
  double path_length_m = 0.0;            // reference path; straight start-goal if not given
  double optimal_time_s = 0.0;           // BARN OT = path_length / 2 unless given
  std::vector<Circle> circles;
  std::vector<Segment> segments;
  std::vector<Polygon> polygons;
  std::vector<Eigen::Vector2d> waypoints_m;  // reference path, for pictures only
};

// Thrown with "file:line: what" for malformed input.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

World load_world(const std::string& path);
// `origin` names the source in error messages (a path, or e.g. "<test>").
World parse_world(const std::string& text, const std::string& origin);

}  // namespace fuzzynav::sim
