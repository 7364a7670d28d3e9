#include "sim_client/report/episode_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include "sim_client/report/json_writer.hpp"

namespace fuzzynav::sim {
namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void write_episode_fields(JsonWriter& j, const EpisodeResult& r) {
  j.field("world", r.world)
      .field("planner", r.planner)
      .field("sensor", r.sensor)
      .field("seed", r.seed)
      .field("outcome", to_string(r.outcome))
      .field("time_s", r.time_s)
      .field("sim_time_s", r.sim_time_s)
      .field("path_length_m", r.path_length_m)
      .field("min_clearance_m", r.min_clearance_m)
      .field("smoothness", r.smoothness)
      .field("heading_change_sq_sum_rad2", r.heading_change_sq_sum_rad2)
      .field("barn_metric", r.barn_metric)
      .field("optimal_time_s", r.optimal_time_s)
      .field("final_goal_distance_m", r.final_goal_distance_m)
      .field("trap_events", r.trap_events)
      .field("planner_trap_events", r.planner_trap_events)
      .field("commands_missing", r.commands_missing)
      .field("commands_invalid", r.commands_invalid)
      .field("longest_command_gap_s", r.longest_command_gap_s)
      .field("stale_stops", r.stale_stops)
      .field("planner_steps", r.planner_steps)
      .field("robot_radius_m", r.robot_radius_m)
      .field("wall_time_s", r.wall_time_s);
  j.key("collision_point_m");
  if (r.collision_point_m) {
    j.begin_array().value(r.collision_point_m->x()).value(r.collision_point_m->y()).end_array();
  } else {
    j.value(std::numeric_limits<double>::quiet_NaN());  // null
  }
  j.key("trap_points_m").begin_array();
  for (const Eigen::Vector2d& p : r.trap_points_m) {
    j.begin_array().value(p.x()).value(p.y()).end_array();
  }
  j.end_array();
  // Moving obstacles (issue 22); null when there was no collision, mover or such mover.
  constexpr double kNull = std::numeric_limits<double>::quiet_NaN();
  j.key("collision_cause");
  if (r.collision_cause == CollisionCause::kNone) {
    j.value(kNull);
  } else {
    j.value(to_string(r.collision_cause));
  }
  j.key("collision_mover");
  if (r.collision_mover.empty()) {
    j.value(kNull);
  } else {
    j.value(r.collision_mover);
  }
  j.field("min_mover_clearance_m", r.min_mover_clearance_m);
}

}  // namespace

std::string summary_line(const EpisodeResult& r) {
  std::string s = r.world + " " + r.planner + " " + r.sensor + " seed " + std::to_string(r.seed) +
                  ": " + std::string(to_string(r.outcome)) + " after " + fixed(r.time_s, 1) +
                  " s, path " + fixed(r.path_length_m, 2) + " m, min clearance " +
                  fixed(r.min_clearance_m, 3) + " m, smoothness " + fixed(r.smoothness, 3) +
                  " rad^2/s^4, traps " + std::to_string(r.trap_events) + ", BARN " +
                  fixed(r.barn_metric, 3);
  if (r.collision_point_m) {
    s += ", collision at (" + fixed(r.collision_point_m->x(), 2) + ", " +
         fixed(r.collision_point_m->y(), 2) + ")";
  }
  if (r.collision_cause == CollisionCause::kObstacle) {
    s += ", hit by mover " + r.collision_mover;
  } else if (!r.collision_mover.empty()) {
    s += " with mover " + r.collision_mover;
  }
  return s;
}

void write_episode_json(std::ostream& out, const EpisodeResult& r, bool with_path) {
  JsonWriter j(out);
  j.begin_object();
  write_episode_fields(j, r);
  if (with_path) {
    j.key("path").begin_array();
    for (const PathSample& p : r.path) {
      j.begin_object()
          .field("t_s", p.t_s)
          .field("x_m", p.x_m)
          .field("y_m", p.y_m)
          .field("theta_rad", p.theta_rad)
          .field("linear_mps", p.linear_mps)
          .field("angular_radps", p.angular_radps)
          .field("danger", p.danger)
          .field("clearance_m", p.clearance_m)
          .end_object();
    }
    j.end_array();
  }
  j.end_object();
  out << '\n';
}

void write_csv_header(std::ostream& out) {
  out << "world,planner,sensor,seed,outcome,time_s,sim_time_s,path_length_m,min_clearance_m,"
         "smoothness,heading_change_sq_sum_rad2,barn_metric,optimal_time_s,trap_events,"
         "planner_trap_events,commands_missing,commands_invalid,wall_time_s,collision_cause,"
         "collision_mover,min_mover_clearance_m\n";
}

void write_csv_row(std::ostream& out, const EpisodeResult& r) {
  // Names are file stems and fixed labels: no commas or quotes to escape.
  out << r.world << ',' << r.planner << ',' << r.sensor << ',' << r.seed << ','
      << to_string(r.outcome) << ',' << fixed(r.time_s, 3) << ',' << fixed(r.sim_time_s, 3) << ','
      << fixed(r.path_length_m, 4) << ',' << fixed(r.min_clearance_m, 4) << ','
      << fixed(r.smoothness, 5) << ',' << fixed(r.heading_change_sq_sum_rad2, 5) << ','
      << fixed(r.barn_metric, 5) << ',' << fixed(r.optimal_time_s, 4) << ',' << r.trap_events << ','
      << r.planner_trap_events << ',' << r.commands_missing << ',' << r.commands_invalid << ','
      << fixed(r.wall_time_s, 4) << ',' << to_string(r.collision_cause) << ',' << r.collision_mover
      << ',' << (std::isnan(r.min_mover_clearance_m) ? "" : fixed(r.min_mover_clearance_m, 4))
      << '\n';
}

std::vector<ConfigSummary> summarize(std::span<const EpisodeResult> episodes) {
  std::vector<ConfigSummary> out;
  std::vector<std::size_t> reached;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  for (const EpisodeResult& r : episodes) {
    auto [it, inserted] = index.try_emplace({r.planner, r.sensor}, out.size());
    if (inserted) {
      out.push_back({});
      out.back().planner = r.planner;
      out.back().sensor = r.sensor;
      reached.push_back(0);
    }
    ConfigSummary& s = out[it->second];
    ++s.episodes;
    s.success_rate += r.outcome == Outcome::kReached ? 1.0 : 0.0;
    s.collision_rate += r.outcome == Outcome::kCollision ? 1.0 : 0.0;
    s.timeout_rate += r.outcome == Outcome::kTimeout ? 1.0 : 0.0;
    s.stuck_rate += r.outcome == Outcome::kStuck ? 1.0 : 0.0;
    s.hit_by_mover_rate += r.collision_cause == CollisionCause::kObstacle ? 1.0 : 0.0;
    s.mean_min_clearance_m += r.min_clearance_m;
    s.mean_trap_events += r.trap_events;
    s.mean_barn_metric += r.barn_metric;
    s.sim_time_s += r.sim_time_s;
    if (r.outcome == Outcome::kReached) {
      ++reached[it->second];
      s.mean_time_s += r.time_s;
      s.mean_path_length_m += r.path_length_m;
      s.mean_smoothness += r.smoothness;
      s.mean_heading_change_sq_sum_rad2 += r.heading_change_sq_sum_rad2;
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    ConfigSummary& s = out[i];
    const auto n = static_cast<double>(s.episodes);
    for (double* v :
         {&s.success_rate, &s.collision_rate, &s.timeout_rate, &s.stuck_rate, &s.hit_by_mover_rate,
          &s.mean_min_clearance_m, &s.mean_trap_events, &s.mean_barn_metric}) {
      *v /= n;
    }
    const auto m = static_cast<double>(reached[i]);
    for (double* v : {&s.mean_time_s, &s.mean_path_length_m, &s.mean_smoothness,
                      &s.mean_heading_change_sq_sum_rad2}) {
      *v = reached[i] == 0 ? std::numeric_limits<double>::quiet_NaN() : *v / m;
    }
  }
  return out;
}

std::string markdown_table(std::span<const ConfigSummary> summaries) {
  std::string t =
      "| planner | sensor | episodes | success | collision | timeout | stuck | time s | path m | "
      "smoothness rad²/s⁴ | Σ dθ² rad² | traps/episode | BARN metric | hit by mover |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const auto pct = [](double v) { return fixed(100.0 * v, 1) + " %"; };
  const auto num = [](double v, int d) {
    return std::isfinite(v) ? fixed(v, d) : std::string("–");
  };
  for (const ConfigSummary& s : summaries) {
    t += "| " + s.planner + " | " + s.sensor + " | " + std::to_string(s.episodes) + " | " +
         pct(s.success_rate) + " | " + pct(s.collision_rate) + " | " + pct(s.timeout_rate) + " | " +
         pct(s.stuck_rate) + " | " + num(s.mean_time_s, 1) + " | " + num(s.mean_path_length_m, 2) +
         " | " + num(s.mean_smoothness, 3) + " | " + num(s.mean_heading_change_sq_sum_rad2, 2) +
         " | " + num(s.mean_trap_events, 2) + " | " + num(s.mean_barn_metric, 3) + " | " +
         pct(s.hit_by_mover_rate) + " |\n";
  }
  return t;
}

void write_summary_json(std::ostream& out, std::span<const ConfigSummary> summaries,
                        std::span<const EpisodeResult> episodes) {
  JsonWriter j(out);
  j.begin_object().key("configurations").begin_array();
  for (const ConfigSummary& s : summaries) {
    j.begin_object()
        .field("planner", s.planner)
        .field("sensor", s.sensor)
        .field("episodes", static_cast<std::uint64_t>(s.episodes))
        .field("success_rate", s.success_rate)
        .field("collision_rate", s.collision_rate)
        .field("timeout_rate", s.timeout_rate)
        .field("stuck_rate", s.stuck_rate)
        .field("hit_by_mover_rate", s.hit_by_mover_rate)
        .field("mean_time_s", s.mean_time_s)
        .field("mean_path_length_m", s.mean_path_length_m)
        .field("mean_smoothness", s.mean_smoothness)
        .field("mean_heading_change_sq_sum_rad2", s.mean_heading_change_sq_sum_rad2)
        .field("mean_min_clearance_m", s.mean_min_clearance_m)
        .field("mean_trap_events", s.mean_trap_events)
        .field("mean_barn_metric", s.mean_barn_metric)
        .field("sim_time_s", s.sim_time_s)
        .end_object();
  }
  j.end_array().key("episodes").begin_array();
  for (const EpisodeResult& r : episodes) {
    j.begin_object();
    write_episode_fields(j, r);
    j.end_object();
  }
  j.end_array().end_object();
  out << '\n';
}

}  // namespace fuzzynav::sim
