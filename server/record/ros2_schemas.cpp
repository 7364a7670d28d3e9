#include "server/record/ros2_schemas.hpp"

namespace fuzzynav::record::ros2 {
namespace {

// The .msg texts (fields only) of the published ROS 2 definitions.
constexpr std::string_view kTime =
    "int32 sec\n"
    "uint32 nanosec\n";
constexpr std::string_view kHeader =
    "builtin_interfaces/Time stamp\n"
    "string frame_id\n";
constexpr std::string_view kVector3 =
    "float64 x\n"
    "float64 y\n"
    "float64 z\n";
constexpr std::string_view kTwist =
    "Vector3 linear\n"
    "Vector3 angular\n";
constexpr std::string_view kPoint =
    "float64 x\n"
    "float64 y\n"
    "float64 z\n";
constexpr std::string_view kQuaternion =
    "float64 x 0\n"
    "float64 y 0\n"
    "float64 z 0\n"
    "float64 w 1\n";
constexpr std::string_view kPose =
    "Point position\n"
    "Quaternion orientation\n";
constexpr std::string_view kPoseStamped =
    "std_msgs/Header header\n"
    "Pose pose\n";
constexpr std::string_view kLaserScan =
    "std_msgs/Header header\n"
    "float32 angle_min\n"
    "float32 angle_max\n"
    "float32 angle_increment\n"
    "float32 time_increment\n"
    "float32 scan_time\n"
    "float32 range_min\n"
    "float32 range_max\n"
    "float32[] ranges\n"
    "float32[] intensities\n";
constexpr std::string_view kPath =
    "std_msgs/Header header\n"
    "geometry_msgs/PoseStamped[] poses\n";
constexpr std::string_view kTransform =
    "Vector3 translation\n"
    "Quaternion rotation\n";
constexpr std::string_view kTransformStamped =
    "std_msgs/Header header\n"
    "string child_frame_id\n"
    "Transform transform\n";
constexpr std::string_view kTFMessage = "geometry_msgs/TransformStamped[] transforms\n";

constexpr std::string_view kSeparator =
    "================================================================================\n";

}  // namespace

std::string compose_ros2msg(
    std::string_view msg_text,
    std::initializer_list<std::pair<std::string_view, std::string_view>> dependencies) {
  std::string out(msg_text);
  for (const auto& [type, text] : dependencies) {
    if (!out.empty() && out.back() != '\n') {
      out += '\n';
    }
    out += kSeparator;
    out += "MSG: ";
    out += type;
    out += '\n';
    out += text;
  }
  return out;
}

Schema time_schema() {
  return {"builtin_interfaces/msg/Time", std::string(kTime)};
}

Schema header_schema() {
  return {"std_msgs/msg/Header", compose_ros2msg(kHeader, {{"builtin_interfaces/Time", kTime}})};
}

Schema twist_schema() {
  return {"geometry_msgs/msg/Twist",
          compose_ros2msg(kTwist, {{"geometry_msgs/Vector3", kVector3}})};
}

Schema pose_stamped_schema() {
  return {"geometry_msgs/msg/PoseStamped",
          compose_ros2msg(kPoseStamped, {{"std_msgs/Header", kHeader},
                                         {"builtin_interfaces/Time", kTime},
                                         {"geometry_msgs/Pose", kPose},
                                         {"geometry_msgs/Point", kPoint},
                                         {"geometry_msgs/Quaternion", kQuaternion}})};
}

Schema laser_scan_schema() {
  return {"sensor_msgs/msg/LaserScan",
          compose_ros2msg(kLaserScan,
                          {{"std_msgs/Header", kHeader}, {"builtin_interfaces/Time", kTime}})};
}

Schema path_schema() {
  return {"nav_msgs/msg/Path", compose_ros2msg(kPath, {{"std_msgs/Header", kHeader},
                                                       {"builtin_interfaces/Time", kTime},
                                                       {"geometry_msgs/PoseStamped", kPoseStamped},
                                                       {"geometry_msgs/Pose", kPose},
                                                       {"geometry_msgs/Point", kPoint},
                                                       {"geometry_msgs/Quaternion", kQuaternion}})};
}

Schema tf_message_schema() {
  return {"tf2_msgs/msg/TFMessage",
          compose_ros2msg(kTFMessage, {{"geometry_msgs/TransformStamped", kTransformStamped},
                                       {"std_msgs/Header", kHeader},
                                       {"builtin_interfaces/Time", kTime},
                                       {"geometry_msgs/Transform", kTransform},
                                       {"geometry_msgs/Vector3", kVector3},
                                       {"geometry_msgs/Quaternion", kQuaternion}})};
}

}  // namespace fuzzynav::record::ros2
