#include "sim_client/world/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fuzzynav::sim {
namespace {

constexpr int kSamplesPerSegment = 256;

// t wrapped into [0, period).
double wrap(double t, double period) {
  double r = std::fmod(t, period);
  if (r < 0.0) {
    r += period;
  }
  return r >= period ? 0.0 : r;
}

}  // namespace

std::string_view to_string(TrajectoryMode m) noexcept {
  switch (m) {
    case TrajectoryMode::kLoop:
      return "loop";
    case TrajectoryMode::kPingPong:
      return "pingpong";
    case TrajectoryMode::kCurve:
      return "curve";
    case TrajectoryMode::kCurvePingPong:
      return "curve_pingpong";
  }
  return "unknown";
}

std::optional<TrajectoryMode> parse_trajectory_mode(std::string_view s) noexcept {
  for (const TrajectoryMode m : {TrajectoryMode::kLoop, TrajectoryMode::kPingPong,
                                 TrajectoryMode::kCurve, TrajectoryMode::kCurvePingPong}) {
    if (s == to_string(m)) {
      return m;
    }
  }
  return std::nullopt;
}

Trajectory::Trajectory() : points_{{0.0, 0.0}}, speeds_{1.0}, times_{0.0}, knots_{{0.0, 0.0}} {}

Trajectory::Trajectory(TrajectoryMode mode, std::vector<Eigen::Vector2d> points,
                       std::vector<double> speeds_mps)
    : mode_(mode), points_(std::move(points)), speeds_(std::move(speeds_mps)) {
  const std::size_t n = points_.size();
  const bool closed = mode_ == TrajectoryMode::kLoop || mode_ == TrajectoryMode::kCurve;
  const std::size_t min_points = mode_ == TrajectoryMode::kCurve ? 3 : 2;
  if (n < min_points) {
    throw std::invalid_argument(std::string(to_string(mode_)) + " needs at least " +
                                std::to_string(min_points) + " points, got " + std::to_string(n));
  }
  const std::size_t legs = closed ? n : n - 1;
  for (std::size_t i = 0; i < legs; ++i) {
    if (points_[i] == points_[(i + 1) % n]) {
      throw std::invalid_argument("points " + std::to_string(i + 1) + " and " +
                                  std::to_string((i + 1) % n + 1) + " coincide");
    }
  }
  if (speeds_.empty() || (speeds_.size() != 1 && (is_curve() || speeds_.size() != legs))) {
    throw std::invalid_argument(
        is_curve() ? std::string("a curve takes one speed, got ") + std::to_string(speeds_.size())
                   : "expected 1 speed or one per leg (" + std::to_string(legs) + "), got " +
                         std::to_string(speeds_.size()));
  }
  for (const double v : speeds_) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("speeds must be finite and > 0");
    }
  }

  times_.push_back(0.0);
  if (is_curve()) {
    const std::size_t segments = closed ? n : n - 1;
    const std::size_t samples = segments * kSamplesPerSegment;
    params_.push_back(0.0);
    knots_.push_back(spline(0.0));
    for (std::size_t k = 1; k <= samples; ++k) {
      const double u = static_cast<double>(k) / kSamplesPerSegment;
      const Eigen::Vector2d p = spline(u);
      length_m_ += (p - knots_.back()).norm();
      params_.push_back(u);
      knots_.push_back(p);
      times_.push_back(length_m_ / speeds_.front());
    }
  } else {
    knots_.push_back(points_.front());
    for (std::size_t i = 0; i < legs; ++i) {
      const Eigen::Vector2d& b = points_[(i + 1) % n];
      const double leg = (b - knots_.back()).norm();
      length_m_ += leg;
      times_.push_back(times_.back() + leg / speeds_[speeds_.size() == 1 ? 0 : i]);
      knots_.push_back(b);
    }
  }
}

double Trajectory::period_s() const {
  const bool pingpong =
      mode_ == TrajectoryMode::kPingPong || mode_ == TrajectoryMode::kCurvePingPong;
  return pingpong ? 2.0 * pass_time_s() : pass_time_s();
}

Eigen::Vector2d Trajectory::control(std::ptrdiff_t i) const {
  const auto n = static_cast<std::ptrdiff_t>(points_.size());
  if (mode_ == TrajectoryMode::kCurve) {
    return points_[static_cast<std::size_t>(((i % n) + n) % n)];
  }
  // Open curve: the end tangents continue the first and last chords.
  if (i < 0) {
    return 2.0 * points_[0] - points_[1];
  }
  if (i >= n) {
    return 2.0 * points_[static_cast<std::size_t>(n - 1)] -
           points_[static_cast<std::size_t>(n - 2)];
  }
  return points_[static_cast<std::size_t>(i)];
}

Eigen::Vector2d Trajectory::spline(double u) const {
  const std::size_t n = points_.size();
  const std::size_t segments = mode_ == TrajectoryMode::kCurve ? n : n - 1;
  const auto seg = static_cast<std::ptrdiff_t>(
      std::min(static_cast<double>(segments - 1), std::max(0.0, std::floor(u))));
  const double f = u - static_cast<double>(seg);
  const Eigen::Vector2d p0 = control(seg - 1);
  const Eigen::Vector2d p1 = control(seg);
  const Eigen::Vector2d p2 = control(seg + 1);
  const Eigen::Vector2d p3 = control(seg + 2);
  // Uniform Catmull-Rom: passes through p1 at f = 0 and p2 at f = 1, tangent (p2 - p0) / 2.
  return 0.5 * (2.0 * p1 + (p2 - p0) * f + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * (f * f) +
                (3.0 * p1 - p0 - 3.0 * p2 + p3) * (f * f * f));
}

Eigen::Vector2d Trajectory::position(double t_s) const {
  const double pass = pass_time_s();
  if (!(pass > 0.0) || !std::isfinite(t_s)) {
    return knots_.front();
  }
  double tau = wrap(t_s, period_s());
  if (tau > pass) {
    tau = 2.0 * pass - tau;  // the way back of a ping-pong
  }
  // Knot interval [k, k + 1] holding tau.
  const auto it = std::upper_bound(times_.begin(), times_.end(), tau);
  const std::size_t k =
      std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - times_.begin() - 1, 0)),
               times_.size() - 2);
  const double span = times_[k + 1] - times_[k];
  const double f = span > 0.0 ? std::clamp((tau - times_[k]) / span, 0.0, 1.0) : 0.0;
  if (is_curve()) {
    return spline(params_[k] + f * (params_[k + 1] - params_[k]));
  }
  return knots_[k] + f * (knots_[k + 1] - knots_[k]);
}

}  // namespace fuzzynav::sim
