// Metric formulas on hand-made paths.
#include "sim_client/episode/metrics.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

namespace fuzzynav::sim {
namespace {

PathSample at(double t, double x, double y, double theta, double w = 0.0) {
  PathSample s;
  s.t_s = t;
  s.x_m = x;
  s.y_m = y;
  s.theta_rad = theta;
  s.angular_radps = w;
  return s;
}

TEST(Metrics, PathLengthOfAnL) {
  const std::vector<PathSample> p{at(0, 0, 0, 0), at(1, 3, 0, 0), at(2, 3, 4, 0)};
  EXPECT_DOUBLE_EQ(path_length_m(p), 7.0);
  EXPECT_DOUBLE_EQ(path_length_m({}), 0.0);
}

TEST(Metrics, MeanSquaredAngularAcceleration) {
  // w: 0 -> 1 -> 1 -> -1 every 0.5 s: accelerations 2, 0, -4: mean of squares (4+0+16)/3.
  const std::vector<PathSample> p{at(0, 0, 0, 0, 0), at(0.5, 0, 0, 0, 1), at(1.0, 0, 0, 0, 1),
                                  at(1.5, 0, 0, 0, -1)};
  EXPECT_DOUBLE_EQ(mean_squared_angular_acceleration(p), 20.0 / 3.0);
  EXPECT_DOUBLE_EQ(mean_squared_angular_acceleration(std::span(p.data(), 1)), 0.0);
}

TEST(Metrics, HeadingChangesWrapAroundPi) {
  constexpr double kPi = std::numbers::pi;
  // +0.1, then across the +-pi seam by 0.2 (not 2 pi - 0.2), then -0.3.
  const std::vector<PathSample> p{at(0, 0, 0, kPi - 0.2), at(1, 0, 0, kPi - 0.1),
                                  at(2, 0, 0, -kPi + 0.1), at(3, 0, 0, kPi - 0.2)};
  EXPECT_NEAR(heading_change_sq_sum(p), 0.01 + 0.04 + 0.09, 1e-12);
}

TEST(Metrics, BarnMetricClipsBetweenTwoAndEightOptimalTimes) {
  const double ot = 6.0;
  EXPECT_DOUBLE_EQ(barn_metric(true, ot, 5.0), 0.5);  // faster than 2 OT: clipped up
  EXPECT_DOUBLE_EQ(barn_metric(true, ot, 12.0), 0.5);
  EXPECT_DOUBLE_EQ(barn_metric(true, ot, 24.0), 0.25);   // 6 / 24
  EXPECT_DOUBLE_EQ(barn_metric(true, ot, 48.0), 0.125);  // 8 OT
  EXPECT_DOUBLE_EQ(barn_metric(true, ot, 99.0), 0.125);  // slower than 8 OT: clipped down
  EXPECT_DOUBLE_EQ(barn_metric(false, ot, 24.0), 0.0);
  EXPECT_DOUBLE_EQ(barn_metric(true, 0.0, 24.0), 0.0);
}

}  // namespace
}  // namespace fuzzynav::sim
