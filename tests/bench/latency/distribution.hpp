#pragma once
// A latency distribution in nanoseconds, kept as (value, count) pairs so that exact samples
// (e2e), cyclictest's 1 us histogram and the daemon's bucket histogram all fit one type.
// Percentiles are nearest rank, as the daemon's TimingHistogram computes them.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fuzzynav::bench {

class Distribution {
 public:
  void add(std::int64_t value_ns, std::uint64_t count = 1);
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] bool empty() const noexcept { return count_ == 0; }
  // Nearest rank: the smallest value v with at least q * count samples <= v.
  [[nodiscard]] std::int64_t percentile_ns(double q) const noexcept;
  [[nodiscard]] std::int64_t max_ns() const noexcept;
  [[nodiscard]] std::int64_t min_ns() const noexcept;
  [[nodiscard]] const std::map<std::int64_t, std::uint64_t>& values() const noexcept {
    return values_;
  }

 private:
  std::map<std::int64_t, std::uint64_t> values_;
  std::uint64_t count_ = 0;
};

// p50, p99, p99.9 and max in microseconds (NaN where unknown).
struct Percentiles {
  double p50_us = 0.0;
  double p99_us = 0.0;
  double p999_us = 0.0;
  double max_us = 0.0;
  std::uint64_t count = 0;
};
[[nodiscard]] Percentiles percentiles(const Distribution& d) noexcept;

// The verdict figure of a measurement repeated N times (loop's p99 ratio, e2e's p99 margin:
// lower is better): the median of the N per-run figures, with their spread. A run without a
// figure (NaN: nothing measured, a failed cyclictest) is never skipped: it counts as
// +infinity, so it can only move the median up, towards failing the target; a median that
// falls on it is +infinity, within no target. Even N: the mean of the two middle figures.
struct RunSpread {
  std::vector<double> values;  // per run, in run order, NaN kept as given
  double median = 0.0;         // NaN only when there are no runs at all
  double min = 0.0;            // +infinity when every run is NaN
  double max = 0.0;            // +infinity when any run is NaN
  std::size_t failed = 0;      // runs whose figure is NaN
};
[[nodiscard]] RunSpread run_spread(std::vector<double> values);

// An SVG bar chart of `d` (x: microseconds, y: log10 count), self-contained.
[[nodiscard]] std::string histogram_svg(const Distribution& d, const std::string& title);

}  // namespace fuzzynav::bench
