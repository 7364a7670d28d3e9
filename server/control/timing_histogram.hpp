#pragma once
// Log-scale timing histogram kept in a fixed array: record() is a few integer operations, so
// the control thread keeps one per quantity with no allocation. Four buckets per power of two
// (relative bucket width <= 25 %), from 1 ns to ~1100 s; percentiles report a bucket's upper
// edge, capped by the exact maximum.
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace fuzzynav::server::control {

class TimingHistogram {
 public:
  static constexpr std::size_t kSubBuckets = 4;
  static constexpr std::size_t kMaxExponent = 40;
  static constexpr std::size_t kBucketCount = (kMaxExponent + 1) * kSubBuckets;

  void record(std::int64_t value_ns) noexcept {
    const std::uint64_t v = value_ns < 1 ? 1 : static_cast<std::uint64_t>(value_ns);
    ++buckets_[bucket_of(v)];
    ++count_;
    if (value_ns > max_ns_) {
      max_ns_ = value_ns;
    }
  }
  void reset() noexcept { *this = TimingHistogram{}; }

  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] std::int64_t max_ns() const noexcept { return max_ns_; }
  // Samples in bucket b (values up to upper_edge(b)); 0 for b out of range.
  [[nodiscard]] std::uint64_t bucket(std::size_t b) const noexcept {
    return b < kBucketCount ? buckets_[b] : 0;
  }
  // Smallest bucket edge at or below which a fraction q in [0, 1] of the samples lie.
  [[nodiscard]] std::int64_t percentile_ns(double q) const noexcept {
    if (count_ == 0) {
      return 0;
    }
    const double clamped = q < 0.0 ? 0.0 : (q > 1.0 ? 1.0 : q);
    // Nearest rank: the smallest rank r with r >= q * count.
    auto rank = static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_)));
    rank = rank < 1 ? 1 : rank;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBucketCount; ++b) {
      seen += buckets_[b];
      if (seen >= rank) {
        const std::int64_t edge = upper_edge(b);
        return edge < max_ns_ ? edge : max_ns_;
      }
    }
    return max_ns_;
  }

  [[nodiscard]] static std::size_t bucket_of(std::uint64_t v) noexcept {
    const auto exponent = static_cast<std::size_t>(std::bit_width(v) - 1);  // floor(log2 v)
    if (exponent > kMaxExponent) {
      return kBucketCount - 1;
    }
    const std::size_t sub =
        exponent >= 2 ? static_cast<std::size_t>((v >> (exponent - 2)) & 3U) : 0;
    return exponent * kSubBuckets + sub;
  }
  // Largest value that falls in bucket b.
  [[nodiscard]] static std::int64_t upper_edge(std::size_t b) noexcept {
    const std::size_t exponent = b / kSubBuckets;
    const std::size_t sub = b % kSubBuckets;
    if (exponent < 2) {
      return static_cast<std::int64_t>((std::uint64_t{2} << exponent) - 1);
    }
    const std::uint64_t step = std::uint64_t{1} << (exponent - 2);
    return static_cast<std::int64_t>((std::uint64_t{1} << exponent) + (sub + 1) * step - 1);
  }

 private:
  std::array<std::uint64_t, kBucketCount> buckets_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace fuzzynav::server::control
