#pragma once
// Text reports of episodes: the one-line summary, episode JSON, CSV rows, per-configuration
// summaries as a Markdown table and as summary.json.
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "sim_client/episode/episode.hpp"

namespace fuzzynav::sim {

// "world_001 fuzzy/escape ring16 seed 1: reached in 23.4 s, path 11.9 m, ..."
std::string summary_line(const EpisodeResult& r);

// One JSON object (the fields of DESIGN.md and more); with_path adds the sampled path.
void write_episode_json(std::ostream& out, const EpisodeResult& r, bool with_path);

void write_csv_header(std::ostream& out);
void write_csv_row(std::ostream& out, const EpisodeResult& r);

// Rates over all episodes of one planner configuration and sensor layout; time, path length
// and both smoothness figures are means over the reached episodes only (a collision after
// 2 s is not a fast run); BARN metric, clearance and trap events are means over all.
struct ConfigSummary {
  std::string planner;
  std::string sensor;
  std::size_t episodes = 0;
  double success_rate = 0.0;
  double collision_rate = 0.0;
  double timeout_rate = 0.0;
  double stuck_rate = 0.0;
  // Collisions a moving obstacle caused by driving into the stopped robot (a part of
  // collision_rate; the rest, collision_rate - hit_by_mover_rate, the robot caused).
  double hit_by_mover_rate = 0.0;
  double mean_time_s = 0.0;
  double mean_path_length_m = 0.0;
  double mean_smoothness = 0.0;
  double mean_heading_change_sq_sum_rad2 = 0.0;
  double mean_min_clearance_m = 0.0;
  double mean_trap_events = 0.0;
  double mean_barn_metric = 0.0;
  double sim_time_s = 0.0;  // total simulated time
};

// Groups by (planner, sensor) in order of first appearance.
std::vector<ConfigSummary> summarize(std::span<const EpisodeResult> episodes);

std::string markdown_table(std::span<const ConfigSummary> summaries);

// {"configurations": [...], "episodes": [...]} (episodes without paths).
void write_summary_json(std::ostream& out, std::span<const ConfigSummary> summaries,
                        std::span<const EpisodeResult> episodes);

}  // namespace fuzzynav::sim
