#pragma once
// Cyclone DDS wire types of the ROS 2 profile (idlc, idl/ros2_msgs.idl) <-> the plain samples,
// through the backend-neutral conversions of server/transport/ros2/ros2_profile.hpp. Received
// samples are Cyclone's loans (the types are unbounded); a sent message points into buffers of
// its Ros2Out scratch, so nothing is allocated to send. from_ros fills every field but robot_id
// and receive_ns (the inbox's) and returns false when the sample is unusable.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "ros2_msgs.h"
#include "server/transport/ros2/ros2_profile.hpp"
#include "server/transport/samples.hpp"

namespace fuzzynav::server::cyclonedds::ros2wire {

namespace ros2 = transport::ros2;
using LaserScan = sensor_msgs_msg_dds__LaserScan_;
using Range = sensor_msgs_msg_dds__Range_;
using Odometry = nav_msgs_msg_dds__Odometry_;
using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using Twist = geometry_msgs_msg_dds__Twist_;
using TwistStamped = geometry_msgs_msg_dds__TwistStamped_;
using DiagnosticArray = diagnostic_msgs_msg_dds__DiagnosticArray_;
using DiagnosticStatus = diagnostic_msgs_msg_dds__DiagnosticStatus_;

inline std::string_view text_of(const char* s) {
  return s == nullptr ? std::string_view() : std::string_view(s);
}

bool from_ros(const LaserScan& m, const transport::Ros2Options& o, std::string_view ns,
              std::uint64_t seq, transport::SonarSample& s);
ros2::RangeView view_of(const Range& m);
bool from_ros(const Odometry& m, std::uint64_t seq, transport::PoseSample& s);
bool from_ros(const PoseStamped& m, double tolerance_m, std::uint64_t seq,
              transport::GoalSample& s);
bool from_ros(const Twist& m, std::uint64_t seq, transport::CommandSample& s);
bool from_ros(const TwistStamped& m, std::uint64_t seq, transport::CommandSample& s);
bool from_ros(const DiagnosticStatus& m, transport::StatusSample& s);

// The send scratch of one transport: messages and the buffers they point into.
struct Ros2Out {
  Ros2Out() = default;
  Ros2Out(const Ros2Out&) = delete;
  Ros2Out& operator=(const Ros2Out&) = delete;
  LaserScan scan{};
  std::array<float, core::kMaxReadings> ranges{};
  Range range{};
  Odometry odom{};
  PoseStamped goal{};
  Twist twist{};
  TwistStamped twist_stamped{};
  DiagnosticArray diagnostics{};
  DiagnosticStatus status{};
  std::array<diagnostic_msgs_msg_dds__KeyValue_, ros2::kStatusValueCount> values{};
  ros2::StatusTexts texts;
  std::array<char, transport::kMaxRobotIdLength + 1> hardware_id{};
};

const LaserScan& to_ros(const transport::SonarSample& s, Ros2Out& out);
// Reading i of s as the Range of frame sonar_<i>.
const Range& to_ros(const transport::SonarSample& s, std::size_t i, Ros2Out& out);
const Odometry& to_ros(const transport::PoseSample& s, Ros2Out& out);
const PoseStamped& to_ros(const transport::GoalSample& s, Ros2Out& out);
const Twist& to_twist(const transport::CommandSample& s, Ros2Out& out);
const TwistStamped& to_twist_stamped(const transport::CommandSample& s, Ros2Out& out);
const DiagnosticArray& to_ros(const transport::StatusSample& s, Ros2Out& out);

}  // namespace fuzzynav::server::cyclonedds::ros2wire
