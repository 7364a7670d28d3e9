#pragma once
// Name <-> enum tables: fuzzylite class names resolved once, at load time.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace fuzzynav::core::fuzzy {

template <typename Enum, std::size_t N>
std::optional<Enum> enum_from_name(const std::array<std::string_view, N>& names,
                                   std::string_view name) noexcept {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

template <typename Enum, std::size_t N>
std::string_view enum_name(const std::array<std::string_view, N>& names, Enum value) noexcept {
  return names[static_cast<std::size_t>(value)];
}

}  // namespace fuzzynav::core::fuzzy
