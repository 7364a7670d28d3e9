// The figures of fuzzynav-bench are only as good as its arithmetic: nearest-rank percentiles,
// cyclictest's histogram parse and the JSON it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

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
