#pragma once
// The path of a moving obstacle: its centre as a pure function of time (no state), so an
// episode stays deterministic per seed and any time can be queried in any order.
//
// Modes (the world file's `mover ... MODE`):
//   loop            polyline through the points and back to the first, over and over
//   pingpong        polyline from the first point to the last, then back, over and over
//   curve           closed uniform Catmull-Rom spline through the points (C1, no corners),
//                   travelled over and over
//   curve_pingpong  open Catmull-Rom spline from the first point to the last, then back
// Polylines take one speed per leg (or one for all); a curve is travelled at one constant
// speed, parametrised by arc length (a table of 256 samples per spline segment, the spline
// itself evaluated between them).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace fuzzynav::sim {

enum class TrajectoryMode : std::uint8_t { kLoop, kPingPong, kCurve, kCurvePingPong };

std::string_view to_string(TrajectoryMode m) noexcept;
std::optional<TrajectoryMode> parse_trajectory_mode(std::string_view s) noexcept;

class Trajectory {
 public:
  // Standing still at the origin.
  Trajectory();
  // points: at least 2 (3 for kCurve), no two consecutive ones equal (nor the last and the
  // first for the closed modes). speeds_mps: positive; one for the whole path, or (polylines
  // only) one per leg: n legs for kLoop (the last closes the loop), n - 1 for kPingPong.
  // Throws std::invalid_argument with what is wrong.
  Trajectory(TrajectoryMode mode, std::vector<Eigen::Vector2d> points,
             std::vector<double> speeds_mps);

  // Position at t (any finite t, negative too: the motion is periodic).
  [[nodiscard]] Eigen::Vector2d position(double t_s) const;

  [[nodiscard]] TrajectoryMode mode() const { return mode_; }
  [[nodiscard]] const std::vector<Eigen::Vector2d>& points() const { return points_; }
  [[nodiscard]] const std::vector<double>& speeds_mps() const { return speeds_; }
  // Time of one pass along the path (the period for loops; half of it for ping-pong).
  [[nodiscard]] double pass_time_s() const { return times_.back(); }
  // Time after which the motion repeats.
  [[nodiscard]] double period_s() const;
  // Length of one pass.
  [[nodiscard]] double length_m() const { return length_m_; }

 private:
  [[nodiscard]] bool is_curve() const {
    return mode_ == TrajectoryMode::kCurve || mode_ == TrajectoryMode::kCurvePingPong;
  }
  [[nodiscard]] Eigen::Vector2d spline(double u) const;  // u in [0, segment count]
  [[nodiscard]] Eigen::Vector2d control(std::ptrdiff_t i) const;

  TrajectoryMode mode_ = TrajectoryMode::kLoop;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> speeds_;
  // One pass as a table: time at each knot, the knot's position and (curves) its spline
  // parameter. Polyline knots are the points (plus the first again for a loop).
  std::vector<double> times_;
  std::vector<Eigen::Vector2d> knots_;
  std::vector<double> params_;
  double length_m_ = 0.0;
};

}  // namespace fuzzynav::sim
