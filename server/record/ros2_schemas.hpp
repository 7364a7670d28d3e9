#pragma once
// ROS 2 message types that fuzzynav records, as plain structs with their CDR serializers and
// their `ros2msg` schemas (MCAP Schema encoding "ros2msg"): the type's .msg text, then each
// dependency as a line of 80 '=', "MSG: pkg/Type" and its .msg text, the way rosbag2 writes
// them. The field lists follow the published ROS 2 definitions (builtin_interfaces,
// std_msgs, geometry_msgs, sensor_msgs); comments are left out.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/record/cdr_writer.hpp"

namespace fuzzynav::record::ros2 {

// builtin_interfaces/msg/Time
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
// std_msgs/msg/Header
struct Header {
  Time stamp;
  std::string frame_id;
};
// geometry_msgs/msg/Vector3
struct Vector3 {
  double x = 0, y = 0, z = 0;
};
// geometry_msgs/msg/Twist
struct Twist {
  Vector3 linear, angular;
};
// geometry_msgs/msg/Point
struct Point {
  double x = 0, y = 0, z = 0;
};
// geometry_msgs/msg/Quaternion
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};
// geometry_msgs/msg/Pose
struct Pose {
  Point position;
  Quaternion orientation;
};
// geometry_msgs/msg/PoseStamped
struct PoseStamped {
  Header header;
  Pose pose;
};
// sensor_msgs/msg/LaserScan
struct LaserScan {
  Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0, time_increment = 0, scan_time = 0,
        range_min = 0, range_max = 0;
  std::vector<float> ranges, intensities;
};

// nav_msgs/msg/Path
struct Path {
  Header header;
  std::vector<PoseStamped> poses;
};
// geometry_msgs/msg/Transform
struct Transform {
  Vector3 translation;
  Quaternion rotation;
};
// geometry_msgs/msg/TransformStamped
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Transform transform;
};
// tf2_msgs/msg/TFMessage
struct TFMessage {
  std::vector<TransformStamped> transforms;
};

// Nanoseconds since the epoch as a ROS 2 Time (seconds wrap like ROS 2's int32 sec).
inline Time time_from_ns(std::uint64_t ns) {
  return {static_cast<std::int32_t>(ns / 1'000'000'000U),
          static_cast<std::uint32_t>(ns % 1'000'000'000U)};
}

// A yaw angle as the quaternion of a rotation about z.
inline Quaternion quaternion_from_yaw(double yaw) {
  return {0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
}

// The fields of each type, appended to the writer (nested types included).
inline void serialize(CdrWriter& w, const Time& m) {
  w.write(m.sec);
  w.write(m.nanosec);
}
inline void serialize(CdrWriter& w, const Header& m) {
  serialize(w, m.stamp);
  w.write_string(m.frame_id);
}
inline void serialize(CdrWriter& w, const Vector3& m) {
  for (double v : {m.x, m.y, m.z}) {
    w.write(v);
  }
}
inline void serialize(CdrWriter& w, const Twist& m) {
  serialize(w, m.linear);
  serialize(w, m.angular);
}
inline void serialize(CdrWriter& w, const Point& m) {
  for (double v : {m.x, m.y, m.z}) {
    w.write(v);
  }
}
inline void serialize(CdrWriter& w, const Quaternion& m) {
  for (double v : {m.x, m.y, m.z, m.w}) {
    w.write(v);
  }
}
inline void serialize(CdrWriter& w, const Pose& m) {
  serialize(w, m.position);
  serialize(w, m.orientation);
}
inline void serialize(CdrWriter& w, const PoseStamped& m) {
  serialize(w, m.header);
  serialize(w, m.pose);
}
inline void serialize(CdrWriter& w, const LaserScan& m) {
  serialize(w, m.header);
  for (float v : {m.angle_min, m.angle_max, m.angle_increment, m.time_increment, m.scan_time,
                  m.range_min, m.range_max}) {
    w.write(v);
  }
  w.write_sequence(std::span<const float>(m.ranges));
  w.write_sequence(std::span<const float>(m.intensities));
}

inline void serialize(CdrWriter& w, const Path& m) {
  serialize(w, m.header);
  w.write_sequence_length(static_cast<std::uint32_t>(m.poses.size()));
  for (const PoseStamped& p : m.poses) {
    serialize(w, p);
  }
}
inline void serialize(CdrWriter& w, const Transform& m) {
  serialize(w, m.translation);
  serialize(w, m.rotation);
}
inline void serialize(CdrWriter& w, const TransformStamped& m) {
  serialize(w, m.header);
  w.write_string(m.child_frame_id);
  serialize(w, m.transform);
}
inline void serialize(CdrWriter& w, const TFMessage& m) {
  w.write_sequence_length(static_cast<std::uint32_t>(m.transforms.size()));
  for (const TransformStamped& t : m.transforms) {
    serialize(w, t);
  }
}

// One whole message: the writer reset, then the message. Returns the writer's bytes.
template <typename Message>
std::span<const std::uint8_t> encode(CdrWriter& w, const Message& m) {
  w.reset();
  serialize(w, m);
  return w.bytes();
}

// A schema for MCAP: name "pkg/msg/Type", encoding "ros2msg", text as described above.
struct Schema {
  std::string name;
  std::string text;
  static constexpr std::string_view kEncoding = "ros2msg";
};

// Joins a type's .msg text with its dependencies' ({"pkg/Type", text} in any order, each
// once), with rosbag2's separators. For fuzzynav's own message package too.
std::string compose_ros2msg(
    std::string_view msg_text,
    std::initializer_list<std::pair<std::string_view, std::string_view>> dependencies);

Schema time_schema();
Schema header_schema();
Schema twist_schema();
Schema pose_stamped_schema();
Schema laser_scan_schema();
Schema path_schema();
Schema tf_message_schema();

}  // namespace fuzzynav::record::ros2
