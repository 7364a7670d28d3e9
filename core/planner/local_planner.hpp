#pragma once
// The step() shared by the three planners: input checks and safe stops, perception, the
// planner-specific decision (plan()), trap detection and escape (mode: escape), the navigator
// (mode: navigator) and the command mapping. Subclasses only decide where to go, and keep
// what they need between steps in their own state type derived from LocalState
// (make_local_state()).
#include <memory>

#include "core/planner/command_mapping.hpp"
#include "core/planner/local_state.hpp"
#include "core/planner/perception.hpp"
#include "core/planner/planner.hpp"
#include "core/planner/planner_config.hpp"

namespace fuzzynav::core {

struct PlanResult {
  MotionRequest request;
  PlannerMode mode = PlannerMode::kGoalSeeking;
  bool fired = true;  // false: the rule bases produced nothing (fuzzy only)
};

class LocalPlanner : public Planner {
 public:
  explicit LocalPlanner(const PlannerConfig& config) : config_(config) {}

  // The planner's own state (make_local_state()); in mode navigator with the NavigationState
  // it owns.
  std::unique_ptr<PlannerState> make_state() const final;
  PlannerOutput step(const PlannerInput& input, PlannerState& state,
                     std::int64_t now_ns) const noexcept final;
  void new_goal(PlannerState& state, const Goal& goal, std::int64_t now_ns) const noexcept final;
  void stopped(PlannerState& state) const noexcept final;
  void reset(PlannerState& state) const noexcept final;
  std::size_t occupied_cells(const PlannerState& state, std::span<MapCell> out,
                             float& resolution_m) const noexcept final;

  const PlannerConfig& config() const noexcept { return config_; }

 protected:
  // A fresh state of the planner's own type; LocalState itself by default (APF). Allocates.
  virtual std::unique_ptr<LocalState> make_local_state() const;
  // Restores the planner's own part of a state it made to that of a fresh one (reset()).
  virtual void reset_local(LocalState& /*state*/) const noexcept {}
  // Decides the motion and fills the diagnostics it owns (point_danger, goal_danger,
  // goal_attention, max_danger). `state` is one that make_local_state() made. Real-time safe.
  virtual PlanResult plan(const Perception& perception, const PlannerInput& input,
                          LocalState& state, Diagnostics& diag) const noexcept = 0;

 private:
  // The escape's motion (trap.behaviour); may turn perception's goal (side_goal).
  MotionRequest escape_request(Perception& perception, const PlannerInput& input,
                               LocalState& state) const noexcept;

  PlannerConfig config_;
};

}  // namespace fuzzynav::core
