#pragma once
// The obstacles of a World in a uniform grid, for fast exact queries: signed distance (for
// collision and clearance), narrow-beam ray casts and sonar cone casts. Immutable after
// construction, so one map can be shared by threads; queries never allocate (cone casts use a
// caller-owned scratch buffer that is sized on first use).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim_client/world/world.hpp"

namespace fuzzynav::sim {

class ObstacleMap {
 public:
  // cell_size_m: grid resolution; about the typical gap between obstacles works well.
  explicit ObstacleMap(const World& world, double cell_size_m = 0.5);

  // Distance from p to the nearest obstacle surface, negative inside an obstacle, and capped
  // at max_m when nothing is that close.
  [[nodiscard]] double distance(const Eigen::Vector2d& p, double max_m) const;

  // True when a disc of radius_m at p overlaps (or touches) an obstacle.
  [[nodiscard]] bool disc_collides(const Eigen::Vector2d& p, double radius_m) const {
    return distance(p, radius_m + 1.0) <= radius_m;
  }

  // Range along a unit direction to the first obstacle; max_range_m when nothing is hit.
  [[nodiscard]] double ray_cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                                double max_range_m) const;

  // Candidate primitives within radius_m of center, for a batch of cone casts from nearby
  // origins (one sensor sweep). Reuses `out`'s capacity.
  struct Candidate {
    std::uint32_t index;  // into circles_ (kind 0) or segments_ (kind 1)
    std::uint8_t kind;
  };
  void gather(const Eigen::Vector2d& center, double radius_m, std::vector<Candidate>& out) const;

  // Range from origin to the nearest obstacle point inside the cone (axis, half width in
  // [0, pi/2]) among `candidates`; max_range_m when none is within reach.
  [[nodiscard]] double cone_cast(const std::vector<Candidate>& candidates,
                                 const Eigen::Vector2d& origin, double axis_rad,
                                 double half_width_rad, double max_range_m) const;

  [[nodiscard]] std::size_t circle_count() const { return circles_.size(); }
  [[nodiscard]] std::size_t segment_count() const { return segments_.size(); }

 private:
  struct BoundSphere {  // bounding circle of a primitive, for culling
    Eigen::Vector2d center;
    double radius;
  };
  struct Cell {
    std::uint32_t begin = 0;
    std::uint32_t end = 0;
  };

  [[nodiscard]] bool inside_any_polygon(const Eigen::Vector2d& p) const;
  [[nodiscard]] double primitive_distance(const Candidate& c, const Eigen::Vector2d& p) const;
  [[nodiscard]] int cell_x(double x) const;
  [[nodiscard]] int cell_y(double y) const;
  [[nodiscard]] const Cell& cell(int ix, int iy) const {
    return cells_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
                  static_cast<std::size_t>(ix)];
  }

  std::vector<Circle> circles_;
  std::vector<Segment> segments_;  // explicit segments and every polygon edge
  std::vector<BoundSphere> circle_bounds_;
  std::vector<BoundSphere> segment_bounds_;
  std::vector<Polygon> polygons_;
  std::vector<Bounds> polygon_boxes_;

  Eigen::Vector2d origin_{0.0, 0.0};  // lower-left corner of the grid
  double cell_size_m_ = 0.5;
  int nx_ = 1;
  int ny_ = 1;
  std::vector<Cell> cells_;
  std::vector<Candidate> items_;  // cell contents, CSR layout
};

}  // namespace fuzzynav::sim
