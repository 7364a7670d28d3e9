#pragma once
// Robot motion at a fixed step: a unicycle (differential drive) or, as an option, a car-like
// robot (Ackermann: no turning on the spot, curvature bounded by the steering angle). Commands
// are clamped to the velocity limits and reached under the acceleration limits.
#include "core/planner/planner.hpp"

namespace fuzzynav::sim {

struct RobotState {
  core::Pose2D pose;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
};

class Kinematics {
 public:
  // Throws std::invalid_argument when a limit is not finite and > 0.
  explicit Kinematics(const core::RobotLimits& limits);

  // Advances `state` by dt_s under `command`. A non-finite command component counts as 0
  // (a stop); the return value says whether the command was usable as given.
  bool step(RobotState& state, const core::Command& command, double dt_s) const noexcept;

  [[nodiscard]] const core::RobotLimits& limits() const { return limits_; }

 private:
  core::RobotLimits limits_;
};

}  // namespace fuzzynav::sim
