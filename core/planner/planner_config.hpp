#pragma once
// Configuration of every planner, as loaded from config/planner.yaml (see planner_schema()).
// Plain values: the simulator and the daemon may override fields (kind, mode, robot radius)
// after loading and before make_planner().
#include <string>

#include "core/planner/planner.hpp"

namespace fuzzynav::core {

enum class PlannerKind : std::uint8_t { kFuzzy, kApf, kVfh };
// paper: the method as published (no trap handling); escape: trap detection + escape;
// navigator: obstacle memory, memory points for the obstacle unit and a searched subgoal for
// the goal unit (see navigator.hpp).
enum class TrapMode : std::uint8_t { kPaper, kEscape, kNavigator };
// How the escape drives: the planner itself towards a goal turned away to the escape side
// (side_goal), or Bug-like boundary following (boundary).
enum class EscapeBehaviour : std::uint8_t { kSideGoal, kBoundary };

std::string_view to_string(PlannerKind k) noexcept;
std::string_view to_string(TrapMode m) noexcept;

// Shared by all planners: (steering tau, speed fraction) -> (v, omega) under the limits.
struct CommandParams {
  double turn_slowdown = 0.7;            // speed factor 1 - turn_slowdown * |tau|
  double goal_slowdown_m = 1.0;          // speed ramps down linearly within this of the goal
  double min_goal_speed_fraction = 0.2;  // floor of that ramp, so the goal is still reached
  double heading_full_turn_rad = 1.2;    // heading error that maps to |tau| = 1 (APF, VFH+, escape)
  double first_step_dt_s = 0.1;          // dt assumed on the first step (no previous stamp)
  // Braking governor: speed is capped so the robot can stop (at its linear acceleration
  // limit) before touching any point in the band its disc sweeps straight ahead.
  double side_margin_m = 0.05;  // the swept band is radius + this wide on each side
  // ... for a narrow beam's point (no cone: its bearing is exact), and for the navigator's
  // memory points when the scan has no cones either (the memory was fused from beams).
  double beam_side_margin_m = 0.05;
  // ... for the navigator's memory points when the scan has cones (set from the navigator's
  // own key; no other mode has memory points).
  double memory_side_margin_m = 0.05;
  double stop_margin_m = 0.03;  // stop this short of the point
};

struct FuzzyParams {
  // Rule bases (FLL); relative paths are resolved against the YAML file's folder.
  std::string level1_rules = "rules/obstacle_level1.fll";   // distance, angle -> danger
  std::string level2_rules = "rules/obstacle_level2.fll";   // danger, angle -> steering
  std::string goal_level1_rules = "rules/goal_level1.fll";  // offset, position -> goal_danger
  std::string goal_level2_rules = "rules/goal_level2.fll";  // -> goal_steering, attention
  double danger_weight_exponent = 4.0;  // per-point steering weight = danger^exponent
  double danger_speed_gain = 0.5;       // speed factor 1 - gain * max danger
  double barrier_margin_m = 0.1;        // extra lateral clearance for the goal's straight way
};

struct ApfParams {
  double attractive_gain = 1.0;          // k_att [1/s]: F_att = k_att * (goal - x), saturated
  double attractive_saturation_m = 2.0;  // beyond this the attraction has constant magnitude
  double repulsive_gain = 0.5;           // eta [m^3/s]: F_rep = eta (1/rho - 1/rho0) / rho^2
  double influence_distance_m = 1.0;     // rho0: obstacles farther (in clearance) do not repel
  double min_clearance_m = 0.02;         // rho is clamped below to keep the force finite
  double slow_clearance_m = 0.6;         // speed factor min(1, clearance ahead / this)
};

struct VfhParams {
  int sector_count = 72;            // histogram sectors over 360 deg (at most 128)
  double safety_distance_m = 0.02;  // d_s added to the robot radius for enlargement
  double window_m = 2.0;            // d_max: points beyond do not enter the histogram
  double threshold_low = 0.64;      // binary histogram hysteresis: below -> free
  double threshold_high = 0.75;     //                              above -> blocked
  int wide_valley_sectors = 16;     // s_max: a valley at least this wide is "wide"
  double mu_target = 5.0;           // cost weights; mu_target > mu_heading + mu_previous
  double mu_heading = 2.0;
  double mu_previous = 2.0;
  double speed_density = 2.0;  // h_m: speed factor 1 - min(H(chosen), h_m) / h_m
};

struct TrapParams {
  double stall_time_s = 15.0;        // no progress for this long => trapped
  double progress_m = 0.3;           // progress means the goal distance drops by this
  double spin_limit_rad = 12.6;      // net rotation without progress => trapped (loop/oscillation)
  double follow_clearance_m = 0.35;  // boundary following keeps this clearance
  double escape_timeout_s = 15.0;    // hand back to the planner after this long escaping
  double leave_margin_m = 0.2;       // leave when closer to the goal than at the trap by this
  double leave_lookahead_m = 1.5;    // ... and the way to the goal is clear this far ahead
  EscapeBehaviour behaviour = EscapeBehaviour::kSideGoal;
  double side_goal_angle_rad = 2.2;  // side_goal: the goal's bearing turned by this
};

// mode: navigator (obstacle_memory.hpp, subgoal_search.hpp, navigator.hpp).
struct NavigatorParams {
  // Obstacle memory: a rolling log-odds grid centred on the robot.
  double map_size_m = 8.0;         // side of the window
  double resolution_m = 0.1;       // cell side
  double hit_log_odds = 0.85;      // added where a reading ends (sonar: its arc)
  double miss_log_odds = 0.4;      // taken where a reading passes (the inside of a cone)
  double occupied_log_odds = 1.0;  // a cell at or above is an obstacle
  double decay_time_s = 30.0;      // an obstacle just seen stays one this long unseen
  double clear_range_m = 3.0;      // free space is traced this far along a reading
  double mark_range_m = 4.0;       // returns farther than this are not marked
  // Points from memory for the fuzzy obstacle unit: the nearest occupied cell per sector.
  int memory_sectors = 32;
  double memory_range_m = 1.5;
  // Subgoal search (A* over the window, unknown counted as free).
  double footprint_margin_m = 0.05;  // cells closer than radius - this to an obstacle: lethal
  double clearance_band_m = 0.4;     // cells closer than radius + this cost more
  double clearance_weight = 4.0;     // extra cost per metre at zero extra clearance
  double visit_weight = 2.0;         // extra cost per metre per step driven in a cell
  int expansions_per_step = 1500;    // bounded work per step; a search may span steps
  double replan_period_s = 0.5;      // a new search this often (and when the way is blocked)
  double switch_hysteresis = 0.15;   // a new way must be this much cheaper to replace the old
  double subgoal_lookahead_m = 1.5;  // the subgoal: this far along the way, in line of sight
  double blocked_check_m = 2.0;      // the way ahead is checked against memory every step
  double speed_clearance_m = 0.6;    // full speed with this much extra clearance along the way
  // Braking governor's side margin in this mode (command.side_margin_m otherwise): the way
  // already keeps to the middle of gaps, so the governor need not refuse a gap the search
  // found passable.
  double side_margin_m = 0.035;
  double beam_side_margin_m = 0.02;  // ... for narrow beams (command.beam_side_margin_m otherwise)
  // ... for memory points fused from sonar cones: a cell is placed better than one cone's arc
  // (several cones and viewpoints agree on it).
  double memory_side_margin_m = 0.02;
  // When the governor blocks the way ahead, the robot turns in place towards the subgoal first
  // (for up to blocked_turn_to_way_s, unless already within blocked_aligned_rad of it): a gap
  // is entered straight; only then does it turn away, as in the other modes.
  double blocked_turn_to_way_s = 2.0;
  double blocked_aligned_rad = 0.4;
  // ... at this normalised steering at least (the fuzzy rule's own when it turns harder).
  double blocked_turn_steering = 0.6;
  // Moving obstacles (moving_obstacles.hpp): returns in space seen free are followed as
  // objects; a moving one is not marked in the memory, also stands where it will be within
  // moving_horizon_s for the fuzzy obstacle unit (at moving_predicted_steps moments), and the
  // command is changed so that the disc keeps moving_margin_m from it over that horizon.
  // 0 s turns it off.
  double moving_horizon_s = 2.0;
  int moving_predicted_steps = 2;
  double moving_min_speed_mps = 0.15;
  double moving_margin_m = 0.15;
  // A differential robot may also back away from a moving object when no forward command
  // nor a stop keeps clear of it: at this fraction of max_linear_mps at most (0: never).
  double moving_reverse_fraction = 1.0;
};

// BARN's Clearpath Jackal: circumscribed radius of its collision model, moderate limits.
inline RobotLimits jackal_limits() noexcept {
  RobotLimits r;
  r.radius_m = 0.309;
  r.max_linear_mps = 0.8;
  r.max_angular_radps = 2.0;
  r.max_linear_accel_mps2 = 1.5;
  r.max_angular_accel_radps2 = 4.0;
  return r;
}

struct PlannerConfig {
  PlannerKind kind = PlannerKind::kFuzzy;
  TrapMode mode = TrapMode::kPaper;
  RobotLimits limits = jackal_limits();
  CommandParams command;
  FuzzyParams fuzzy;
  ApfParams apf;
  VfhParams vfh;
  TrapParams trap;
  NavigatorParams navigator;
  std::string source_file;  // the YAML it came from ("" for built-in defaults)
};

}  // namespace fuzzynav::core
