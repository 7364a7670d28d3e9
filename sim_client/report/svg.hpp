#pragma once
// SVG pictures: one episode over its world, and an overview chart of a bench.
#include <ostream>
#include <span>

#include "sim_client/episode/episode.hpp"
#include "sim_client/report/episode_report.hpp"
#include "sim_client/world/world.hpp"

namespace fuzzynav::sim {

enum class PathColour : std::uint8_t { kSpeed, kDanger };

// The world (obstacles, reference path), the robot's path coloured by speed (relative to
// max_linear_mps) or by the planner's dangerousness, the start pose, the goal with its
// tolerance, and any collision or trap point.
void write_episode_svg(std::ostream& out, const World& world, const EpisodeResult& r,
                       PathColour colour, double max_linear_mps);

// Stacked outcome bars per configuration with its BARN metric and smoothness.
void write_overview_svg(std::ostream& out, std::span<const ConfigSummary> summaries);

}  // namespace fuzzynav::sim
