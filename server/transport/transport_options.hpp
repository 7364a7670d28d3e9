#pragma once
// What a participant is (the dds: config section as data), and the transport's error type:
// for code that configures a transport without running one (config loading, its fuzzer).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/transport/robot_share.hpp"
#include "server/transport/security_options.hpp"
#include "server/transport/topics.hpp"

namespace fuzzynav::server::transport {

// Which conventions the topics and types follow: fuzzynav's own (idl/fuzzynav_msgs.idl, keyed
// by robot_id, topics <prefix>/sonar ...) or ROS 2's (idl/ros2_msgs.idl, one namespace per
// robot, topics rt/<ns>/scan ...; server/transport/ros2/ros2_profile.hpp).
enum class Profile : std::uint8_t { kFuzzynav, kRos2 };

// Where a sensor frame sits on the robot (REP-103 base_link: x forward, y left, yaw
// counter-clockwise). There is no TF here: the ros2 profile takes the mounts from the config.
struct Ros2Frame {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  bool operator==(const Ros2Frame&) const = default;
};

// The dds.ros2 section.
struct Ros2Options {
  // Robots as ROS namespaces without the leading '/': robot id "r1" is namespace /r1. The
  // service and operators need the list; a robot's own is its robot id.
  std::vector<std::string> namespaces;
  bool read_scan = true;          // service: <ns>/scan sensor_msgs/LaserScan
  bool read_range = true;         // service: <ns>/range sensor_msgs/Range, one sonar per frame_id
  std::vector<Ros2Frame> frames;  // mounts by frame_id (base_link is always the identity)
  bool twist_stamped = false;     // <ns>/cmd_vel as geometry_msgs/TwistStamped, not Twist
  double goal_tolerance_m = 0.3;  // goal_pose carries none
  // A sonar whose newest Range is older than this is left out of the assembled scan.
  double range_max_age_s = 0.5;
  // Robot role: how it sends its readings (fuzzynav-sim: range for a sonar ring, scan for a
  // lidar).
  bool robot_sends_range = true;
  bool operator==(const Ros2Options&) const = default;
};

// A Fast DDS Discovery Server (dds.fastdds_discovery_servers) as its clients reach it: UDPv4
// address and port. The n-th server of the list (from 0) is the one `fastdds discovery -i n`
// starts: its GUID prefix follows from n, as with ROS_DISCOVERY_SERVER.
struct DiscoveryServer {
  std::string address;  // dotted IPv4
  std::uint16_t port = 11811;
  bool operator==(const DiscoveryServer&) const = default;
};

struct TransportOptions {
  std::string backend = "fastdds";
  Profile profile = Profile::kFuzzynav;
  Ros2Options ros2;  // profile kRos2
  int domain_id = 0;
  // QoS source of truth: Fast DDS XML profiles (or the Cyclone config). Empty: the backend's
  // built-in defaults (loopback unicast discovery is then not guaranteed).
  std::string qos_file;
  std::string topic_prefix = "fuzzynav";  // topics are <prefix>/sonar, <prefix>/cmd, ...
  std::string participant_name = "fuzzynav";
  Role role = Role::kService;
  std::size_t max_robots = 64;
  // The robots whose samples the inbox admits, the others' are dropped: a daemon's share of a
  // split fleet (robots.serve, robots.shard), a robot's own id (fuzzynav-sim). Default: every.
  RobotShare share;
  // Fast DDS: false drops the profile's shared-memory transports (UDP only). true here keeps
  // the profile as written (tests and benchmarks choose through the profile file); the config
  // key dds.shared_memory defaults to false.
  bool shared_memory = true;
  bool reply_on_receive = true;  // dds.reply_on_receive (Outbox::ring_and_reply)
  bool hop_trace = false;        // dds.hop_trace (hop_trace.hpp)
  // Hot standby (server/README "Hot standby"): the command topic's ownership. With
  // exclusive_commands the cmd endpoints use the profiles cmd_exclusive_writer/_reader
  // (EXCLUSIVE ownership, a short DEADLINE that bounds the failover) and the service's writer
  // has ownership_strength; a robot (or viewer) must ask for exclusive ownership too, or it
  // does not match the daemons. false: shared ownership with the cmd_writer/_reader profiles.
  bool exclusive_commands = false;      // dds.command_ownership (auto: ownership_strength > 0)
  std::int32_t ownership_strength = 0;  // dds.ownership_strength (service role)
  SecurityOptions security;             // off by default
  // Fast DDS: the participant is a Discovery Server CLIENT of these servers (discovery goes
  // only through them: no initial peers, no multicast). Empty: simple discovery.
  std::vector<DiscoveryServer> fastdds_discovery_servers;
};

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fuzzynav::server::transport
