#include <cmath>
#include <numbers>
#include <vector>

#include "core/params/yaml_loader.hpp"
#include "core/planner/obstacle_memory.hpp"
#include "core/planner/planner_factory.hpp"

namespace fuzzynav::core {

std::string_view to_string(PlannerKind k) noexcept {
  switch (k) {
    case PlannerKind::kFuzzy:
      return "fuzzy";
    case PlannerKind::kApf:
      return "apf";
    case PlannerKind::kVfh:
      return "vfh";
  }
  return "?";
}

std::string_view to_string(TrapMode m) noexcept {
  switch (m) {
    case TrapMode::kPaper:
      return "paper";
    case TrapMode::kEscape:
      return "escape";
    case TrapMode::kNavigator:
      return "navigator";
  }
  return "?";
}

namespace {

using params::ParamValues;

// One configuration key: its schema row and where its value goes. The default is the
// struct's own initial value, so the two cannot drift apart.
struct Field {
  params::ParamSpec spec;
  void (*apply)(PlannerConfig&, const ParamValues&, const std::string& key) = nullptr;
};

template <auto Group, auto Member>
void apply_real(PlannerConfig& c, const ParamValues& v, const std::string& key) {
  (c.*Group).*Member = v.real(key);
}
template <auto Group, auto Member>
void apply_integer(PlannerConfig& c, const ParamValues& v, const std::string& key) {
  (c.*Group).*Member = static_cast<int>(v.integer(key));
}
template <auto Group, auto Member>
void apply_text(PlannerConfig& c, const ParamValues& v, const std::string& key) {
  (c.*Group).*Member = v.text(key);
}

template <auto Group, auto Member>
Field real(const char* key, const char* unit, double min, double max, const char* doc) {
  const PlannerConfig d;
  return {params::real(key, unit, min, max, (d.*Group).*Member, doc), &apply_real<Group, Member>};
}
// A robot limit: its bounds are the planner's own (kRobotLimitBounds).
template <auto Member, auto Bound>
Field limit(const char* key, const char* unit, const char* doc) {
  const LimitRange& b = kRobotLimitBounds.*Bound;
  return real<&PlannerConfig::limits, Member>(key, unit, b.min, b.max, doc);
}
template <auto Group, auto Member>
Field integer(const char* key, int min, int max, const char* doc) {
  const PlannerConfig d;
  return {params::integer(key, "", min, max, (d.*Group).*Member, doc),
          &apply_integer<Group, Member>};
}
template <auto Group, auto Member>
Field path(const char* key, const char* doc) {
  const PlannerConfig d;
  return {params::path(key, (d.*Group).*Member, doc), &apply_text<Group, Member>};
}

using C = PlannerConfig;
constexpr double kPi = std::numbers::pi;

// Every key of planner.yaml except the three choices (kind, mode, robot.drive).
std::vector<Field> fields() {
  return {
      // Robot (bounds: kRobotLimitBounds, the same the planner checks at every step)
      limit<&RobotLimits::radius_m, &RobotLimitBounds::radius_m>(
          "robot.radius_m", "m", "disc radius; clearance = range - radius"),
      limit<&RobotLimits::max_linear_mps, &RobotLimitBounds::max_linear_mps>(
          "robot.max_linear_mps", "m/s", "forward speed limit"),
      limit<&RobotLimits::max_angular_radps, &RobotLimitBounds::max_angular_radps>(
          "robot.max_angular_radps", "rad/s", "turn rate limit"),
      limit<&RobotLimits::max_linear_accel_mps2, &RobotLimitBounds::max_linear_accel_mps2>(
          "robot.max_linear_accel_mps2", "m/s^2", "linear acceleration limit"),
      limit<&RobotLimits::max_angular_accel_radps2, &RobotLimitBounds::max_angular_accel_radps2>(
          "robot.max_angular_accel_radps2", "rad/s^2", "angular acceleration limit"),
      limit<&RobotLimits::wheelbase_m, &RobotLimitBounds::wheelbase_m>("robot.wheelbase_m", "m",
                                                                       "Ackermann wheelbase"),
      limit<&RobotLimits::max_steer_rad, &RobotLimitBounds::max_steer_rad>(
          "robot.max_steer_rad", "rad", "Ackermann steering-angle limit"),
      // Command mapping (all planners)
      real<&C::command, &CommandParams::turn_slowdown>(
          "command.turn_slowdown", "", 0.0, 1.0, "speed factor 1 - turn_slowdown * |steering|"),
      real<&C::command, &CommandParams::goal_slowdown_m>(
          "command.goal_slowdown_m", "m", 0.0, 20.0,
          "speed ramps down within this distance of the goal"),
      real<&C::command, &CommandParams::min_goal_speed_fraction>(
          "command.min_goal_speed_fraction", "", 0.0, 1.0,
          "floor of the goal slow-down ramp (fraction of max speed)"),
      real<&C::command, &CommandParams::heading_full_turn_rad>(
          "command.heading_full_turn_rad", "rad", 0.1, kPi,
          "heading error mapped to full steering (APF, VFH+, escape)"),
      real<&C::command, &CommandParams::first_step_dt_s>("command.first_step_dt_s", "s", 0.001, 0.5,
                                                         "time step assumed on the first step"),
      real<&C::command, &CommandParams::side_margin_m>(
          "command.side_margin_m", "m", 0.0, 2.0,
          "braking governor: half-width of the swept band beyond the radius"),
      real<&C::command, &CommandParams::beam_side_margin_m>(
          "command.beam_side_margin_m", "m", 0.0, 2.0,
          "braking governor: the same for a narrow beam's point (no cone)"),
      real<&C::command, &CommandParams::stop_margin_m>(
          "command.stop_margin_m", "m", 0.0, 2.0,
          "braking governor: stop this short of a point in the band"),
      // Fuzzy planner
      path<&C::fuzzy, &FuzzyParams::level1_rules>(
          "fuzzy.level1_rules", "rule base: distance, angle -> danger (per point)"),
      path<&C::fuzzy, &FuzzyParams::level2_rules>(
          "fuzzy.level2_rules", "rule base: danger, angle -> steering (per point)"),
      path<&C::fuzzy, &FuzzyParams::goal_level1_rules>(
          "fuzzy.goal_level1_rules", "rule base: barrier offset, position -> goal_danger"),
      path<&C::fuzzy, &FuzzyParams::goal_level2_rules>(
          "fuzzy.goal_level2_rules",
          "rule base: goal_danger, goal_angle -> goal_steering, attention"),
      real<&C::fuzzy, &FuzzyParams::danger_weight_exponent>(
          "fuzzy.danger_weight_exponent", "", 0.0, 16.0,
          "per-point steering is averaged with weight danger^exponent"),
      real<&C::fuzzy, &FuzzyParams::danger_speed_gain>(
          "fuzzy.danger_speed_gain", "", 0.0, 1.0, "speed factor 1 - gain * highest point danger"),
      real<&C::fuzzy, &FuzzyParams::barrier_margin_m>(
          "fuzzy.barrier_margin_m", "m", 0.0, 2.0,
          "lateral margin of the straight way to the goal"),
      // APF
      real<&C::apf, &ApfParams::attractive_gain>("apf.attractive_gain", "1/s", 0.0, 100.0, "k_att"),
      real<&C::apf, &ApfParams::attractive_saturation_m>(
          "apf.attractive_saturation_m", "m", 0.01, 100.0,
          "attraction is conic (constant magnitude) beyond this distance"),
      real<&C::apf, &ApfParams::repulsive_gain>("apf.repulsive_gain", "m^3/s", 0.0, 100.0, "eta"),
      real<&C::apf, &ApfParams::influence_distance_m>(
          "apf.influence_distance_m", "m", 0.01, 20.0,
          "rho0: clearance beyond which obstacles do not repel"),
      real<&C::apf, &ApfParams::min_clearance_m>("apf.min_clearance_m", "m", 1e-4, 1.0,
                                                 "clearance clamp that keeps the repulsion finite"),
      real<&C::apf, &ApfParams::slow_clearance_m>("apf.slow_clearance_m", "m", 0.01, 20.0,
                                                  "speed factor min(1, clearance ahead / this)"),
      // VFH+
      integer<&C::vfh, &VfhParams::sector_count>("vfh.sector_count", 8, 128,
                                                 "polar histogram sectors"),
      real<&C::vfh, &VfhParams::safety_distance_m>(
          "vfh.safety_distance_m", "m", 0.0, 2.0,
          "d_s added to the radius when enlarging obstacles"),
      real<&C::vfh, &VfhParams::window_m>("vfh.window_m", "m", 0.1, 50.0,
                                          "d_max of the active window"),
      real<&C::vfh, &VfhParams::threshold_low>("vfh.threshold_low", "", 0.0, 1e6,
                                               "binary histogram: below -> free"),
      real<&C::vfh, &VfhParams::threshold_high>("vfh.threshold_high", "", 0.0, 1e6,
                                                "binary histogram: above -> blocked"),
      integer<&C::vfh, &VfhParams::wide_valley_sectors>(
          "vfh.wide_valley_sectors", 1, 128,
          "s_max: valleys at least this wide offer two border candidates"),
      real<&C::vfh, &VfhParams::mu_target>("vfh.mu_target", "", 0.0, 1e3,
                                           "cost weight: target direction"),
      real<&C::vfh, &VfhParams::mu_heading>("vfh.mu_heading", "", 0.0, 1e3,
                                            "cost weight: current heading"),
      real<&C::vfh, &VfhParams::mu_previous>("vfh.mu_previous", "", 0.0, 1e3,
                                             "cost weight: previous direction"),
      real<&C::vfh, &VfhParams::speed_density>("vfh.speed_density", "", 1e-3, 1e6,
                                               "h_m: speed factor 1 - min(H, h_m) / h_m"),
      // Trap detection and escape (mode: escape)
      real<&C::trap, &TrapParams::stall_time_s>("trap.stall_time_s", "s", 0.5, 600.0,
                                                "no progress for this long => trapped"),
      real<&C::trap, &TrapParams::progress_m>("trap.progress_m", "m", 0.01, 10.0,
                                              "progress = goal distance drops by this much"),
      real<&C::trap, &TrapParams::spin_limit_rad>("trap.spin_limit_rad", "rad", 1.0, 1000.0,
                                                  "net rotation without progress => trapped"),
      real<&C::trap, &TrapParams::follow_clearance_m>("trap.follow_clearance_m", "m", 0.05, 5.0,
                                                      "clearance kept while following a boundary"),
      real<&C::trap, &TrapParams::escape_timeout_s>(
          "trap.escape_timeout_s", "s", 1.0, 3600.0,
          "after this long escaping, hand back to the planner (next trap: other side)"),
      real<&C::trap, &TrapParams::leave_margin_m>(
          "trap.leave_margin_m", "m", 0.0, 10.0,
          "leave the boundary once closer to the goal than at the trap by this"),
      real<&C::trap, &TrapParams::leave_lookahead_m>(
          "trap.leave_lookahead_m", "m", 0.1, 100.0,
          "... and the straight way to the goal is clear this far ahead"),
      real<&C::trap, &TrapParams::side_goal_angle_rad>(
          "trap.side_goal_angle_rad", "rad", 0.1, kPi,
          "side_goal escape: the goal's bearing turned by this towards the escape side"),
      // Navigator (mode: navigator): obstacle memory
      real<&C::navigator, &NavigatorParams::map_size_m>(
          "navigator.map_size_m", "m", 2.0, 25.6,
          "side of the rolling obstacle memory centred on the robot (at most 128 cells)"),
      real<&C::navigator, &NavigatorParams::resolution_m>("navigator.resolution_m", "m", 0.05, 0.5,
                                                          "cell side of the obstacle memory"),
      real<&C::navigator, &NavigatorParams::hit_log_odds>(
          "navigator.hit_log_odds", "", 0.05, 6.0,
          "log-odds added where a reading ends (a sonar cone: its whole arc)"),
      real<&C::navigator, &NavigatorParams::miss_log_odds>(
          "navigator.miss_log_odds", "", 0.05, 6.0,
          "log-odds taken where a reading passes (the inside of a cone, a beam's ray)"),
      real<&C::navigator, &NavigatorParams::occupied_log_odds>(
          "navigator.occupied_log_odds", "", 0.05, 6.0, "a cell at or above is an obstacle"),
      real<&C::navigator, &NavigatorParams::decay_time_s>(
          "navigator.decay_time_s", "s", 0.5, 3600.0,
          "an obstacle just seen stays one this long unseen, then fades (moving things go)"),
      real<&C::navigator, &NavigatorParams::clear_range_m>(
          "navigator.clear_range_m", "m", 0.1, 20.0,
          "free space is traced this far along a reading (max-range readings clear)"),
      real<&C::navigator, &NavigatorParams::mark_range_m>(
          "navigator.mark_range_m", "m", 0.1, 20.0, "returns farther than this are not marked"),
      integer<&C::navigator, &NavigatorParams::memory_sectors>(
          "navigator.memory_sectors", 0, 64,
          "points from memory for the obstacle unit: the nearest obstacle per sector (0: none)"),
      real<&C::navigator, &NavigatorParams::memory_range_m>(
          "navigator.memory_range_m", "m", 0.0, 5.0, "... within this distance of the robot"),
      // Navigator: subgoal search
      real<&C::navigator, &NavigatorParams::footprint_margin_m>(
          "navigator.footprint_margin_m", "m", 0.0, 0.5,
          "search: cells nearer than radius - this to an obstacle are lethal"),
      real<&C::navigator, &NavigatorParams::clearance_band_m>(
          "navigator.clearance_band_m", "m", 0.01, 5.0,
          "search: cells nearer than radius + this cost more (the way keeps to gap middles)"),
      real<&C::navigator, &NavigatorParams::clearance_weight>(
          "navigator.clearance_weight", "", 0.0, 100.0,
          "search: extra cost per metre at zero extra clearance"),
      real<&C::navigator, &NavigatorParams::visit_weight>(
          "navigator.visit_weight", "", 0.0, 10.0,
          "search: extra cost per metre per control step already spent in a cell (anti-loop)"),
      integer<&C::navigator, &NavigatorParams::expansions_per_step>(
          "navigator.expansions_per_step", 10, 16384,
          "search: cells expanded per step at most (a search may span steps)"),
      real<&C::navigator, &NavigatorParams::replan_period_s>(
          "navigator.replan_period_s", "s", 0.05, 60.0,
          "a new search this often, and at once when the way ahead is blocked"),
      real<&C::navigator, &NavigatorParams::switch_hysteresis>(
          "navigator.switch_hysteresis", "", 0.0, 0.9,
          "a new way replaces the current one only when cheaper by this fraction"),
      real<&C::navigator, &NavigatorParams::subgoal_lookahead_m>(
          "navigator.subgoal_lookahead_m", "m", 0.2, 10.0,
          "the subgoal: this far along the way, backed off into line of sight"),
      real<&C::navigator, &NavigatorParams::blocked_check_m>(
          "navigator.blocked_check_m", "m", 0.0, 10.0,
          "the way this far ahead is checked against the memory every step"),
      real<&C::navigator, &NavigatorParams::speed_clearance_m>(
          "navigator.speed_clearance_m", "m", 0.01, 5.0,
          "speed: full with this much clearance beyond the radius along the way to the subgoal"),
      real<&C::navigator, &NavigatorParams::side_margin_m>(
          "navigator.side_margin_m", "m", 0.0, 2.0,
          "braking governor's side margin in this mode (command.side_margin_m in the others)"),
      real<&C::navigator, &NavigatorParams::beam_side_margin_m>(
          "navigator.beam_side_margin_m", "m", 0.0, 2.0,
          "... for narrow beams in this mode (command.beam_side_margin_m in the others)"),
      real<&C::navigator, &NavigatorParams::memory_side_margin_m>(
          "navigator.memory_side_margin_m", "m", 0.0, 2.0,
          "... for memory points fused from sonar cones"),
      real<&C::navigator, &NavigatorParams::blocked_turn_to_way_s>(
          "navigator.blocked_turn_to_way_s", "s", 0.0, 60.0,
          "way ahead blocked by the governor: turn towards the subgoal this long, then away"),
      real<&C::navigator, &NavigatorParams::blocked_aligned_rad>(
          "navigator.blocked_aligned_rad", "rad", 0.0, 3.1416,
          "... unless the subgoal's bearing is already within this"),
      real<&C::navigator, &NavigatorParams::blocked_turn_steering>(
          "navigator.blocked_turn_steering", "", 0.0, 1.0,
          "... at this normalised steering at least"),
      real<&C::navigator, &NavigatorParams::moving_horizon_s>(
          "navigator.moving_horizon_s", "s", 0.0, 10.0,
          "moving obstacles are predicted this far ahead (0: not followed)"),
      integer<&C::navigator, &NavigatorParams::moving_predicted_steps>(
          "navigator.moving_predicted_steps", 0, 10,
          "... as points at this many moments for the fuzzy obstacle unit"),
      real<&C::navigator, &NavigatorParams::moving_min_speed_mps>(
          "navigator.moving_min_speed_mps", "m/s", 0.05, 5.0, "slower objects are still"),
      real<&C::navigator, &NavigatorParams::moving_margin_m>(
          "navigator.moving_margin_m", "m", 0.0, 2.0,
          "the command keeps the disc this much clear of a moving object over the horizon"),
      real<&C::navigator, &NavigatorParams::moving_reverse_fraction>(
          "navigator.moving_reverse_fraction", "", 0.0, 1.0,
          "... and may back away at up to this fraction of the top speed (0: never)"),
  };
}

const std::vector<Field>& field_table() {
  static const std::vector<Field> table = fields();
  return table;
}

params::Schema build_schema() {
  params::Schema s;
  s.add(params::choice("kind", {"fuzzy", "apf", "vfh"}, "fuzzy",
                       "planner: the paper's fuzzy planner, Khatib's APF or VFH+"));
  s.add(params::choice("mode", {"paper", "escape", "navigator"}, "paper",
                       "paper: as published; escape: trap detection and escape (trap.behaviour); "
                       "navigator: obstacle memory and a searched subgoal (navigator.*)"));
  s.add(params::choice("trap.behaviour", {"side_goal", "boundary"}, "side_goal",
                       "escape: the planner towards a goal turned to the escape side, or "
                       "boundary following"));
  s.add(
      params::choice("robot.drive", {"differential", "ackermann"}, "differential", "drive model"));
  for (const Field& f : field_table()) s.add(f.spec);
  return s;
}

}  // namespace

const params::Schema& planner_schema() {
  static const params::Schema schema = build_schema();
  return schema;
}

PlannerConfig parse_planner_config(const YAML::Node& node, const std::string& file,
                                   const std::string& base_dir) {
  const params::ParamValues v = params::load_params(planner_schema(), node, file, base_dir);
  PlannerConfig c;
  c.source_file = file;
  const std::string& kind = v.text("kind");
  c.kind =
      kind == "apf" ? PlannerKind::kApf : (kind == "vfh" ? PlannerKind::kVfh : PlannerKind::kFuzzy);
  const std::string& mode = v.text("mode");
  c.mode = mode == "paper" ? TrapMode::kPaper
                           : (mode == "escape" ? TrapMode::kEscape : TrapMode::kNavigator);
  c.trap.behaviour = v.text("trap.behaviour") == "boundary" ? EscapeBehaviour::kBoundary
                                                            : EscapeBehaviour::kSideGoal;
  c.limits.drive =
      v.text("robot.drive") == "ackermann" ? DriveType::kAckermann : DriveType::kDifferential;
  for (const Field& f : field_table()) f.apply(c, v, f.spec.key);

  const VfhParams& h = c.vfh;
  if (h.threshold_low > h.threshold_high) {
    v.fail("vfh.threshold_low", "must not exceed vfh.threshold_high");
  }
  if (h.wide_valley_sectors > h.sector_count) {
    v.fail("vfh.wide_valley_sectors", "must not exceed vfh.sector_count");
  }
  const NavigatorParams& n = c.navigator;
  if (n.map_size_m / n.resolution_m > kMaxMapSide + 1e-9) {
    v.fail("navigator.map_size_m",
           "more than " + std::to_string(kMaxMapSide) + " cells of navigator.resolution_m");
  }
  return c;
}

PlannerConfig load_planner_config(const std::string& yaml_path) {
  return parse_planner_config(params::load_yaml_file(yaml_path), yaml_path,
                              params::parent_dir(yaml_path));
}

}  // namespace fuzzynav::core
