#pragma once
// Which DDS endpoints a participant has, decided once from its role and security settings,
// for every backend alike: each endpoint is a topic, a direction, a partition and, with the
// per-robot binding, the robot it serves. A backend creates exactly these.
//   service:  sonar, pose, goal readers; cmd, status, planner_debug writers (default
//             partition), or with dds.security.bind_robots per listed robot: a cmd and a status
//             writer and sonar, pose and goal readers in the partition named after it
//             (planner_debug stays in the default)
//   robot:    sonar, pose, goal writers; cmd reader (its own partition with the binding)
//   operator: goal writer; status reader, or with the binding per robot it is bound to
//             (dds.security.robots) a goal writer and a status reader in that robot's partition
//   viewer:   a reader of every topic (default partition), or with the binding: a
//             planner_debug reader in the default partition and per listed robot cmd, sonar,
//             pose, goal and status readers in its partition, as the service has them
// In the ROS 2 profile (ros2/ros2_profile.hpp) every robot is a namespace with topics of its
// own: the service has per robot a LaserScan and/or Range reader, an Odometry and a PoseStamped
// reader and a Twist writer, and one DiagnosticArray writer on /diagnostics (no planner_debug);
// a robot the mirror image for its namespace; an operator a PoseStamped writer per robot and a
// DiagnosticArray reader. There is no viewer in the ROS 2 profile.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/transport/security_options.hpp"
#include "server/transport/topics.hpp"

namespace fuzzynav::server::transport {

enum class Direction : std::uint8_t { kWriter, kReader };

// The DDS type of an endpoint: fuzzynav's own for its topic, or a ROS 2 message.
enum class Wire : std::uint8_t {
  kFuzzynav,
  kLaserScan,        // sensor_msgs/msg/LaserScan   (sonar)
  kRange,            // sensor_msgs/msg/Range       (sonar, one reading per sample)
  kOdometry,         // nav_msgs/msg/Odometry       (pose)
  kPoseStamped,      // geometry_msgs/msg/PoseStamped (goal)
  kTwist,            // geometry_msgs/msg/Twist     (command)
  kTwistStamped,     // geometry_msgs/msg/TwistStamped (command)
  kDiagnosticArray,  // diagnostic_msgs/msg/DiagnosticArray (status)
};
inline constexpr std::size_t kWireCount = 8;

struct Endpoint {
  Topic topic = Topic::kSonar;
  Direction direction = Direction::kReader;
  std::string partition;             // empty: the default partition
  std::optional<std::size_t> robot;  // index into EndpointPlan::robots: serves that robot only
  Wire wire = Wire::kFuzzynav;
  std::string name;  // the DDS topic name
};

struct EndpointPlan {
  // The robots with endpoints of their own: one partition each (service, binding), or one
  // namespace each (ROS 2 profile).
  std::vector<std::string> robots;
  std::vector<Endpoint> endpoints;
  std::array<bool, kTopicCount> topics{};  // topics with at least one endpoint
  // The one writer of a topic (not per robot), by topic.
  std::array<std::optional<std::size_t>, kTopicCount> writer{};
  // The writer of each of `robots`, by topic: commands and status (service, binding; commands
  // in ROS 2) and goals (operator, binding or ROS 2); empty for a topic written by one shared
  // writer.
  std::array<std::vector<std::size_t>, kTopicCount> robot_writer{};
};

struct TransportOptions;

// Appends e to the plan: marks its topic, and indexes it as the topic's writer (shared, or of
// its robot).
void add_endpoint(EndpointPlan& plan, Endpoint e);

// The fuzzynav profile's plan (names are set by plan_endpoints(options)). Throws
// TransportError when a partition name cannot name a robot (robot_partition_problem), or for an
// operator or viewer with the binding and no robots listed.
EndpointPlan plan_endpoints(Role role, const SecurityOptions& security);
// Every endpoint of a participant with these options, named, in either profile.
EndpointPlan plan_endpoints(const TransportOptions& options);

}  // namespace fuzzynav::server::transport
