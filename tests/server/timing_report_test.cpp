// loop.timing_report: the JSON the daemon writes at a clean exit holds every histogram bucket,
// so a reader recovers the count, the max and any percentile (p99.9) the loop itself computes.
#include "server/control/timing_report.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/server/control_test_support.hpp"
#include "tests/server/service_ports.hpp"

namespace fuzzynav::server::control {
namespace {

using server::testing::goal_sample;
using server::testing::pose_sample;
using server::testing::ServicePorts;
using server::testing::shipped_config;
using server::testing::sonar_ring;

constexpr std::int64_t kMs = 1'000'000;

// Nearest-rank percentile over the JSON buckets, as the bench computes it.
std::int64_t percentile_from(const YAML::Node& h, double q) {
  const auto count = h["count"].as<std::uint64_t>();
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count)));
  std::uint64_t seen = 0;
  for (const YAML::Node& b : h["buckets"]) {
    seen += b[1].as<std::uint64_t>();
    if (seen >= rank) {
      return std::min(b[0].as<std::int64_t>(), h["max_ns"].as<std::int64_t>());
    }
  }
  return h["max_ns"].as<std::int64_t>();
}

TEST(TimingReport, HistogramJsonKeepsEveryBucketAndTheLoopsOwnPercentiles) {
  TimingHistogram h;
  // 10,000 values: 9,980 near 50 us, 20 in a tail up to 3 ms (p99.9 lies in the tail).
  for (int i = 0; i < 9980; ++i) {
    h.record(40'000 + (i % 200) * 100);
  }
  for (int i = 0; i < 20; ++i) {
    h.record(1'000'000 + i * 100'000);
  }
  const YAML::Node j = YAML::Load(histogram_json(h));
  EXPECT_EQ(j["count"].as<std::uint64_t>(), 10'000U);
  EXPECT_EQ(j["max_ns"].as<std::int64_t>(), 2'900'000);
  EXPECT_EQ(j["p50_ns"].as<std::int64_t>(), h.percentile_ns(0.5));
  EXPECT_EQ(j["p99_ns"].as<std::int64_t>(), h.percentile_ns(0.99));
  EXPECT_EQ(j["p999_ns"].as<std::int64_t>(), h.percentile_ns(0.999));
  EXPECT_GE(j["p999_ns"].as<std::int64_t>(), 1'000'000);  // in the tail, not in the bulk
  std::uint64_t sum = 0;
  std::int64_t previous_edge = 0;
  for (const YAML::Node& b : j["buckets"]) {
    const auto edge = b[0].as<std::int64_t>();
    const auto n = b[1].as<std::uint64_t>();
    EXPECT_GT(edge, previous_edge);  // ascending, each bucket once
    EXPECT_GT(n, 0U);                // only non-empty buckets
    EXPECT_EQ(h.bucket(TimingHistogram::bucket_of(static_cast<std::uint64_t>(edge))), n);
    previous_edge = edge;
    sum += n;
  }
  EXPECT_EQ(sum, 10'000U);
  for (const double q : {0.5, 0.9, 0.99, 0.999, 1.0}) {
    EXPECT_EQ(percentile_from(j, q), h.percentile_ns(q)) << q;
  }
}

TEST(TimingReport, EmptyHistogramIsValidJson) {
  const YAML::Node j = YAML::Load(histogram_json(TimingHistogram{}));
  EXPECT_EQ(j["count"].as<std::uint64_t>(), 0U);
  EXPECT_EQ(j["buckets"].size(), 0U);
}

TEST(TimingReport, LoopReportCountsEveryCycleAndIsWrittenToAFile) {
  config::LoadedConfig loaded = shipped_config(core::PlannerKind::kApf);
  ServicePorts ports(4);
  ControlLoop loop(loaded, ports.inbox, ports.outbox);
  CycleClock schedule(0, 50 * kMs, 40 * kMs);
  ports.send(goal_sample("r1", 5.0, 0.0), 0);
  for (int k = 0; k < 40; ++k) {
    const std::int64_t t = k * 50 * kMs;
    ports.send(sonar_ring("r1", static_cast<std::uint64_t>(k + 1), 2.0), t);
    ports.send(pose_sample("r1", static_cast<std::uint64_t>(k + 1), 0.0, 0.0), t);
    loop.cycle(t + kMs);
    // Cycle k+1 wakes 1 ms late and takes 2 ms, but k == 30 runs 45 ms: one overrun.
    (void)loop.complete_cycle(schedule, t + kMs, t + (k == 30 ? 46 : 3) * kMs);
  }
  const YAML::Node j = YAML::Load(timing_report_json(loop));
  EXPECT_EQ(j["cycles"].as<std::uint64_t>(), 40U);
  EXPECT_EQ(j["overruns"].as<std::uint64_t>(), 1U);
  EXPECT_EQ(j["lateness"]["count"].as<std::uint64_t>(), 40U);
  EXPECT_EQ(j["compute"]["count"].as<std::uint64_t>(), 40U);
  EXPECT_EQ(j["compute"]["max_ns"].as<std::int64_t>(), 45 * kMs);
  EXPECT_EQ(j["lateness"]["max_ns"].as<std::int64_t>(), kMs);
  EXPECT_GT(j["reaction"]["count"].as<std::uint64_t>(), 0U);  // the robot got planned commands

  const auto path = std::filesystem::temp_directory_path() / "fuzzynav_timing_report_test.json";
  write_timing_report(path.string(), loop);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), timing_report_json(loop));
  std::filesystem::remove(path);
  EXPECT_THROW(write_timing_report("/nonexistent_dir/x.json", loop), std::runtime_error);
}

TEST(TimingReport, AWindowBetweenTwoMarksHoldsOnlyTheCyclesBetweenThem) {
  config::LoadedConfig loaded = shipped_config(core::PlannerKind::kApf);
  ServicePorts ports(4);
  ControlLoop loop(loaded, ports.inbox, ports.outbox);
  CycleClock schedule(0, 50 * kMs, 40 * kMs);
  ports.send(goal_sample("r1", 5.0, 0.0), 0);
  const auto run = [&](int first, int last, std::int64_t late_ns) {
    for (int k = first; k <= last; ++k) {
      const std::int64_t t = k * 50 * kMs;
      ports.send(sonar_ring("r1", static_cast<std::uint64_t>(k + 1), 2.0), t);
      ports.send(pose_sample("r1", static_cast<std::uint64_t>(k + 1), 0.0, 0.0), t);
      loop.cycle(t + late_ns);
      (void)loop.complete_cycle(schedule, t + late_ns, t + late_ns + 2 * kMs);
    }
  };
  run(0, 9, 5 * kMs);  // before the window: 5 ms late
  EXPECT_EQ(YAML::Load(timing_report_json(loop))["window"].IsDefined(), false);
  loop.request_mark();
  EXPECT_EQ(loop.marks_taken(), 0U);  // taken by the loop at its next cycle's end
  run(10, 29, kMs);                   // the window: 1 ms late
  EXPECT_EQ(loop.marks_taken(), 1U);
  EXPECT_TRUE(loop.window().open);
  loop.request_mark();
  run(30, 39, 7 * kMs);  // after it: 7 ms late; the first of these cycles closes it
  const YAML::Node j = YAML::Load(timing_report_json(loop));
  EXPECT_EQ(j["cycles"].as<std::uint64_t>(), 40U);
  const YAML::Node w = j["window"];
  ASSERT_TRUE(w.IsDefined());
  EXPECT_EQ(w["marks"].as<std::uint64_t>(), 2U);
  EXPECT_FALSE(w["open"].as<bool>());
  EXPECT_EQ(w["cycles"].as<std::uint64_t>(), 20U);
  EXPECT_EQ(w["lateness"]["count"].as<std::uint64_t>(), 20U);
  EXPECT_EQ(w["lateness"]["max_ns"].as<std::int64_t>(), kMs) << "a cycle outside the window";
  EXPECT_EQ(w["compute"]["count"].as<std::uint64_t>(), 20U);
  EXPECT_GT(w["reaction"]["count"].as<std::uint64_t>(), 0U);
  EXPECT_EQ(j["lateness"]["max_ns"].as<std::int64_t>(), 7 * kMs);

  // A third mark opens a fresh window.
  loop.request_mark();
  run(40, 44, 3 * kMs);
  EXPECT_TRUE(loop.window().open);
  EXPECT_EQ(loop.window().cycles, 5U);
  EXPECT_EQ(loop.window().lateness.max_ns(), 3 * kMs);
}

}  // namespace
}  // namespace fuzzynav::server::control
