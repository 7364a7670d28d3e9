#include "server/control/input_validation.hpp"

#include <cmath>

namespace fuzzynav::server::control {

std::string_view to_string(InputFault f) noexcept {
  switch (f) {
    case InputFault::kNone:
      return "none";
    case InputFault::kNoReadings:
      return "scan has no readings";
    case InputFault::kOversized:
      return "scan has more readings than the wire bound";
    case InputFault::kNonFinite:
      return "NaN or inf in a sample";
    case InputFault::kNegative:
      return "negative range, limit or cone width";
    case InputFault::kOutOfRange:
      return "range beyond the sanity bound or min > max";
    case InputFault::kBadTolerance:
      return "goal tolerance not positive";
  }
  return "unknown";
}

namespace {

bool finite(double v) noexcept {
  return std::isfinite(v);
}

InputFault check_reading(const core::RangeReading& r, double max_range_m) noexcept {
  if (!finite(r.bearing_rad) || !finite(r.mount_x_m) || !finite(r.mount_y_m) ||
      !finite(r.range_m) || !finite(r.min_range_m) || !finite(r.max_range_m) ||
      !finite(r.cone_width_rad)) {
    return InputFault::kNonFinite;
  }
  if (r.range_m < 0.0 || r.min_range_m < 0.0 || r.max_range_m < 0.0 || r.cone_width_rad < 0.0) {
    return InputFault::kNegative;
  }
  if (r.range_m > max_range_m || r.max_range_m > max_range_m || r.min_range_m > r.max_range_m ||
      std::fabs(r.bearing_rad) > 2.0 * M_PI || r.cone_width_rad > 2.0 * M_PI) {
    return InputFault::kOutOfRange;
  }
  return InputFault::kNone;
}

}  // namespace

InputFault validate_sonar(const transport::SonarSample& scan, double max_range_m,
                          std::span<core::RangeReading> out, std::size_t& count) noexcept {
  count = 0;
  if (scan.received_count > core::kMaxReadings || scan.reading_count > core::kMaxReadings ||
      scan.reading_count > out.size()) {
    return InputFault::kOversized;
  }
  if (scan.reading_count == 0) {
    return InputFault::kNoReadings;
  }
  for (std::size_t i = 0; i < scan.reading_count; ++i) {
    const InputFault f = check_reading(scan.readings[i], max_range_m);
    if (f != InputFault::kNone) {
      return f;
    }
  }
  for (std::size_t i = 0; i < scan.reading_count; ++i) {
    out[i] = scan.readings[i];
  }
  count = scan.reading_count;
  return InputFault::kNone;
}

InputFault validate_pose(const transport::PoseSample& pose) noexcept {
  const core::Pose2D& p = pose.pose;
  if (!finite(p.x_m) || !finite(p.y_m) || !finite(p.theta_rad) || !finite(pose.linear_mps) ||
      !finite(pose.angular_radps)) {
    return InputFault::kNonFinite;
  }
  return InputFault::kNone;
}

InputFault validate_goal(const transport::GoalSample& goal) noexcept {
  const core::Goal& g = goal.goal;
  if (!finite(g.x_m) || !finite(g.y_m) || !finite(g.tolerance_m)) {
    return InputFault::kNonFinite;
  }
  if (g.active && g.tolerance_m <= 0.0) {
    return InputFault::kBadTolerance;
  }
  return InputFault::kNone;
}

}  // namespace fuzzynav::server::control
