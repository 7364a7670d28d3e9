#pragma once
// T-norms (conjunction, implication) and S-norms (disjunction, aggregation) of fuzzylite 6.0,
// resolved at load time to an enum so the cycle does a switch instead of a virtual call.
#include <cstdint>
#include <optional>
#include <string_view>

#include "core/fuzzy/operation.hpp"

namespace fuzzynav::core::fuzzy {

enum class TNorm : std::uint8_t {
  kMinimum,
  kAlgebraicProduct,
  kBoundedDifference,
  kDrasticProduct,
  kEinsteinProduct,
  kHamacherProduct,
  kNilpotentMinimum,
};

enum class SNorm : std::uint8_t {
  kMaximum,
  kAlgebraicSum,
  kBoundedSum,
  kDrasticSum,
  kEinsteinSum,
  kHamacherSum,
  kNilpotentMaximum,
  kNormalizedSum,
  kUnboundedSum,
};

// fuzzylite class name -> enum; nullopt when the name is not a supported norm.
std::optional<TNorm> tnorm_from_name(std::string_view class_name) noexcept;
std::optional<SNorm> snorm_from_name(std::string_view class_name) noexcept;
std::string_view name_of(TNorm norm) noexcept;
std::string_view name_of(SNorm norm) noexcept;

inline double apply(TNorm norm, double a, double b, double eps) noexcept {
  switch (norm) {
    case TNorm::kMinimum:
      return fl_min(a, b);
    case TNorm::kAlgebraicProduct:
      return a * b;
    case TNorm::kBoundedDifference:
      return fl_max(0.0, a + b - 1.0);
    case TNorm::kDrasticProduct:
      return is_eq(fl_max(a, b), 1.0, eps) ? fl_min(a, b) : 0.0;
    case TNorm::kEinsteinProduct:
      return (a * b) / (2.0 - (a + b - a * b));
    case TNorm::kHamacherProduct:
      return is_eq(a + b, 0.0, eps) ? 0.0 : (a * b) / (a + b - a * b);
    case TNorm::kNilpotentMinimum:
      return is_gt(a + b, 1.0, eps) ? fl_min(a, b) : 0.0;
  }
  return kNaN;
}

inline double apply(SNorm norm, double a, double b, double eps) noexcept {
  switch (norm) {
    case SNorm::kMaximum:
      return fl_max(a, b);
    case SNorm::kAlgebraicSum:
      return a + b - (a * b);
    case SNorm::kBoundedSum:
      return fl_min(1.0, a + b);
    case SNorm::kDrasticSum:
      return is_eq(fl_min(a, b), 0.0, eps) ? fl_max(a, b) : 1.0;
    case SNorm::kEinsteinSum:
      return (a + b) / (1.0 + a * b);
    case SNorm::kHamacherSum:
      return is_eq(a * b, 1.0, eps) ? 1.0 : (a + b - 2.0 * a * b) / (1.0 - a * b);
    case SNorm::kNilpotentMaximum:
      return is_lt(a + b, 1.0, eps) ? fl_max(a, b) : 1.0;
    case SNorm::kNormalizedSum:
      return (a + b) / fl_max(1.0, a + b);
    case SNorm::kUnboundedSum:
      return a + b;
  }
  return kNaN;
}

}  // namespace fuzzynav::core::fuzzy
