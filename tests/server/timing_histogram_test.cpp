// Log-scale histograms: bucket edges, percentiles against exact order statistics, no allocation.
#include "server/control/timing_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "server/control/cycle_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::control {
namespace {

TEST(TimingHistogram, BucketsAreContiguousAndWithinAQuarterOctave) {
  for (std::uint64_t v = 1; v < 5'000'000; v = v + 1 + v / 7) {
    const std::size_t b = TimingHistogram::bucket_of(v);
    EXPECT_LE(static_cast<std::int64_t>(v), TimingHistogram::upper_edge(b)) << v;
    if (b > 0) {
      EXPECT_GT(static_cast<std::int64_t>(v), TimingHistogram::upper_edge(b - 1)) << v;
    }
    EXPECT_LE(static_cast<double>(TimingHistogram::upper_edge(b)),
              1.25 * static_cast<double>(v) + 1.0)
        << v;
  }
  EXPECT_EQ(TimingHistogram::bucket_of(UINT64_MAX), TimingHistogram::kBucketCount - 1);
}

TEST(TimingHistogram, PercentilesBoundTheExactOrderStatistics) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(10.0, 1.0);  // ~ 22 us median, long tail
  std::vector<std::int64_t> values;
  TimingHistogram h;
  for (int i = 0; i < 20'000; ++i) {
    const auto v = static_cast<std::int64_t>(dist(rng));
    values.push_back(v);
    h.record(v);
  }
  std::sort(values.begin(), values.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const std::int64_t exact =
        values[static_cast<std::size_t>(q * static_cast<double>(values.size())) - 1];
    const std::int64_t estimate = h.percentile_ns(q);
    EXPECT_GE(estimate, exact) << q;
    EXPECT_LE(static_cast<double>(estimate), 1.26 * static_cast<double>(exact)) << q;
  }
  EXPECT_EQ(h.max_ns(), values.back());
  EXPECT_EQ(h.percentile_ns(1.0), values.back());
  EXPECT_EQ(h.count(), 20'000U);
}

TEST(TimingHistogram, EmptyAndNonPositiveValues) {
  TimingHistogram h;
  EXPECT_EQ(h.percentile_ns(0.5), 0);
  h.record(-5);
  h.record(0);
  EXPECT_EQ(h.count(), 2U);
  EXPECT_EQ(h.percentile_ns(0.99), 0);  // capped by the exact maximum (0)
}

TEST(TimingHistogram, RecordingDoesNotAllocate) {
  TimingHistogram h;
  const testing::AllocationScope scope;
  for (std::int64_t v = 1; v < 100'000; v += 3) {
    h.record(v);
  }
  (void)h.percentile_ns(0.99);
  EXPECT_EQ(scope.allocations(), 0U);
}

TEST(CycleClock, AbsoluteSlotsOverrunsAndSkippedSlots) {
  CycleClock c(1000, 100, 60);
  CycleOutcome o = c.complete(1005, 1030);  // on time
  EXPECT_EQ(o.lateness_ns, 5);
  EXPECT_EQ(o.compute_ns, 25);
  EXPECT_EQ(o.slack_ns, 30);
  EXPECT_FALSE(o.overrun);
  EXPECT_EQ(c.next_slot_ns(), 1100);  // absolute: not 1030 + 100
  o = c.complete(1110, 1170);         // ends 10 past the budget, before the next slot
  EXPECT_TRUE(o.overrun);
  EXPECT_EQ(o.slack_ns, -10);
  EXPECT_EQ(o.skipped_slots, 0U);
  EXPECT_EQ(c.next_slot_ns(), 1200);
  o = c.complete(1200, 1450);  // runs through slots 1300 and 1400
  EXPECT_EQ(o.skipped_slots, 2U);
  EXPECT_EQ(c.next_slot_ns(), 1500);
  o = c.complete(1500, 1600);  // ends exactly at the next slot: that slot is missed
  EXPECT_EQ(o.skipped_slots, 1U);
  EXPECT_EQ(c.next_slot_ns(), 1700);
}

}  // namespace
}  // namespace fuzzynav::server::control
