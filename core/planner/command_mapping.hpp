#pragma once
// Shared by all planners: a motion request (normalised steering tau, speed fraction) becomes
// a (v, omega) command for a differential-drive or Ackermann robot, within its velocity and
// acceleration limits. dt comes from the planner state's last step stamp, clamped to
// [1 ms, 0.5 s] so a late or repeated step cannot produce a jump.
#include <cstdint>

#include "core/planner/local_state.hpp"
#include "core/planner/perception.hpp"
#include "core/planner/planner.hpp"
#include "core/planner/planner_config.hpp"

namespace fuzzynav::core {

struct MotionRequest {
  double steering = 0.0;        // tau in [-1, 1], positive = left
  double speed_fraction = 0.0;  // of the robot's max linear speed, [0, 1]
};

inline constexpr double kMinStepDtS = 0.001;
inline constexpr double kMaxStepDtS = 0.5;

// Step duration for the acceleration limits.
double step_dt_s(const LocalMemory& state, std::int64_t now_ns,
                 const CommandParams& params) noexcept;

// Heading error (robot frame, rad) -> tau; |error| >= heading_full_turn_rad gives |tau| = 1.
double heading_to_steering(double heading_error_rad, const CommandParams& params) noexcept;

// Braking governor: the largest speed fraction from which the robot stops, at its linear
// acceleration limit, before its disc touches an obstacle point straight ahead.
double braking_speed_fraction(const Perception& perception, const RobotLimits& limits,
                              const CommandParams& params) noexcept;

// The same governor along a circular arc of the given curvature (1/m, positive = left; 0 is
// the straight band above): the largest speed fraction from which the robot stops before its
// disc, following that arc, touches an obstacle point (a cone's axis point and its edges).
// Used on the final command in mode navigator, where the robot turns through tight gaps.
double arc_braking_speed_fraction(const Perception& perception, const RobotLimits& limits,
                                  const CommandParams& params, double curvature) noexcept;

// The request is clamped (NaN -> 0); the result is always finite.
Command map_command(const MotionRequest& request, const PlannerInput& input,
                    const LocalMemory& state, const CommandParams& params, double goal_distance_m,
                    double dt_s) noexcept;

}  // namespace fuzzynav::core
