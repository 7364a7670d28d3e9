#pragma once
// fuzzylite's scalar comparisons and NaN-skipping min/max (fl/Operation.h, 6.0), reproduced
// bit for bit: every membership function and norm of the compiled engine goes through these,
// so tolerance-dependent branches take the same side as in fuzzylite.
#include <cmath>
#include <limits>

namespace fuzzynav::core::fuzzy {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// fl::Op::isEq: equal within `eps`, and NaN equals NaN.
inline bool is_eq(double a, double b, double eps) noexcept {
  return a == b || std::abs(a - b) < eps || (a != a && b != b);
}
inline bool is_lt(double a, double b, double eps) noexcept {
  return !is_eq(a, b, eps) && a < b;
}
inline bool is_le(double a, double b, double eps) noexcept {
  return is_eq(a, b, eps) || a < b;
}
inline bool is_gt(double a, double b, double eps) noexcept {
  return !is_eq(a, b, eps) && a > b;
}
inline bool is_ge(double a, double b, double eps) noexcept {
  return is_eq(a, b, eps) || a > b;
}

// fl::Op::min / max: a NaN operand is ignored.
inline double fl_min(double a, double b) noexcept {
  if (a != a) return b;
  if (b != b) return a;
  return a < b ? a : b;
}
inline double fl_max(double a, double b) noexcept {
  if (a != a) return b;
  if (b != b) return a;
  return a > b ? a : b;
}
// fl::Op::bound: NaN passes through.
inline double fl_bound(double x, double min, double max) noexcept {
  if (x > max) return max;
  if (x < min) return min;
  return x;
}
// fl::Op::scale without bounding.
inline double fl_scale(double x, double from_min, double from_max, double to_min,
                       double to_max) noexcept {
  return (to_max - to_min) / (from_max - from_min) * (x - from_min) + to_min;
}
inline bool is_finite(double x) noexcept {
  return !(x != x || x == kInf || x == -kInf);
}

}  // namespace fuzzynav::core::fuzzy
