#pragma once
// Angles in radians, normalised to (-pi, pi] (x forward, y left, counter-clockwise positive).
#include <cmath>
#include <numbers>

namespace fuzzynav::core::geometry {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Maps any finite angle to (-pi, pi]; NaN and inf stay NaN (callers check finiteness).
inline double normalize_angle(double a_rad) noexcept {
  double r = std::remainder(a_rad, kTwoPi);  // [-pi, pi], exact
  if (r <= -kPi) r += kTwoPi;
  return r;
}

// Signed smallest rotation from `from` to `to`, in (-pi, pi].
inline double angle_diff(double to_rad, double from_rad) noexcept {
  return normalize_angle(to_rad - from_rad);
}

}  // namespace fuzzynav::core::geometry
