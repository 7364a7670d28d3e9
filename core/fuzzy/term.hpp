#pragma once
// Membership functions of fuzzylite 6.0 as tagged structs: one enum and up to four parameters
// per term, variable-length data (Discrete points, Linear coefficients) in pools owned by the
// compiled engine. Each formula and each tolerance test is the one of fuzzylite's src/term/.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <utility>

#include "core/fuzzy/operation.hpp"

namespace fuzzynav::core::fuzzy {

enum class TermKind : std::uint8_t {
  kTriangle,           // a b c
  kTrapezoid,          // a b c d
  kRamp,               // start end
  kRectangle,          // start end
  kDiscrete,           // points in the pool
  kConstant,           // value
  kLinear,             // coefficients in the pool, one per input (+ constant)
  kSigmoid,            // inflection slope
  kSigmoidProduct,     // left rising falling right
  kSigmoidDifference,  // left rising falling right
  kConcave,            // inflection end
  kGaussian,           // mean standard-deviation
  kGaussianProduct,    // meanA sigmaA meanB sigmaB
  kCosine,             // center width
  kSShape,             // start end
  kZShape,             // start end
  kPiShape,            // bottom-left top-left top-right bottom-right
  kBell,               // center width slope
  kSpike,              // center width
  kBinary,             // start direction
};

std::optional<TermKind> term_kind_from_name(std::string_view class_name) noexcept;
std::string_view name_of(TermKind kind) noexcept;

struct Term {
  TermKind kind = TermKind::kConstant;
  double height = 1.0;
  std::array<double, 4> p{};
  std::uint32_t pool_begin = 0;  // first Discrete point or Linear coefficient
  std::uint32_t pool_count = 0;
};

using DiscretePoint = std::pair<double, double>;  // same layout as fl::Discrete::Pair

// What a membership evaluation may read besides x.
struct TermContext {
  std::span<const DiscretePoint> points;  // Discrete pool
  std::span<const double> coefficients;   // Linear pool
  std::span<const double> inputs;         // current (range-locked) input values, for Linear
  double eps = 1e-6;                      // fl::fuzzylite::macheps() at compile time
};

double membership(const Term& term, double x, const TermContext& ctx) noexcept;

// The two shapes most rule bases are made of, inline so that the engine's per-call input
// loop avoids the general dispatch. x must not be NaN (membership() handles that first), so
// fuzzylite's "NaN equals NaN" clause is dropped from comparisons with x.
namespace detail {
inline bool x_eq(double x, double p, double eps) noexcept {
  return x == p || std::abs(x - p) < eps;
}
inline bool x_lt(double x, double p, double eps) noexcept {
  return !x_eq(x, p, eps) && x < p;
}
inline bool x_gt(double x, double p, double eps) noexcept {
  return !x_eq(x, p, eps) && x > p;
}
inline bool x_le(double x, double p, double eps) noexcept {
  return x_eq(x, p, eps) || x < p;
}
inline bool x_ge(double x, double p, double eps) noexcept {
  return x_eq(x, p, eps) || x > p;
}
}  // namespace detail

inline double triangle_membership(const Term& t, double x, double eps) noexcept {
  using namespace detail;
  const double h = t.height;
  const double a = t.p[0], b = t.p[1], c = t.p[2];
  if (x_lt(x, a, eps) || x_gt(x, c, eps)) return h * 0.0;
  if (x_eq(x, b, eps)) return h * 1.0;
  if (x_lt(x, b, eps)) {
    if (a == -std::numeric_limits<double>::infinity()) return h * 1.0;
    return h * (x - a) / (b - a);
  }
  if (c == std::numeric_limits<double>::infinity()) return h * 1.0;
  return h * (c - x) / (c - b);
}

inline double trapezoid_membership(const Term& t, double x, double eps) noexcept {
  using namespace detail;
  const double h = t.height;
  const double a = t.p[0], b = t.p[1], c = t.p[2], d = t.p[3];
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  if (x_lt(x, a, eps) || x_gt(x, d, eps)) return h * 0.0;
  if (x_lt(x, b, eps)) {
    if (a == -kInfinity) return h * 1.0;
    const double up = (x - a) / (b - a);
    return h * (std::isnan(up) ? 1.0 : (1.0 < up ? 1.0 : up));  // fl::Op::min(1.0, up)
  }
  if (x_le(x, c, eps)) return h * 1.0;
  if (x_lt(x, d, eps)) {
    if (d == kInfinity) return h * 1.0;
    return h * (d - x) / (d - c);
  }
  if (d == kInfinity) return h * 1.0;
  return h * 0.0;
}

inline double ramp_membership(const Term& t, double x, double eps) noexcept {
  using namespace detail;
  const double h = t.height;
  const double start = t.p[0], end = t.p[1];
  if (is_eq(start, end, eps)) return h * 0.0;
  if (is_lt(start, end, eps)) {
    if (x_le(x, start, eps)) return h * 0.0;
    if (x_ge(x, end, eps)) return h * 1.0;
    return h * (x - start) / (end - start);
  }
  if (x_ge(x, start, eps)) return h * 0.0;
  if (x_le(x, end, eps)) return h * 1.0;
  return h * (start - x) / (start - end);
}

// fl::Term::tsukamoto: the inverse of a monotonic term at activation degree w; for the other
// terms fuzzylite falls back to membership(w), and so do we.
double tsukamoto(const Term& term, double w, double minimum, double maximum,
                 const TermContext& ctx) noexcept;

}  // namespace fuzzynav::core::fuzzy
