#pragma once
// The moving obstacles of a World at one instant, for the same exact queries as ObstacleMap
// (signed distance, ray casts, cone casts), by brute force over the movers (a few dozen at
// most). The static ObstacleMap stays immutable and shared; one MovingObstacles belongs to one
// episode, which moves it to the time of each query with set_time (allocation-free).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "sim_client/world/world.hpp"

namespace fuzzynav::sim {

class MovingObstacles {
 public:
  // The movers of `world`, at t = 0.
  explicit MovingObstacles(const World& world);

  // Places every mover at its position at t (a pure function of t).
  void set_time(double t_s);
  [[nodiscard]] double time_s() const { return time_s_; }

  [[nodiscard]] bool empty() const { return movers_.empty(); }
  [[nodiscard]] std::size_t size() const { return movers_.size(); }
  [[nodiscard]] const Mover& mover(std::size_t i) const { return movers_[i]; }
  [[nodiscard]] const Eigen::Vector2d& center(std::size_t i) const { return centers_[i]; }

  // Distance from p to the nearest mover's surface, negative inside one, capped at max_m.
  // When `nearest` is given it receives that mover's index, or -1 when none is within max_m.
  [[nodiscard]] double distance(const Eigen::Vector2d& p, double max_m,
                                std::ptrdiff_t* nearest = nullptr) const;

  // Range along a unit direction to the first mover; max_range_m when nothing is hit.
  [[nodiscard]] double ray_cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                                double max_range_m) const;

  // Range from origin to the nearest mover point inside the cone (axis, half width in
  // [0, pi/2]); max_range_m when none is within reach.
  [[nodiscard]] double cone_cast(const Eigen::Vector2d& origin, double axis_rad,
                                 double half_width_rad, double max_range_m) const;

 private:
  std::vector<Mover> movers_;
  std::vector<Eigen::Vector2d> centers_;
  double time_s_ = 0.0;
};

}  // namespace fuzzynav::sim
