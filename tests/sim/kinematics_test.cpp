#include "sim_client/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace fuzzynav::sim {
namespace {

core::RobotLimits limits() {
  core::RobotLimits l;
  l.max_linear_mps = 1.0;
  l.max_angular_radps = 2.0;
  l.max_linear_accel_mps2 = 0.5;
  l.max_angular_accel_radps2 = 1.0;
  return l;
}

TEST(Kinematics, AccelerationThenVelocityLimit) {
  const Kinematics k(limits());
  RobotState s;
  k.step(s, {5.0, 0.0, 0.0}, 0.1);
  EXPECT_NEAR(s.linear_mps, 0.05, 1e-12);  // 0.5 m/s^2 * 0.1 s
  for (int i = 0; i < 100; ++i) {
    k.step(s, {5.0, 0.0, 0.0}, 0.1);
  }
  EXPECT_DOUBLE_EQ(s.linear_mps, 1.0);  // clamped to max_linear
  EXPECT_NEAR(s.pose.y_m, 0.0, 1e-12);
  k.step(s, {0.0, -9.0, 0.0}, 0.1);
  EXPECT_NEAR(s.angular_radps, -0.1, 1e-12);
  EXPECT_NEAR(s.linear_mps, 0.95, 1e-12);
}

TEST(Kinematics, ConstantTurnIsAnExactArc) {
  core::RobotLimits l = limits();
  l.max_linear_accel_mps2 = 100.0;
  l.max_angular_accel_radps2 = 100.0;
  const Kinematics k(l);
  RobotState s;
  s.linear_mps = 0.5;
  s.angular_radps = 0.5;  // radius 1 m
  // Half a circle takes pi / 0.5 s: ends at (0, 2) facing backwards.
  const int n = 100;
  for (int i = 0; i < n; ++i) {
    k.step(s, {0.5, 0.5, 0.0}, std::numbers::pi / 0.5 / n);
  }
  EXPECT_NEAR(s.pose.x_m, 0.0, 1e-9);
  EXPECT_NEAR(s.pose.y_m, 2.0, 1e-9);
  EXPECT_NEAR(std::abs(s.pose.theta_rad), std::numbers::pi, 1e-9);
}

TEST(Kinematics, NonFiniteCommandIsAStop) {
  const Kinematics k(limits());
  RobotState s;
  s.linear_mps = 0.2;
  EXPECT_FALSE(k.step(s, {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, 0.1));
  EXPECT_NEAR(s.linear_mps, 0.15, 1e-12);  // decelerating towards 0
  EXPECT_TRUE(k.step(s, {0.0, 0.0, 0.0}, 0.1));
}

TEST(Kinematics, CarLikeCannotTurnOnTheSpotAndObeysSteering) {
  core::RobotLimits l = limits();
  l.drive = core::DriveType::kAckermann;
  l.wheelbase_m = 0.5;
  l.max_steer_rad = 0.5;
  l.max_angular_accel_radps2 = 100.0;
  const Kinematics k(l);
  RobotState s;
  k.step(s, {0.0, 2.0, 0.0}, 0.1);
  EXPECT_DOUBLE_EQ(s.angular_radps, 0.0);
  s.linear_mps = 1.0;
  k.step(s, {1.0, 2.0, 0.0}, 0.1);
  EXPECT_NEAR(s.angular_radps, std::tan(0.5) / 0.5, 1e-12);  // max curvature * v
}

TEST(Kinematics, RejectsBadLimits) {
  core::RobotLimits l = limits();
  l.max_linear_mps = 0.0;
  EXPECT_THROW(Kinematics{l}, std::invalid_argument);
  l = limits();
  l.max_angular_accel_radps2 = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Kinematics{l}, std::invalid_argument);
}

}  // namespace
}  // namespace fuzzynav::sim
