#pragma once
// What reaches the planner: every sample from the wire is checked here first. An invalid
// sample is counted and dropped whole (the robot gets a safe stop); it never reaches the math.
#include <cstdint>
#include <span>
#include <string_view>

#include "core/planner/planner.hpp"
#include "server/transport/samples.hpp"

namespace fuzzynav::server::control {

enum class InputFault : std::uint8_t {
  kNone,
  kNoReadings,    // an empty scan
  kOversized,     // more readings than the wire bound (core::kMaxReadings)
  kNonFinite,     // NaN or inf in any field
  kNegative,      // negative range, limits or cone width
  kOutOfRange,    // range or max range beyond the configured sanity bound, min > max
  kBadTolerance,  // goal tolerance not positive
};

std::string_view to_string(InputFault f) noexcept;

// Copies the readings of a valid scan into `out` (capacity core::kMaxReadings); returns the
// fault, and `count` the number of readings copied (0 on a fault).
InputFault validate_sonar(const transport::SonarSample& scan, double max_range_m,
                          std::span<core::RangeReading> out, std::size_t& count) noexcept;
InputFault validate_pose(const transport::PoseSample& pose) noexcept;
InputFault validate_goal(const transport::GoalSample& goal) noexcept;

}  // namespace fuzzynav::server::control
