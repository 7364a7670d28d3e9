// The figures of fuzzynav-bench are only as good as its arithmetic: nearest-rank percentiles,
// cyclictest's histogram parse, the JSON it writes and the median of repeated runs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tests/bench/latency/cyclictest.hpp"
#include "tests/bench/latency/distribution.hpp"
#include "tests/bench/latency/report.hpp"

namespace fuzzynav::bench {
namespace {

TEST(Distribution, NearestRankPercentilesOfExactSamples) {
  Distribution d;
  for (int v = 1; v <= 1000; ++v) {
    d.add(v * 1000);  // 1 .. 1000 us
  }
  EXPECT_EQ(d.count(), 1000U);
  EXPECT_EQ(d.percentile_ns(0.5), 500'000);
  EXPECT_EQ(d.percentile_ns(0.99), 990'000);
  EXPECT_EQ(d.percentile_ns(0.999), 999'000);
  EXPECT_EQ(d.percentile_ns(1.0), 1'000'000);
  EXPECT_EQ(d.percentile_ns(0.0), 1'000);
  EXPECT_EQ(d.max_ns(), 1'000'000);
}

TEST(Distribution, WeightedValuesAndEmpty) {
  Distribution d;
  d.add(10, 98);
  d.add(20, 1);
  d.add(30, 1);
  EXPECT_EQ(d.percentile_ns(0.98), 10);
  EXPECT_EQ(d.percentile_ns(0.99), 20);
  EXPECT_EQ(d.percentile_ns(0.999), 30);
  d.add(40, 0);  // nothing added
  EXPECT_EQ(d.max_ns(), 30);
  const Percentiles none = percentiles(Distribution{});
  EXPECT_TRUE(std::isnan(none.p99_us));
  EXPECT_EQ(none.count, 0U);
}

TEST(RunSpread, MedianOfOddAndEvenRunCounts) {
  const RunSpread odd = run_spread({1.3, 0.9, 1.1, 2.0, 1.0});
  EXPECT_DOUBLE_EQ(odd.median, 1.1);
  EXPECT_DOUBLE_EQ(odd.min, 0.9);
  EXPECT_DOUBLE_EQ(odd.max, 2.0);
  EXPECT_EQ(odd.failed, 0U);
  ASSERT_EQ(odd.values.size(), 5U);
  EXPECT_DOUBLE_EQ(odd.values[0], 1.3);  // run order kept
  const RunSpread even = run_spread({-4.0, 12.0, 2.0, 30.0});
  EXPECT_DOUBLE_EQ(even.median, 7.0);  // mean of the middle two
  EXPECT_DOUBLE_EQ(even.min, -4.0);
  EXPECT_DOUBLE_EQ(even.max, 30.0);
  const RunSpread one = run_spread({0.8});
  EXPECT_DOUBLE_EQ(one.median, 0.8);
  EXPECT_DOUBLE_EQ(one.min, 0.8);
  EXPECT_DOUBLE_EQ(one.max, 0.8);
  EXPECT_TRUE(std::isnan(run_spread({}).median));
}

TEST(RunSpread, NanRunsCountAsInfinityNeverSkipped) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Skipping the NaN would give 1.0 (met at <= 1.2); as +infinity it moves the median up.
  const RunSpread odd = run_spread({1.0, nan, 1.3});
  EXPECT_DOUBLE_EQ(odd.median, 1.3);
  EXPECT_EQ(odd.failed, 1U);
  EXPECT_DOUBLE_EQ(odd.min, 1.0);
  EXPECT_EQ(odd.max, inf);
  EXPECT_TRUE(std::isnan(odd.values[1]));
  // Even N with a failed run in the middle pair: the median is +infinity, within no target.
  const RunSpread even = run_spread({1.0, nan});
  EXPECT_EQ(even.median, inf);
  EXPECT_EQ(run_spread({0.5, nan, 0.7, nan}).median, inf);
  EXPECT_DOUBLE_EQ(run_spread({0.5, 0.6, nan, 0.7}).median, 0.65);
  const RunSpread all = run_spread({nan, nan});
  EXPECT_EQ(all.median, inf);
  EXPECT_EQ(all.min, inf);
  EXPECT_EQ(all.failed, 2U);
  EXPECT_EQ(run_spread({nan}).median, inf);
  // A majority of good runs still decides.
  EXPECT_DOUBLE_EQ(run_spread({nan, 1.0, 1.1, 0.9, 1.2}).median, 1.1);
}

TEST(RunSpread, PrintedAndWrittenWithEveryRun) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const RunSpread s = run_spread({1.05, nan, 0.98});
  EXPECT_EQ(fmt_spread(s, 2), "min 0.98, max n/a; runs 1.05, n/a, 0.98");
  Json j = Json::object();
  add_spread(j, s);
  EXPECT_EQ(j.dump(),
            "{\"median\":1.05,\"min\":0.98,\"max\":null,\"failed_runs\":1,"
            "\"values\":[1.05,null,0.98]}\n");
}

TEST(Cyclictest, ParsesHistogramMaxAndOverflows) {
  const std::string out =
      "# /dev/cpu_dma_latency set to 0us\n"
      "000000 000000\n"
      "000003 000090\n"
      "000004 000009\n"
      "000005 000000\n"
      "# Total: 000000100\n"
      "# Min Latencies: 00003\n"
      "# Avg Latencies: 00003\n"
      "# Max Latencies: 00250\n"
      "# Histogram Overflows: 00001\n"
      "# Histogram Overflow at cycle number:\n"
      "# Thread 0: 00042\n";
  const CyclictestResult r = parse_cyclictest(out);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.max_us, 250);
  EXPECT_EQ(r.overflows, 1U);
  EXPECT_EQ(r.latency.count(), 100U);
  EXPECT_EQ(r.latency.percentile_ns(0.5), 3'000);
  EXPECT_EQ(r.latency.percentile_ns(0.99), 4'000);
  EXPECT_EQ(r.latency.max_ns(), 250'000);  // the overflow, at the exact maximum
}

TEST(Cyclictest, ReportsOutputWithoutHistogram) {
  EXPECT_FALSE(parse_cyclictest("cyclictest: unknown option\n").error.empty());
  EXPECT_FALSE(parse_cyclictest("000001 000010\n").error.empty());  // no max line
}

TEST(Json, OrderedObjectsArraysAndUnknownFigures) {
  Json j = Json::object();
  j["b"] = 1;
  j["a"] = "x\"y";
  j["nan"] = std::nan("");
  j["f"] = 2.5;
  Json arr = Json::array();
  arr.push(true);
  arr.push(std::uint64_t{3});
  j["list"] = arr;
  EXPECT_EQ(j.dump(), "{\"b\":1,\"a\":\"x\\\"y\",\"nan\":null,\"f\":2.5,\"list\":[true,3]}\n");
}

TEST(Svg, HistogramHasBarsAndTitle) {
  Distribution d;
  for (int v = 0; v < 100; ++v) {
    d.add(50'000 + v * 100);
  }
  const std::string svg = histogram_svg(d, "e2e <raw>");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("e2e &lt;raw&gt;"), std::string::npos);
  EXPECT_NE(svg.find("<rect x="), std::string::npos);
  EXPECT_NE(histogram_svg(Distribution{}, "t").find("no samples"), std::string::npos);
}

}  // namespace
}  // namespace fuzzynav::bench
