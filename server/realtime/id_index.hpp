#pragma once
// An index from robot id to slot: open addressing with linear probing over a fixed table of
// at least twice as many entries as slots, so a lookup is O(1) expected and nothing allocates
// after construction. Erased entries leave tombstones; when tombstones and entries together
// fill three quarters of the table it is rebuilt in place from the indexed slots (O(slots),
// amortised over at least a quarter table of inserts). Not thread-safe: callers serialise
// writers (RobotDirectory holds a mutex), or build it once and only read it afterwards.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include "server/realtime/fixed_string.hpp"

namespace fuzzynav::server::realtime {

// Bound shared with the IDL (string<63>).
inline constexpr std::size_t kMaxRobotIdLength = 63;
using RobotId = FixedString<kMaxRobotIdLength>;

class IdIndex {
 public:
  explicit IdIndex(std::size_t capacity)
      : capacity_(capacity),
        mask_(std::bit_ceil(2 * capacity + 2) - 1),
        entries_(std::make_unique<std::uint32_t[]>(mask_ + 1)),
        position_(std::make_unique<std::uint32_t[]>(capacity)),
        ids_(std::make_unique<RobotId[]>(capacity)) {
    for (std::size_t s = 0; s < capacity_; ++s) {
      position_[s] = kNotIndexed;
    }
  }

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  // The id `slot` was last indexed under (kept after erase()).
  [[nodiscard]] const RobotId& id(std::size_t slot) const noexcept { return ids_[slot]; }
  [[nodiscard]] bool indexed(std::size_t slot) const noexcept {
    return position_[slot] != kNotIndexed;
  }

  [[nodiscard]] std::optional<std::size_t> find(std::string_view id) const noexcept {
    std::size_t at = hash(id) & mask_;
    for (std::size_t probes = 0; probes <= mask_; ++probes, at = (at + 1) & mask_) {
      const std::uint32_t e = entries_[at];
      if (e == kEmpty) {
        return std::nullopt;
      }
      if (e != kTombstone && ids_[e - kFirstSlot] == id) {
        return e - kFirstSlot;
      }
    }
    return std::nullopt;
  }

  // Indexes `slot` (below capacity(), not indexed) under `id` (not indexed either, at most
  // kMaxRobotIdLength characters).
  void insert(std::size_t slot, std::string_view id) noexcept {
    ids_[slot].assign(id);
    if (4 * (used_ + 1) > 3 * (mask_ + 1)) {
      rebuild();
    }
    place(slot);
  }

  void erase(std::size_t slot) noexcept {
    if (!indexed(slot)) {
      return;
    }
    entries_[position_[slot]] = kTombstone;
    position_[slot] = kNotIndexed;
  }

 private:
  static constexpr std::uint32_t kEmpty = 0;
  static constexpr std::uint32_t kTombstone = 1;
  static constexpr std::uint32_t kFirstSlot = 2;  // entry = slot + kFirstSlot
  static constexpr std::uint32_t kNotIndexed = UINT32_MAX;

  // FNV-1a, 64 bit.
  static std::size_t hash(std::string_view id) noexcept {
    std::uint64_t h = 14695981039346656037ULL;
    for (const char c : id) {
      h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
    }
    return static_cast<std::size_t>(h ^ (h >> 32));
  }

  void place(std::size_t slot) noexcept {
    std::size_t at = hash(ids_[slot].view()) & mask_;
    while (entries_[at] != kEmpty && entries_[at] != kTombstone) {
      at = (at + 1) & mask_;  // ends: at most three quarters of the entries are in use
    }
    used_ += entries_[at] == kEmpty ? 1 : 0;
    entries_[at] = static_cast<std::uint32_t>(slot) + kFirstSlot;
    position_[slot] = static_cast<std::uint32_t>(at);
  }

  void rebuild() noexcept {
    for (std::size_t at = 0; at <= mask_; ++at) {
      entries_[at] = kEmpty;
    }
    used_ = 0;
    for (std::size_t s = 0; s < capacity_; ++s) {
      if (indexed(s)) {
        place(s);
      }
    }
  }

  std::size_t capacity_;
  std::size_t mask_;  // table size - 1 (a power of two, >= 2 * capacity + 2)
  std::unique_ptr<std::uint32_t[]> entries_;
  std::unique_ptr<std::uint32_t[]> position_;  // per slot: its entry, or kNotIndexed
  std::unique_ptr<RobotId[]> ids_;
  std::size_t used_ = 0;  // entries that are not empty (slots and tombstones)
};

}  // namespace fuzzynav::server::realtime
