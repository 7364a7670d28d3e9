#pragma once
// mode: navigator — the paper's fuzzy units as the control law, fed from a memory of what was
// sensed instead of the current scan alone:
//   1. every scan is fused into the obstacle memory (obstacle_memory.hpp);
//   2. the obstacle unit gets, beside the scan's points, the nearest remembered obstacle of
//      each sector around the robot (navigator.memory_sectors, within memory_range_m): the
//      points on the C-obstacle boundary that the robot saw a moment ago;
//   3. a bounded A* over the memory (subgoal_search.hpp) finds the way to the goal (a step
//      either takes the search's snapshot or expands at most expansions_per_step cells); the goal
//      unit seeks a subgoal on it (subgoal_lookahead_m along the way, in line of sight). A new
//      search runs every replan_period_s, and at once when remembered obstacles block the way
//      ahead; a new way replaces the old only when it is cheaper by switch_hysteresis (or the
//      old one is blocked), so the robot does not flip between two ways round;
//   4. moving obstacles (moving_obstacles.hpp): returns in space the memory holds free are
//      followed as objects; a moving one is not marked in the memory, adds predicted points
//      (where it will be) for the obstacle unit, and the step's command is changed to the
//      nearest one that lets it pass (LocalPlanner, MovingObstacles::avoid());
//   5. when the search proves there is no way (every reachable cell expanded), the step says
//      so with status no_path instead of wandering: a differential robot first looks around
//      once (turns in place a full turn, which re-senses the arcs that may have closed a gap),
//      then stops; searches go on every replan period, and the memory fades, so a door that
//      opens or a wrongly marked arc is found again by a later search.
// The state is NavigationState (one per robot, 0.55 MB), made with the planner's state in
// mode navigator (LocalPlanner::make_state()) and owned by it (LocalState::navigation); the
// step allocates nothing and is deterministic.
#include <array>
#include <cstdint>

#include "core/planner/moving_obstacles.hpp"
#include "core/planner/obstacle_memory.hpp"
#include "core/planner/perception.hpp"
#include "core/planner/planner_config.hpp"
#include "core/planner/subgoal_search.hpp"

namespace fuzzynav::core {

struct NavigationState {
  static constexpr std::size_t kMaxWay = SubgoalSearch::kMaxPath;

  ObstacleMemory memory;
  SubgoalSearch search;
  MovingObstacles movers;                           // moving obstacles followed
  std::array<std::uint8_t, kMaxReadings> moving{};  // this scan: reading k is of a moving one
  std::array<geometry::Vec2, kMaxWay> way{};        // the way followed (world), from its start
  std::size_t way_length = 0;
  std::size_t way_progress = 0;  // index of the way point nearest the robot
  bool searching = false;
  bool no_path = false;
  std::int64_t no_path_since_ns = 0;
  bool initialised = false;
  std::int64_t last_search_ns = 0;
  Goal goal;  // the goal the memory and way belong to
  geometry::Vec2 subgoal_m{0.0, 0.0};
  std::uint32_t searches = 0;
  std::uint32_t way_switches = 0;

  // Forget everything (a new goal beyond the old one's tolerance, another robot): no allocation.
  void reset() noexcept;
};

// What the navigator hands to the step.
struct NavigationResult {
  bool no_path = false;                // the search proved there is no way: look around, then stop
  bool look_around = false;            // ... still turning in place (the first full turn)
  bool have_subgoal = false;           // false: seek the goal itself (no way yet)
  geometry::Vec2 subgoal_m{0.0, 0.0};  // world frame
  double way_clearance_m = 1e300;      // least clearance along the way to the subgoal (speed rule)
};

// The moving-obstacle parameters of mode navigator (navigator.moving_*).
MovingParams moving_params(const NavigatorParams& params) noexcept;

// Fuses the scan, appends memory points to `perception` (as many as fit), advances the search
// by its budget and picks the subgoal. `dt_s`: time since the previous step.
NavigationResult navigate(const NavigatorParams& params, const PlannerInput& input,
                          Perception& perception, NavigationState& nav, std::int64_t now_ns,
                          double dt_s) noexcept;

}  // namespace fuzzynav::core
