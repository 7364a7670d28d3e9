#pragma once
// The link between the simulated robot and a planner.
//
// Data flow per control period:  SensorFrame + RobotSnapshot + Goal  ──exchange──▶  LinkCommand
// The episode loop owns the simulated world and clock; a link only carries what a real robot
// would send (readings, pose, velocities, goal) and brings back the steering command.
//  - in-process: calls core::Planner::step directly, in lockstep: deterministic per seed;
//  - DDS (sim_client/link/dds_link.cpp, built only with FUZZYNAV_WITH_MIDDLEWARE): publishes to
//    fuzzynavd and waits for its command; real_time() is true, so the loop paces itself with
//    the wall clock.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/planner/planner.hpp"

namespace fuzzynav::sim {

// One sensor sweep, robot frame, taken at stamp_ns of simulated time.
struct SensorFrame {
  std::span<const core::RangeReading> readings;
  std::int64_t stamp_ns = 0;
};

// What the robot knows about itself: pose in the world frame and measured velocities.
struct RobotSnapshot {
  core::Pose2D pose;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
};

struct LinkCommand {
  core::Command command;  // applied as is by the kinematics (which clamp to the limits)
  core::PlannerStatus status = core::PlannerStatus::kNoGoal;
  core::PlannerMode mode = core::PlannerMode::kStopped;
  double max_danger = 0.0;        // [0, 1], for pictures coloured by dangerousness
  double goal_attention = 1.0;    // [0, 1]
  std::uint32_t trap_events = 0;  // the planner's own count, if it reports one
  bool received = false;          // false: no command arrived (timeout); command is a stop
};

// The command stream as the robot received it during an episode (DDS link: measured as the
// commands arrive, between exchanges too).
struct CommandStream {
  double longest_gap_s = 0.0;     // longest time between two commands (or since the last one)
  std::uint32_t stale_stops = 0;  // commands that stopped the robot as stale
};

// Everything a link needs to know before the first exchange of an episode.
struct EpisodeSetup {
  std::string world_name;
  core::Goal goal;
  core::RobotLimits limits;
  std::uint64_t seed = 0;
};

class PlannerLink {
 public:
  virtual ~PlannerLink() = default;
  // Called once before each episode: resets planner state (in-process) or publishes the goal
  // and waits for the daemon to be discovered (DDS). Throws std::runtime_error on failure.
  virtual void start(const EpisodeSetup& setup) = 0;
  // One control period: send inputs, return the command to apply until the next exchange.
  virtual LinkCommand exchange(const SensorFrame& frame, const RobotSnapshot& robot,
                               const core::Goal& goal, std::int64_t sim_time_ns) = 0;
  // Called once after each episode (DDS: e.g. cancel the goal). Never throws.
  virtual void finish() noexcept {}
  // What the robot received of the commands since start(); nullopt for a link that answers
  // every exchange in lockstep (in-process: one command per control period).
  [[nodiscard]] virtual std::optional<CommandStream> command_stream() const noexcept {
    return std::nullopt;
  }
  // true: the planner runs on its own clock, so the episode loop must run in real time.
  [[nodiscard]] virtual bool real_time() const noexcept { return false; }
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
};

// In-process, lockstep link around a planner from core/. The planner must outlive the link.
std::unique_ptr<PlannerLink> make_inproc_link(const core::Planner& planner);

struct DdsLinkOptions {
  std::string backend;  // fastdds | cyclonedds; empty: the config's dds.backend
  std::string robot_id = "robot1";
  bool publish_goal = true;           // false (--no-goal): the goal comes from fuzzynav-ctl
  std::string config_path;            // fuzzynavd.yaml (QoS profiles, topic names); empty: default
  double discovery_timeout_s = 10.0;  // wait this long for the daemon before start() throws
  double command_timeout_s = 0.5;     // no command within this: LinkCommand::received = false
  // ROS 2 profile (dds.profile: ros2): a sonar ring is sent as sensor_msgs/Range per sonar
  // (frames sonar_<i>), a beam ring (lidar) as one sensor_msgs/LaserScan (frame base_scan).
  bool sonar_ring = true;
};

// Defined in dds_link.cpp (with middleware) or dds_link_unavailable.cpp (throws
// std::runtime_error "fuzzynav-sim was built without DDS").
std::unique_ptr<PlannerLink> make_dds_link(const DdsLinkOptions& options);

}  // namespace fuzzynav::sim
