#pragma once
// Monotonic event counters that any thread bumps and any thread reads as one plain snapshot.
// `Fields` is a plain struct of std::uint64_t members (arrays of them allowed): it names the
// counters once, and is the snapshot type, so there is no hand-written atomic mirror to keep
// in step with it. Counting is one relaxed atomic add, no lock, no allocation.
//   struct Stats { std::uint64_t cycles = 0; std::uint64_t dropped[4] = {}; };
//   Counters<Stats> c;  c.add(&Stats::cycles);  c.add(&Stats::dropped, 2);  c.snapshot().cycles
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace fuzzynav::server::realtime {

template <class Fields>
class Counters {
  static_assert(std::is_trivially_copyable_v<Fields> && std::is_standard_layout_v<Fields>);
  static constexpr std::size_t kWords = sizeof(Fields) / sizeof(std::uint64_t);
  static_assert(sizeof(Fields) == kWords * sizeof(std::uint64_t),
                "Counters: every field must be a std::uint64_t");

 public:
  // Returns the count after this add.
  std::uint64_t add(std::uint64_t Fields::*field, std::uint64_t n = 1) noexcept {
    return words_[word_of(probe().*field)].fetch_add(n, std::memory_order_relaxed) + n;
  }
  // Element `i` of an array field.
  template <std::size_t N>
  void add(std::uint64_t (Fields::*field)[N], std::size_t i, std::uint64_t n = 1) noexcept {
    words_[word_of((probe().*field)[i])].fetch_add(n, std::memory_order_relaxed);
  }
  // A gauge rather than a count (e.g. robots active now).
  void set(std::uint64_t Fields::*field, std::uint64_t value) noexcept {
    words_[word_of(probe().*field)].store(value, std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t get(std::uint64_t Fields::*field) const noexcept {
    return words_[word_of(probe().*field)].load(std::memory_order_relaxed);
  }

  [[nodiscard]] Fields snapshot() const noexcept {
    Fields out{};
    auto* bytes = reinterpret_cast<unsigned char*>(&out);
    for (std::size_t w = 0; w < kWords; ++w) {
      const std::uint64_t v = words_[w].load(std::memory_order_relaxed);
      std::memcpy(bytes + w * sizeof(std::uint64_t), &v, sizeof v);
    }
    return out;
  }

 private:
  // The word of `member`, a member of probe(): its offset in Fields, in words.
  static constexpr Fields kProbe{};
  static constexpr const Fields& probe() noexcept { return kProbe; }
  static std::size_t word_of(const std::uint64_t& member) noexcept {
    const auto offset = reinterpret_cast<const unsigned char*>(&member) -
                        reinterpret_cast<const unsigned char*>(&probe());
    return static_cast<std::size_t>(offset) / sizeof(std::uint64_t);
  }

  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace fuzzynav::server::realtime
