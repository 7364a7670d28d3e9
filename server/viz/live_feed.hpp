#pragma once
// fuzzynav-viz's feeder (issue 21): turns what the viewer's transport receives into the live
// view's channels. One thread (the feeder's, never a DDS listener) calls poll() every few tens
// of milliseconds; it reads the inbox without locking (latest values per robot, as the control
// loop does), encodes what is new and hands it to the FoxgloveServer, which only copies it into
// its clients' bounded queues. So a slow client can stall neither the DDS listeners (they only
// write the inbox) nor this thread.
//
// Channels, per robot ROBOT (added when the robot is first heard, removed when it falls silent
// for `expire_s`), ROS 2 types in CDR with their ros2msg schemas where ROS has the type:
//   /ROBOT/scan     sensor_msgs/msg/LaserScan    the sonar readings seen from the robot centre,
//                                                1-degree bins (frame ROBOT/base_link)
//   /ROBOT/pose     geometry_msgs/msg/PoseStamped  (frame map)
//   /ROBOT/path     nav_msgs/msg/Path            the recent path (frame map)
//   /ROBOT/cmd_vel  geometry_msgs/msg/Twist      the command fuzzynavd sent
//   /ROBOT/goal     geometry_msgs/msg/PoseStamped  the active goal (frame map)
//   /ROBOT/status   fuzzynav.PlannerStatus (JSON)  fuzzynav/status as it arrives
//   /ROBOT/planner  fuzzynav.PlannerView (JSON)    fuzzynav/planner_debug in world coordinates:
//                   rays coloured by dangerousness, goal dangerousness and attention, subgoal,
//                   obstacle memory, the loop's lateness and compute time, the recent path
// and for every robot:
//   /tf             tf2_msgs/msg/TFMessage       map -> ROBOT/base_link
//   /fuzzynav/robots fuzzynav.Robots (JSON)      every robot's state, mode and counters
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "server/transport/inbox.hpp"
#include "server/viz/foxglove_server.hpp"

namespace fuzzynav::server::viz {

struct FeedOptions {
  double scan_rate_hz = 10.0;  // at most, per robot (scan, pose, tf, cmd_vel)
  double robots_rate_hz = 2.0;
  double path_rate_hz = 1.0;
  std::size_t path_points = 600;  // the recent path kept per robot
  double path_spacing_m = 0.05;   // a pose nearer than this to the last path point is skipped
  double expire_s = 10.0;         // a robot silent this long is forgotten (channels removed)
};

struct FeedStats {
  std::uint64_t robots_seen = 0;
  std::uint64_t robots_expired = 0;
  std::uint64_t messages = 0;  // handed to the server
  std::size_t robots_now = 0;
};

class LiveFeed {
 public:
  LiveFeed(transport::Inbox& inbox, FoxgloveServer& server, FeedOptions options = {});
  ~LiveFeed();
  LiveFeed(const LiveFeed&) = delete;
  LiveFeed& operator=(const LiveFeed&) = delete;

  // One pass over the inbox: `now_ns` is CLOCK_MONOTONIC (the inbox's receive clock, for
  // ages and rates), `wall_ns` CLOCK_REALTIME (message log times and ROS header stamps).
  void poll(std::int64_t now_ns, std::uint64_t wall_ns);

  [[nodiscard]] FeedStats stats() const noexcept { return stats_; }

  // The JSON schemas of the fuzzynav channels (jsonschema encoding).
  static std::string robots_schema();
  static std::string planner_view_schema();
  static std::string status_schema();

 private:
  struct Robot;
  void adopt(std::size_t slot, Robot& r, std::int64_t now_ns);
  void drop(Robot& r);
  void feed_robot(std::size_t slot, Robot& r, std::int64_t now_ns, std::uint64_t wall_ns);
  void publish_robots(std::uint64_t wall_ns, std::int64_t now_ns);
  void send(std::uint32_t channel, std::uint64_t wall_ns, const std::string& text);
  void send(std::uint32_t channel, std::uint64_t wall_ns, std::span<const std::uint8_t> bytes);

  transport::Inbox& inbox_;
  FoxgloveServer& server_;
  FeedOptions options_;
  std::vector<Robot> robots_;  // per inbox slot
  std::uint32_t tf_channel_ = 0;
  std::uint32_t robots_channel_ = 0;
  std::int64_t next_robots_ns_ = 0;
  FeedStats stats_;
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace fuzzynav::server::viz
