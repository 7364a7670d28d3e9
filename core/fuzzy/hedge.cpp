#include "core/fuzzy/hedge.hpp"

#include <array>

#include "core/fuzzy/names.hpp"

namespace fuzzynav::core::fuzzy {
namespace {
constexpr std::array<std::string_view, 6> kHedgeNames = {"not",    "very",      "somewhat",
                                                         "seldom", "extremely", "any"};
}  // namespace

std::optional<Hedge> hedge_from_name(std::string_view name) noexcept {
  return enum_from_name<Hedge>(kHedgeNames, name);
}
std::string_view name_of(Hedge hedge) noexcept {
  return kHedgeNames[static_cast<std::size_t>(hedge)];
}

}  // namespace fuzzynav::core::fuzzy
