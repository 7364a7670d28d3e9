#pragma once
// Defuzzifiers of fuzzylite 6.0. Integral ones sample the aggregated output at
// x_i = min + (i + 0.5) * dx, dx = (max - min) / resolution, i in [0, resolution) (Bisector also
// walks in from the right at max - (j + 0.5) * dx); the compiled engine stores every output
// term's membership at exactly those points.
#include <cstdint>
#include <optional>
#include <string_view>

namespace fuzzynav::core::fuzzy {

enum class DefuzzifierKind : std::uint8_t {
  kCentroid,
  kBisector,
  kMeanOfMaximum,
  kSmallestOfMaximum,
  kLargestOfMaximum,
  kWeightedAverage,
  kWeightedSum,
};

// fl::WeightedDefuzzifier::Type. fuzzylite 6.0 infers Automatic from the Activated wrapper, so
// it always resolves to the Tsukamoto path (z = term.tsukamoto(w)); that path equals
// membership(w) for Constant and Linear terms, which is why Takagi-Sugeno engines still work.
enum class WeightedType : std::uint8_t { kAutomatic, kTakagiSugeno, kTsukamoto };

std::optional<DefuzzifierKind> defuzzifier_from_name(std::string_view class_name) noexcept;
std::string_view name_of(DefuzzifierKind kind) noexcept;
inline bool is_integral(DefuzzifierKind kind) noexcept {
  return kind != DefuzzifierKind::kWeightedAverage && kind != DefuzzifierKind::kWeightedSum;
}

}  // namespace fuzzynav::core::fuzzy
