#include "core/fuzzy/norm.hpp"

#include <array>

#include "core/fuzzy/names.hpp"

namespace fuzzynav::core::fuzzy {
namespace {
constexpr std::array<std::string_view, 7> kTNormNames = {
    "Minimum",         "AlgebraicProduct", "BoundedDifference", "DrasticProduct",
    "EinsteinProduct", "HamacherProduct",  "NilpotentMinimum"};
constexpr std::array<std::string_view, 9> kSNormNames = {
    "Maximum",     "AlgebraicSum",     "BoundedSum",    "DrasticSum",  "EinsteinSum",
    "HamacherSum", "NilpotentMaximum", "NormalizedSum", "UnboundedSum"};
}  // namespace

std::optional<TNorm> tnorm_from_name(std::string_view class_name) noexcept {
  return enum_from_name<TNorm>(kTNormNames, class_name);
}
std::optional<SNorm> snorm_from_name(std::string_view class_name) noexcept {
  return enum_from_name<SNorm>(kSNormNames, class_name);
}
std::string_view name_of(TNorm norm) noexcept {
  return kTNormNames[static_cast<std::size_t>(norm)];
}
std::string_view name_of(SNorm norm) noexcept {
  return kSNormNames[static_cast<std::size_t>(norm)];
}

}  // namespace fuzzynav::core::fuzzy
