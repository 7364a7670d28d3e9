#pragma once
// Linguistic hedges of fuzzylite 6.0 (not, very, somewhat, seldom, extremely, any).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "core/fuzzy/operation.hpp"

namespace fuzzynav::core::fuzzy {

enum class Hedge : std::uint8_t { kNot, kVery, kSomewhat, kSeldom, kExtremely, kAny };

std::optional<Hedge> hedge_from_name(std::string_view name) noexcept;
std::string_view name_of(Hedge hedge) noexcept;

inline double apply(Hedge hedge, double x, double eps) noexcept {
  switch (hedge) {
    case Hedge::kNot:
      return 1.0 - x;
    case Hedge::kVery:
      return x * x;
    case Hedge::kSomewhat:
      return std::sqrt(x);
    case Hedge::kSeldom:
      return is_le(x, 0.5, eps) ? std::sqrt(0.5 * x) : (1.0 - std::sqrt(0.5 * (1.0 - x)));
    case Hedge::kExtremely:
      return is_le(x, 0.5, eps) ? 2.0 * x * x : (1.0 - 2.0 * (1.0 - x) * (1.0 - x));
    case Hedge::kAny:
      return 1.0;
  }
  return kNaN;
}

}  // namespace fuzzynav::core::fuzzy
