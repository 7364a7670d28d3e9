#pragma once
// Per-episode metrics computed from the recorded path (one sample per control period).
#include <span>

namespace fuzzynav::sim {

struct PathSample {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  double danger = 0.0;       // the planner's highest point dangerousness, [0, 1]
  double clearance_m = 0.0;  // distance from the robot disc to the nearest obstacle
};

// Polyline length through the samples' positions.
double path_length_m(std::span<const PathSample> path) noexcept;

// Mean over successive samples of ((w[i] - w[i-1]) / (t[i] - t[i-1]))^2, in rad^2/s^4: how
// hard the robot swings its turn rate. 0 for fewer than two samples.
double mean_squared_angular_acceleration(std::span<const PathSample> path) noexcept;

// Sum over successive samples of wrap(theta[i] - theta[i-1])^2, in rad^2: total squared
// heading change along the path, independent of speed.
double heading_change_sq_sum(std::span<const PathSample> path) noexcept;

// BARN (run.py since 2024-02-04): success * OT / clip(t, 2 OT, 8 OT); at most 0.5.
double barn_metric(bool success, double optimal_time_s, double time_s) noexcept;

}  // namespace fuzzynav::sim
