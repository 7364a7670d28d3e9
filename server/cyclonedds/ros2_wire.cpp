#include "server/cyclonedds/ros2_wire.hpp"

#include <cmath>
#include <limits>

namespace fuzzynav::server::cyclonedds::ros2wire {

namespace {

// Cyclone's string members are char*; a sent one points at text we keep alive.
char* chars(std::string_view text_with_nul) {
  return const_cast<char*>(text_with_nul.data());  // NOLINT(cppcoreguidelines-pro-type-const-cast)
}

std::int64_t stamp_of(const std_msgs_msg_dds__Header_& h) {
  return ros2::from_ros_time(h.stamp.sec, h.stamp.nanosec);
}

void set_header(std_msgs_msg_dds__Header_& h, std::int64_t stamp_ns, const char* frame) {
  const ros2::RosTime t = ros2::to_ros_time(stamp_ns);
  h.stamp.sec = t.sec;
  h.stamp.nanosec = t.nanosec;
  h.frame_id = chars(frame);
}

void set_twist(const transport::CommandSample& s, Twist& m) {
  m.linear = {s.command.linear_mps, 0.0, 0.0};
  m.angular = {0.0, 0.0, s.command.angular_radps};
}

}  // namespace

bool from_ros(const LaserScan& m, const transport::Ros2Options& o, std::string_view ns,
              std::uint64_t seq, transport::SonarSample& s) {
  ros2::LaserScanView v;
  v.stamp_ns = stamp_of(m.header);
  v.frame_id = text_of(m.header.frame_id);
  v.angle_min = m.angle_min;
  v.angle_increment = m.angle_increment;
  v.range_min = m.range_min;
  v.range_max = m.range_max;
  v.ranges = m.ranges._buffer;
  v.count = m.ranges._length;
  return ros2::scan_to_sample(v, o, ns, seq, s);
}

ros2::RangeView view_of(const Range& m) {
  ros2::RangeView v;
  v.stamp_ns = stamp_of(m.header);
  v.frame_id = text_of(m.header.frame_id);
  v.field_of_view = m.field_of_view;
  v.min_range = m.min_range;
  v.max_range = m.max_range;
  v.range = m.range;
  return v;
}

bool from_ros(const Odometry& m, std::uint64_t seq, transport::PoseSample& s) {
  s.seq = seq;
  s.stamp_ns = stamp_of(m.header);
  const auto& p = m.pose.pose;
  s.pose.x_m = p.position.x;
  s.pose.y_m = p.position.y;
  s.pose.theta_rad =
      ros2::yaw_of(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
  s.linear_mps = m.twist.twist.linear.x;
  s.angular_radps = m.twist.twist.angular.z;
  return true;  // NaN and out-of-range values are the control loop's to judge
}

bool from_ros(const PoseStamped& m, double tolerance_m, std::uint64_t seq,
              transport::GoalSample& s) {
  ros2::goal_from(stamp_of(m.header), m.pose.position.x, m.pose.position.y, tolerance_m, seq, s);
  return true;
}

bool from_ros(const Twist& m, std::uint64_t seq, transport::CommandSample& s) {
  ros2::command_from(m.linear.x, m.angular.z, 0, seq, s);
  return true;
}

bool from_ros(const TwistStamped& m, std::uint64_t seq, transport::CommandSample& s) {
  ros2::command_from(m.twist.linear.x, m.twist.angular.z, stamp_of(m.header), seq, s);
  return true;
}

bool from_ros(const DiagnosticStatus& m, transport::StatusSample& s) {
  std::array<ros2::KeyValueView, 64> kv;
  const std::size_t n = std::min<std::size_t>(kv.size(), m.values._length);
  for (std::size_t i = 0; i < n; ++i) {
    kv[i] = {text_of(m.values._buffer[i].key), text_of(m.values._buffer[i].value)};
  }
  return ros2::status_from_values(text_of(m.name), text_of(m.hardware_id), {kv.data(), n}, s);
}

const LaserScan& to_ros(const transport::SonarSample& s, Ros2Out& out) {
  const ros2::LaserScanFields f = ros2::scan_fields_of(s);
  LaserScan& m = out.scan;
  set_header(m.header, s.stamp_ns, ros2::kScanFrame.data());
  m.angle_min = f.angle_min;
  m.angle_max = f.angle_max;
  m.angle_increment = f.angle_increment;
  m.time_increment = 0.0F;
  m.scan_time = 0.0F;
  m.range_min = f.range_min;
  m.range_max = f.range_max;
  const std::size_t n = std::min<std::size_t>(s.reading_count, out.ranges.size());
  for (std::size_t i = 0; i < n; ++i) {
    out.ranges[i] = ros2::rep117_of(s.readings[i]);
  }
  m.ranges = {static_cast<std::uint32_t>(out.ranges.size()), static_cast<std::uint32_t>(n),
              out.ranges.data(), false};
  m.intensities = {0, 0, nullptr, false};
  return m;
}

const Range& to_ros(const transport::SonarSample& s, std::size_t i, Ros2Out& out) {
  const core::RangeReading& r = s.readings[i];
  Range& m = out.range;
  // The name table lives as long as the process: the sample may point into it.
  set_header(m.header, s.stamp_ns, ros2::sonar_frame(i).c_str());
  m.radiation_type = 0;  // ULTRASOUND
  m.field_of_view = static_cast<float>(r.cone_width_rad);
  m.min_range = static_cast<float>(r.min_range_m);
  m.max_range = static_cast<float>(r.max_range_m);
  m.range = ros2::rep117_of(r);
  m.variance = 0.0F;  // unknown
  return m;
}

const Odometry& to_ros(const transport::PoseSample& s, Ros2Out& out) {
  Odometry& m = out.odom;
  set_header(m.header, s.stamp_ns, ros2::kOdomFrame.data());
  m.child_frame_id = chars(ros2::kBaseFrame);
  const ros2::Quat q = ros2::quat_of_yaw(s.pose.theta_rad);
  m.pose.pose.position = {s.pose.x_m, s.pose.y_m, 0.0};
  m.pose.pose.orientation = {q.x, q.y, q.z, q.w};
  std::fill(std::begin(m.pose.covariance), std::end(m.pose.covariance), 0.0);
  m.twist.twist.linear = {s.linear_mps, 0.0, 0.0};
  m.twist.twist.angular = {0.0, 0.0, s.angular_radps};
  std::fill(std::begin(m.twist.covariance), std::end(m.twist.covariance), 0.0);
  return m;
}

const PoseStamped& to_ros(const transport::GoalSample& s, Ros2Out& out) {
  PoseStamped& m = out.goal;
  set_header(m.header, s.stamp_ns, ros2::kOdomFrame.data());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.pose.position = {s.goal.active ? s.goal.x_m : nan, s.goal.active ? s.goal.y_m : nan, 0.0};
  m.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  return m;
}

const Twist& to_twist(const transport::CommandSample& s, Ros2Out& out) {
  set_twist(s, out.twist);
  return out.twist;
}

const TwistStamped& to_twist_stamped(const transport::CommandSample& s, Ros2Out& out) {
  set_header(out.twist_stamped.header, ros2::wall_clock_ns(), ros2::kBaseFrame.data());
  set_twist(s, out.twist_stamped.twist);
  return out.twist_stamped;
}

const DiagnosticArray& to_ros(const transport::StatusSample& s, Ros2Out& out) {
  ros2::status_texts(s, out.texts);
  const std::string_view id = s.robot_id.view();
  std::copy_n(id.data(), id.size(), out.hardware_id.data());
  out.hardware_id[id.size()] = '\0';
  for (std::size_t i = 0; i < out.values.size(); ++i) {
    out.values[i].key = chars(out.texts.values[i].key);
    out.values[i].value = out.texts.values[i].value.data();
  }
  DiagnosticStatus& d = out.status;
  d.level = ros2::diagnostic_level(s);
  d.name = out.texts.name.data();
  d.message = out.texts.message.data();
  d.hardware_id = out.hardware_id.data();
  d.values = {static_cast<std::uint32_t>(out.values.size()),
              static_cast<std::uint32_t>(out.values.size()), out.values.data(), false};
  DiagnosticArray& m = out.diagnostics;
  set_header(m.header, ros2::wall_clock_ns(), "");
  m.status = {1, 1, &d, false};
  return m;
}

}  // namespace fuzzynav::server::cyclonedds::ros2wire
