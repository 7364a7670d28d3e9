#pragma once
// A 2-D world: static obstacles, moving obstacles, and the episode's start, goal and limits.
// File format: /work/shared/data/barn/README.md (BARN keywords, `circle x y r`), extended with
// `segment x1 y1 x2 y2` and `polygon x1 y1 x2 y2 x3 y3 ...`; unknown keywords are skipped.
//
// Moving obstacles (issue 22), one line each:
//   mover NAME disc R     MODE speed V [phase S] points X1 Y1 X2 Y2 ...
//   mover NAME box W H    MODE speeds V1 V2 ... [phase S] points X1 Y1 X2 Y2 ...
// NAME is a unique label (not a number); a disc has radius R, a box is axis-aligned, W x H,
// and does not turn. MODE is loop | pingpong | curve | curve_pingpong (trajectory.hpp): the
// centre follows the points as a polyline (loop closes it, pingpong goes back and forth) or a
// Catmull-Rom spline through them (curve: closed, curve_pingpong: open, back and forth).
// `speed V` is one speed for the whole path; `speeds V1 ...` one per polyline leg. `phase S`
// shifts the motion by S seconds: the centre at episode time t is the path's at t + S.
// `points` comes last and takes the rest of the line. Positions are a pure function of time.
// Movers are not counted by obstacle_count (which counts static obstacles, as in BARN files).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/planner/planner.hpp"
#include "sim_client/world/trajectory.hpp"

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

enum class MoverShape : std::uint8_t { kDisc, kBox };

// A moving obstacle: a disc or an axis-aligned box whose centre follows a trajectory.
struct Mover {
  std::string name;
  MoverShape shape = MoverShape::kDisc;
  double radius_m = 0.0;              // disc
  Eigen::Vector2d half_size_m{0, 0};  // box: half width (x) and half height (y)
  double phase_s = 0.0;               // the centre at time t is trajectory.position(t + phase)
  Trajectory trajectory;
  std::size_t line = 0;  // line in the world file, for messages

  [[nodiscard]] Eigen::Vector2d center_at(double t_s) const {
    return trajectory.position(t_s + phase_s);
  }
  // Radius of a circle around the centre that holds the whole shape.
  [[nodiscard]] double bounding_radius_m() const {
    return shape == MoverShape::kDisc ? radius_m : half_size_m.norm();
  }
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
  std::vector<Mover> movers;                 // moving obstacles (none in BARN files)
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
