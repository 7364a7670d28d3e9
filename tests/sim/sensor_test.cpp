#include <gtest/gtest.h>

#include <array>
#include <numbers>

#include "sim_client/sensor/range_sensor.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

SensorLayout two_sonars(double stddev, double dropout) {
  SensorLayout l;
  l.name = "two";
  l.sensors = {{0.0, 0.2, 0.0}, {90.0 * kDeg, 0.0, 0.2}};
  l.cone_width_rad = 30.0 * kDeg;
  l.min_range_m = 0.1;
  l.max_range_m = 5.0;
  l.noise = {stddev, 0.0, dropout};
  return l;
}

const World& test_world() {
  static const World w =
      parse_world("start 0 0 0\ngoal 9 9\ncircle 3 0 0.5\nsegment -5 4 5 4\n", "<test>");
  return w;
}

TEST(RangeSensor, NoiseFreeReadingsAreExactGeometry) {
  const ObstacleMap map(test_world());
  RangeSensor sensor(two_sonars(0.0, 0.0), 1);
  std::array<core::RangeReading, 2> out{};
  sensor.sense(map, {0, 0, 0}, out);
  // Front sonar mounted at (0.2, 0): circle surface at 2.5 from the centre -> 2.3.
  EXPECT_NEAR(out[0].range_m, 2.3, 1e-12);
  EXPECT_TRUE(out[0].valid);
  // Left sonar at (0, 0.2) looking at the wall y = 4: 3.8.
  EXPECT_NEAR(out[1].range_m, 3.8, 1e-12);
  EXPECT_DOUBLE_EQ(out[1].bearing_rad, 90.0 * kDeg);
  EXPECT_DOUBLE_EQ(out[1].cone_width_rad, 30.0 * kDeg);
  // Turned by 180 deg: the front sonar looks at empty space.
  sensor.sense(map, {0, 0, std::numbers::pi}, out);
  EXPECT_DOUBLE_EQ(out[0].range_m, 5.0);
  EXPECT_TRUE(out[0].valid);
}

TEST(RangeSensor, SameSeedSameNoiseDifferentSeedDifferentNoise) {
  const ObstacleMap map(test_world());
  const auto sweep = [&](std::uint64_t seed) {
    RangeSensor sensor(two_sonars(0.05, 0.2), seed);
    std::vector<double> ranges;
    std::array<core::RangeReading, 2> out{};
    for (int i = 0; i < 50; ++i) {
      sensor.sense(map, {0, 0, 0.01 * i}, out);
      for (const auto& r : out) {
        ranges.push_back(r.valid ? r.range_m : -1.0);
      }
    }
    return ranges;
  };
  const auto a = sweep(7);
  EXPECT_EQ(a, sweep(7));
  EXPECT_NE(a, sweep(8));
  const auto dropouts = std::count(a.begin(), a.end(), -1.0);
  EXPECT_GT(dropouts, 5);  // 20 % of 100 readings
  EXPECT_LT(dropouts, 40);
}

TEST(RangeSensor, NoiseHasTheConfiguredSpread) {
  const ObstacleMap map(test_world());
  RangeSensor sensor(two_sonars(0.05, 0.0), 3);
  std::array<core::RangeReading, 2> out{};
  double sum = 0.0;
  double sum2 = 0.0;
  constexpr int kN = 4000;
  for (int i = 0; i < kN; ++i) {
    sensor.sense(map, {0, 0, 0}, out);
    sum += out[0].range_m - 2.3;
    sum2 += (out[0].range_m - 2.3) * (out[0].range_m - 2.3);
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sum2 / kN), 0.05, 0.005);
}

TEST(RangeSensor, BeamRingLayoutAndSweepWithoutAllocation) {
  const SensorLayout lidar = make_beam_ring("lidar8", 8, 2.0 * std::numbers::pi);
  ASSERT_EQ(lidar.sensors.size(), 8U);
  EXPECT_NEAR(lidar.sensors[3].bearing_rad, 0.0, 1e-12);
  EXPECT_NEAR(lidar.sensors[7].bearing_rad, std::numbers::pi, 1e-12);
  const ObstacleMap map(test_world());
  RangeSensor sensor(lidar, 1);
  std::array<core::RangeReading, 8> out{};
  sensor.sense(map, {0, 0, 0}, out);
  EXPECT_NEAR(out[3].range_m, 2.5, 1e-12);  // beam straight ahead, from the centre
  EXPECT_NEAR(out[5].range_m, 4.0, 1e-12);  // beam at +90 deg to the wall
  RangeSensor sonar(two_sonars(0.01, 0.1), 1);
  std::array<core::RangeReading, 2> two{};
  sonar.sense(map, {0, 0, 0}, two);  // sizes the scratch buffer
  const testing::AllocationScope scope;
  for (int i = 0; i < 10; ++i) {
    sonar.sense(map, {0.1 * i, 0, 0}, two);
    sensor.sense(map, {0.1 * i, 0, 0}, out);
  }
  EXPECT_EQ(scope.allocations(), 0U);
}

TEST(RangeSensor, RejectsUnusableLayouts) {
  SensorLayout l = two_sonars(0, 0);
  l.cone_width_rad = std::numbers::pi;
  EXPECT_THROW(RangeSensor(l, 1), std::invalid_argument);
  l = two_sonars(0, 0);
  l.min_range_m = 6.0;
  EXPECT_THROW(RangeSensor(l, 1), std::invalid_argument);
  l = two_sonars(0, 1.5);
  EXPECT_THROW(RangeSensor(l, 1), std::invalid_argument);
  EXPECT_THROW(RangeSensor(make_beam_ring("big", core::kMaxReadings + 1, 1.0), 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace fuzzynav::sim
