#pragma once
// A bounded string stored inline: copying it never allocates, so samples holding robot ids
// and status texts can cross the real-time boundary by plain copy.
#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace fuzzynav::server::realtime {

template <std::size_t Capacity>
class FixedString {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  constexpr FixedString() noexcept = default;
  // Implicit on purpose: sample.robot_id = "r1" reads naturally.
  constexpr FixedString(std::string_view text) noexcept { assign(text); }  // NOLINT
  constexpr FixedString(const char* text) noexcept { assign(text); }       // NOLINT

  // Longer text is truncated: wire bounds are fixed (see idl/fuzzynav_msgs.idl).
  constexpr void assign(std::string_view text) noexcept {
    size_ = std::min(text.size(), Capacity);
    std::copy_n(text.data(), size_, chars_.begin());
    chars_[size_] = '\0';
  }
  [[nodiscard]] constexpr std::string_view view() const noexcept { return {chars_.data(), size_}; }
  [[nodiscard]] constexpr const char* c_str() const noexcept { return chars_.data(); }
  [[nodiscard]] constexpr std::size_t size() const noexcept { return size_; }
  [[nodiscard]] constexpr bool empty() const noexcept { return size_ == 0; }

  friend constexpr bool operator==(const FixedString& a, const FixedString& b) noexcept {
    return a.view() == b.view();
  }
  friend constexpr bool operator==(const FixedString& a, std::string_view b) noexcept {
    return a.view() == b;
  }

 private:
  std::array<char, Capacity + 1> chars_{};
  std::size_t size_ = 0;
};

}  // namespace fuzzynav::server::realtime
