#include "sim_client/episode/episode.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "sim_client/robot/kinematics.hpp"
#include "sim_client/world/moving_obstacles.hpp"

namespace fuzzynav::sim {

std::string_view to_string(Outcome o) noexcept {
  switch (o) {
    case Outcome::kReached:
      return "reached";
    case Outcome::kCollision:
      return "collision";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kStuck:
      return "stuck";
  }
  return "unknown";
}

std::string_view to_string(CollisionCause c) noexcept {
  switch (c) {
    case CollisionCause::kNone:
      return "";
    case CollisionCause::kRobot:
      return "robot";
    case CollisionCause::kObstacle:
      return "obstacle";
  }
  return "unknown";
}

namespace {

std::int64_t to_ns(double s) {
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

void validate(const EpisodeSpec& spec) {
  if (spec.world == nullptr || spec.map == nullptr || spec.sensor == nullptr) {
    throw std::invalid_argument("episode spec needs a world, its obstacle map and a sensor");
  }
  const EpisodeConfig& c = spec.config;
  if (!(c.physics_step_s > 0.0 && c.control_period_s >= c.physics_step_s && c.trap_window_s > 0.0 &&
        c.stuck_time_s > 0.0 && c.trap_progress_m > 0.0 && c.clock_start_distance_m >= 0.0 &&
        c.clearance_cap_m > 0.0 && c.stopped_speed_mps >= 0.0)) {
    throw std::invalid_argument(
        "episode config: need 0 < physics_step <= control_period and positive windows");
  }
}

}  // namespace

EpisodeResult run_episode(const EpisodeSpec& spec, PlannerLink& link) {
  validate(spec);
  const World& world = *spec.world;
  const ObstacleMap& map = *spec.map;
  const EpisodeConfig& cfg = spec.config;
  core::RobotLimits limits = spec.limits;
  if (world.robot_radius_m) {
    limits.radius_m = *world.robot_radius_m;
  }
  const Kinematics kinematics(limits);
  RangeSensor sensor(*spec.sensor, spec.seed);
  const double radius = limits.radius_m;

  EpisodeResult r;
  r.world = world.name;
  r.planner = spec.planner_label;
  r.sensor = spec.sensor->name;
  r.seed = spec.seed;
  r.optimal_time_s = world.optimal_time_s;
  r.robot_radius_m = radius;

  const core::Goal goal{world.goal_m.x(), world.goal_m.y(), world.goal_tolerance_m, true};
  link.start({world.name, goal, limits, spec.seed});
  const auto wall_start = std::chrono::steady_clock::now();

  RobotState state;
  state.pose = world.start;
  const Eigen::Vector2d start_xy(world.start.x_m, world.start.y_m);
  const auto position = [&] { return Eigen::Vector2d(state.pose.x_m, state.pose.y_m); };
  const auto goal_distance = [&] { return (position() - world.goal_m).norm(); };
  // Moving obstacles, placed at the episode time before every sensing and every check.
  MovingObstacles movers(world);
  const MovingObstacles* sensed_movers = movers.empty() ? nullptr : &movers;
  std::ptrdiff_t nearest_mover = -1;
  double mover_clearance = std::numeric_limits<double>::infinity();
  const auto clearance = [&] {
    const double fixed = map.distance(position(), radius + cfg.clearance_cap_m) - radius;
    if (movers.empty()) {
      return fixed;
    }
    mover_clearance =
        movers.distance(position(), radius + cfg.clearance_cap_m, &nearest_mover) - radius;
    r.min_mover_clearance_m = std::isnan(r.min_mover_clearance_m)
                                  ? mover_clearance
                                  : std::min(r.min_mover_clearance_m, mover_clearance);
    return std::min(fixed, mover_clearance);
  };
  // At a collision: a mover touching a robot that (nearly) stands still drove into it.
  const auto record_collision = [&] {
    r.collision_point_m = position();
    const bool mover_touches = nearest_mover >= 0 && mover_clearance <= 0.0;
    if (mover_touches) {
      r.collision_mover = movers.mover(static_cast<std::size_t>(nearest_mover)).name;
    }
    const bool static_touches =
        map.distance(position(), radius + cfg.clearance_cap_m) - radius <= 0.0;
    r.collision_cause =
        mover_touches && !static_touches && std::abs(state.linear_mps) < cfg.stopped_speed_mps
            ? CollisionCause::kObstacle
            : CollisionCause::kRobot;
  };

  const int substeps =
      std::max(1, static_cast<int>(std::lround(cfg.control_period_s / cfg.physics_step_s)));
  const double dt = cfg.control_period_s / substeps;
  const std::int64_t period_ns = to_ns(cfg.control_period_s);
  std::array<core::RangeReading, core::kMaxReadings> readings{};
  const std::size_t n_readings = spec.sensor->sensors.size();

  double t = 0.0;
  std::int64_t t_ns = 0;
  double clock_start_s = -1.0;  // BARN clock not started yet
  double current_clearance = clearance();
  r.min_clearance_m = current_clearance;
  double progress_ref_m = goal_distance();
  double last_progress_s = 0.0;
  bool in_trap = false;
  std::optional<Outcome> outcome;
  if (current_clearance < 0.0) {  // an infeasible start is a collision at t = 0
    outcome = Outcome::kCollision;
    record_collision();
  }
  const double hard_limit_s = world.timeout_s + cfg.stuck_time_s;

  while (!outcome) {
    if (goal_distance() <= world.goal_tolerance_m) {
      outcome = Outcome::kReached;
      break;
    }
    movers.set_time(t);
    sensor.sense(map, sensed_movers, state.pose, std::span(readings.data(), n_readings));
    const SensorFrame frame{std::span<const core::RangeReading>(readings.data(), n_readings), t_ns};
    const LinkCommand cmd =
        link.exchange(frame, {state.pose, state.linear_mps, state.angular_radps}, goal, t_ns);
    ++r.planner_steps;
    if (!cmd.received) {
      ++r.commands_missing;
    }
    r.planner_trap_events = std::max(r.planner_trap_events, cmd.trap_events);
    if (cfg.record_path) {
      r.path.push_back({t, state.pose.x_m, state.pose.y_m, state.pose.theta_rad, state.linear_mps,
                        state.angular_radps, cmd.max_danger, current_clearance});
    }
    const core::Command command = cmd.received ? cmd.command : core::Command{};
    bool command_ok = true;
    for (int i = 0; i < substeps && !outcome; ++i) {
      const Eigen::Vector2d before = position();
      command_ok = kinematics.step(state, command, dt) && command_ok;
      t += dt;
      movers.set_time(t);
      r.path_length_m += (position() - before).norm();
      current_clearance = clearance();
      r.min_clearance_m = std::min(r.min_clearance_m, current_clearance);
      if (clock_start_s < 0.0 && (position() - start_xy).norm() >= cfg.clock_start_distance_m) {
        clock_start_s = t;
      }
      if (current_clearance <= 0.0) {
        outcome = Outcome::kCollision;
        record_collision();
      } else if (goal_distance() <= world.goal_tolerance_m) {
        outcome = Outcome::kReached;
      }
    }
    if (!command_ok) {
      ++r.commands_invalid;
    }
    t_ns += period_ns;
    if (outcome) {
      break;
    }

    // Progress bookkeeping, identical for every planner: a trap event is a stall of goal
    // progress for trap_window_s; a stall of stuck_time_s ends the episode.
    const double d = goal_distance();
    if (d < progress_ref_m - cfg.trap_progress_m) {
      progress_ref_m = d;
      last_progress_s = t;
      in_trap = false;
    } else if (!in_trap && t - last_progress_s >= cfg.trap_window_s) {
      in_trap = true;
      ++r.trap_events;
      r.trap_points_m.push_back(position());
    }
    if (t - last_progress_s >= cfg.stuck_time_s) {
      outcome = Outcome::kStuck;
    } else if ((clock_start_s >= 0.0 && t - clock_start_s >= world.timeout_s) ||
               t >= hard_limit_s) {
      outcome = Outcome::kTimeout;
    }
    if (link.real_time()) {
      std::this_thread::sleep_until(wall_start + std::chrono::nanoseconds(t_ns));
    }
  }
  const std::optional<CommandStream> stream = link.command_stream();
  r.longest_command_gap_s = stream ? stream->longest_gap_s : cfg.control_period_s;
  r.stale_stops = stream ? stream->stale_stops : 0;
  link.finish();

  r.outcome = *outcome;
  r.sim_time_s = t;
  r.time_s = clock_start_s < 0.0 ? 0.0 : t - clock_start_s;
  if (cfg.record_path) {  // the final pose closes the path
    r.path.push_back({t, state.pose.x_m, state.pose.y_m, state.pose.theta_rad, state.linear_mps,
                      state.angular_radps, r.path.empty() ? 0.0 : r.path.back().danger,
                      current_clearance});
  }
  r.smoothness = mean_squared_angular_acceleration(r.path);
  r.heading_change_sq_sum_rad2 = heading_change_sq_sum(r.path);
  r.barn_metric = barn_metric(r.outcome == Outcome::kReached, world.optimal_time_s, r.time_s);
  r.final_goal_distance_m = goal_distance();
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace fuzzynav::sim
