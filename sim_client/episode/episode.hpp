#pragma once
// One episode: the robot starts at the world's start pose and drives under the planner's
// commands until it reaches the goal, collides, times out or is stuck.
//
// Per control period: sense (sonar/beams) -> link.exchange -> command; then the kinematics
// advance in fixed physics steps, each followed by an exact disc-vs-obstacle check. Moving
// obstacles are placed at the time of each sensing and each check (the episode clock, which
// follows the wall clock over a real-time link).
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/planner/planner.hpp"
#include "sim_client/episode/metrics.hpp"
#include "sim_client/link/link.hpp"
#include "sim_client/sensor/range_sensor.hpp"
#include "sim_client/world/obstacle_map.hpp"

namespace fuzzynav::sim {

enum class Outcome : std::uint8_t { kReached, kCollision, kTimeout, kStuck };

std::string_view to_string(Outcome o) noexcept;

// Who caused a collision: the robot drove into an obstacle (static, or a mover while the robot
// was moving), or a moving obstacle drove into the stopped robot.
enum class CollisionCause : std::uint8_t { kNone, kRobot, kObstacle };

// "robot", "obstacle"; "" for kNone.
std::string_view to_string(CollisionCause c) noexcept;

struct EpisodeConfig {
  double control_period_s = 0.1;  // sensing and planner rate
  double physics_step_s = 0.01;   // kinematics and collision checks
  // Progress: the best distance to the goal so far must shrink by trap_progress_m ...
  double trap_progress_m = 0.3;
  double trap_window_s = 8.0;           // ... within this, else one trap event is counted
  double stuck_time_s = 60.0;           // ... within this, else the episode ends as stuck
  double clock_start_distance_m = 0.1;  // BARN: the clock starts once the robot moved this far
  double clearance_cap_m = 2.0;         // clearance beyond this is reported as this
  // A mover touching the robot while |linear speed| is below this drove into it.
  double stopped_speed_mps = 0.05;
  bool record_path = true;
};

struct EpisodeResult {
  std::string world;
  std::string planner;  // configuration label, e.g. "fuzzy/escape"
  std::string sensor;
  std::uint64_t seed = 0;
  Outcome outcome = Outcome::kTimeout;
  double time_s = 0.0;      // BARN clock: from first 0.1 m of motion to the end
  double sim_time_s = 0.0;  // from the start of the episode
  double path_length_m = 0.0;
  double min_clearance_m = 0.0;
  double smoothness = 0.0;  // mean squared angular acceleration [rad^2/s^4]
  double heading_change_sq_sum_rad2 = 0.0;
  double barn_metric = 0.0;
  double optimal_time_s = 0.0;
  double final_goal_distance_m = 0.0;
  std::uint32_t trap_events = 0;          // counted by the simulator, same rule for all planners
  std::uint32_t planner_trap_events = 0;  // the planner's own count
  std::uint32_t commands_missing = 0;     // exchanges without a command (DDS timeouts)
  std::uint32_t commands_invalid = 0;     // non-finite commands (applied as a stop)
  double longest_command_gap_s = 0.0;     // between commands received (in-process: the period)
  std::uint32_t stale_stops = 0;          // commands received that stopped the robot as stale
  std::uint32_t planner_steps = 0;
  double wall_time_s = 0.0;
  double robot_radius_m = 0.0;
  std::optional<Eigen::Vector2d> collision_point_m;
  CollisionCause collision_cause = CollisionCause::kNone;
  std::string collision_mover;  // name of the mover touched at the collision, if one was
  // Smallest distance between the robot disc and a moving obstacle; NaN in a world without.
  double min_mover_clearance_m = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector2d> trap_points_m;
  std::vector<PathSample> path;
};

struct EpisodeSpec {
  const World* world = nullptr;
  const ObstacleMap* map = nullptr;
  const SensorLayout* sensor = nullptr;
  core::RobotLimits limits;  // radius_m is replaced by the world's robot_radius when it has one
  EpisodeConfig config;
  std::string planner_label;
  std::uint64_t seed = 0;
};

// Runs one episode. Throws std::invalid_argument for an unusable spec, and whatever the link's
// start() throws; never for anything the planner commands.
EpisodeResult run_episode(const EpisodeSpec& spec, PlannerLink& link);

}  // namespace fuzzynav::sim
