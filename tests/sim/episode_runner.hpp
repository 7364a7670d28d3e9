#pragma once
// Shared by the episode tests: a planner that never moves, a noisy ring of 8 sonars all
// round, and one in-process episode of a world under a planner.
#include <memory>
#include <numbers>
#include <string>

#include "core/planner/planner.hpp"
#include "sim_client/episode/episode.hpp"

namespace fuzzynav::sim::testing {

// Always commands a stop.
class StopPlanner final : public core::Planner {
 public:
  struct State final : core::PlannerState {
    explicit State(const StopPlanner& maker) : core::PlannerState(maker) {}
  };
  std::unique_ptr<core::PlannerState> make_state() const override {
    return std::make_unique<State>(*this);
  }
  core::PlannerOutput step(const core::PlannerInput&, core::PlannerState&,
                           std::int64_t) const noexcept override {
    return {};  // always stop
  }
  void new_goal(core::PlannerState&, const core::Goal&, std::int64_t) const noexcept override {}
  void stopped(core::PlannerState&) const noexcept override {}
  void reset(core::PlannerState&) const noexcept override {}
  std::string_view name() const noexcept override { return "stop"; }
};

inline SensorLayout noisy_ring8() {
  SensorLayout l = make_beam_ring("ring8", 8, 2.0 * std::numbers::pi);
  l.cone_width_rad = 0.5;
  l.noise = {0.02, 0.01, 0.05};
  return l;
}

inline EpisodeResult run_in_process(const World& world, const core::Planner& planner,
                                    std::uint64_t seed) {
  const ObstacleMap map(world);
  const SensorLayout layout = noisy_ring8();
  const auto link = make_inproc_link(planner);
  EpisodeSpec spec;
  spec.world = &world;
  spec.map = &map;
  spec.sensor = &layout;
  spec.planner_label = std::string(planner.name());
  spec.seed = seed;
  return run_episode(spec, *link);
}

}  // namespace fuzzynav::sim::testing
