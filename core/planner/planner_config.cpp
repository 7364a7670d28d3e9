#include <cmath>
#include <numbers>

#include "core/params/yaml_loader.hpp"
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
  }
  return "?";
}

namespace {

params::Schema build_schema() {
  using namespace params;
  constexpr double kPi = std::numbers::pi;
  const PlannerConfig d;  // the defaults live in the structs; the schema repeats them once
  Schema s;
  s.add(choice("kind", {"fuzzy", "apf", "vfh"}, "fuzzy",
               "planner: the paper's fuzzy planner, Khatib's APF or VFH+"));
  s.add(choice("mode", {"paper", "escape"}, "paper",
               "paper: as published; escape: trap detection and boundary-following escape"));
  // Robot
  s.add(real("robot.radius_m", "m", 0.01, 5.0, 0.309, "disc radius; clearance = range - radius"));
  s.add(real("robot.max_linear_mps", "m/s", 0.01, 5.0, 0.8, "forward speed limit"));
  s.add(real("robot.max_angular_radps", "rad/s", 0.05, 10.0, 2.0, "turn rate limit"));
  s.add(real("robot.max_linear_accel_mps2", "m/s^2", 0.05, 20.0, 1.5, "linear acceleration limit"));
  s.add(real("robot.max_angular_accel_radps2", "rad/s^2", 0.1, 50.0, 4.0,
             "angular acceleration limit"));
  s.add(choice("robot.drive", {"differential", "ackermann"}, "differential", "drive model"));
  s.add(real("robot.wheelbase_m", "m", 0.05, 5.0, d.limits.wheelbase_m, "Ackermann wheelbase"));
  s.add(real("robot.max_steer_rad", "rad", 0.05, 1.5, d.limits.max_steer_rad,
             "Ackermann steering-angle limit"));
  // Command mapping
  s.add(real("command.turn_slowdown", "", 0.0, 1.0, d.command.turn_slowdown,
             "speed factor 1 - turn_slowdown * |steering|"));
  s.add(real("command.goal_slowdown_m", "m", 0.0, 20.0, d.command.goal_slowdown_m,
             "speed ramps down within this distance of the goal"));
  s.add(real("command.min_goal_speed_fraction", "", 0.0, 1.0, d.command.min_goal_speed_fraction,
             "floor of the goal slow-down ramp (fraction of max speed)"));
  s.add(real("command.heading_full_turn_rad", "rad", 0.1, kPi, d.command.heading_full_turn_rad,
             "heading error mapped to full steering (APF, VFH+, escape)"));
  s.add(real("command.first_step_dt_s", "s", 0.001, 0.5, d.command.first_step_dt_s,
             "time step assumed on the first step"));
  s.add(real("command.side_margin_m", "m", 0.0, 2.0, d.command.side_margin_m,
             "braking governor: half-width of the swept band beyond the radius"));
  s.add(real("command.stop_margin_m", "m", 0.0, 2.0, d.command.stop_margin_m,
             "braking governor: stop this short of a point in the band"));
  // Fuzzy planner
  s.add(path("fuzzy.level1_rules", "rules/obstacle_level1.fll",
             "rule base: distance, angle -> danger (per point)"));
  s.add(path("fuzzy.level2_rules", "rules/obstacle_level2.fll",
             "rule base: danger, angle -> steering (per point)"));
  s.add(path("fuzzy.goal_level1_rules", "rules/goal_level1.fll",
             "rule base: barrier offset, position -> goal_danger"));
  s.add(path("fuzzy.goal_level2_rules", "rules/goal_level2.fll",
             "rule base: goal_danger, goal_angle -> goal_steering, attention"));
  s.add(real("fuzzy.danger_weight_exponent", "", 0.0, 8.0, d.fuzzy.danger_weight_exponent,
             "per-point steering is averaged with weight danger^exponent"));
  s.add(real("fuzzy.danger_speed_gain", "", 0.0, 1.0, d.fuzzy.danger_speed_gain,
             "speed factor 1 - gain * highest point danger"));
  s.add(real("fuzzy.barrier_margin_m", "m", 0.0, 2.0, d.fuzzy.barrier_margin_m,
             "lateral margin of the straight way to the goal"));
  // APF
  s.add(real("apf.attractive_gain", "1/s", 0.0, 100.0, d.apf.attractive_gain, "k_att"));
  s.add(real("apf.attractive_saturation_m", "m", 0.01, 100.0, d.apf.attractive_saturation_m,
             "attraction is conic (constant magnitude) beyond this distance"));
  s.add(real("apf.repulsive_gain", "m^3/s", 0.0, 100.0, d.apf.repulsive_gain, "eta"));
  s.add(real("apf.influence_distance_m", "m", 0.01, 20.0, d.apf.influence_distance_m,
             "rho0: clearance beyond which obstacles do not repel"));
  s.add(real("apf.min_clearance_m", "m", 1e-4, 1.0, d.apf.min_clearance_m,
             "clearance clamp that keeps the repulsion finite"));
  s.add(real("apf.slow_clearance_m", "m", 0.01, 20.0, d.apf.slow_clearance_m,
             "speed factor min(1, clearance ahead / this)"));
  // VFH+
  s.add(integer("vfh.sector_count", "", 8, 128, d.vfh.sector_count, "polar histogram sectors"));
  s.add(real("vfh.safety_distance_m", "m", 0.0, 2.0, d.vfh.safety_distance_m,
             "d_s added to the radius when enlarging obstacles"));
  s.add(real("vfh.window_m", "m", 0.1, 50.0, d.vfh.window_m, "d_max of the active window"));
  s.add(real("vfh.threshold_low", "", 0.0, 1e6, d.vfh.threshold_low,
             "binary histogram: below -> free"));
  s.add(real("vfh.threshold_high", "", 0.0, 1e6, d.vfh.threshold_high,
             "binary histogram: above -> blocked"));
  s.add(integer("vfh.wide_valley_sectors", "", 1, 128, d.vfh.wide_valley_sectors,
                "s_max: valleys at least this wide offer two border candidates"));
  s.add(real("vfh.mu_target", "", 0.0, 1e3, d.vfh.mu_target, "cost weight: target direction"));
  s.add(real("vfh.mu_heading", "", 0.0, 1e3, d.vfh.mu_heading, "cost weight: current heading"));
  s.add(
      real("vfh.mu_previous", "", 0.0, 1e3, d.vfh.mu_previous, "cost weight: previous direction"));
  s.add(real("vfh.speed_density", "", 1e-3, 1e6, d.vfh.speed_density,
             "h_m: speed factor 1 - min(H, h_m) / h_m"));
  // Trap detection and escape (mode: escape)
  s.add(real("trap.stall_time_s", "s", 0.5, 600.0, d.trap.stall_time_s,
             "no progress for this long => trapped"));
  s.add(real("trap.progress_m", "m", 0.01, 10.0, d.trap.progress_m,
             "progress = goal distance drops by this much"));
  s.add(real("trap.spin_limit_rad", "rad", 1.0, 1000.0, d.trap.spin_limit_rad,
             "net rotation without progress => trapped"));
  s.add(real("trap.follow_clearance_m", "m", 0.05, 5.0, d.trap.follow_clearance_m,
             "clearance kept while following a boundary"));
  s.add(real("trap.escape_timeout_s", "s", 1.0, 3600.0, d.trap.escape_timeout_s,
             "after this long on one side, follow the other"));
  s.add(real("trap.leave_margin_m", "m", 0.0, 10.0, d.trap.leave_margin_m,
             "leave the boundary once closer to the goal than at the trap by this"));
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
  c.mode = v.text("mode") == "paper" ? TrapMode::kPaper : TrapMode::kEscape;

  RobotLimits& r = c.limits;
  r.radius_m = v.real("robot.radius_m");
  r.max_linear_mps = v.real("robot.max_linear_mps");
  r.max_angular_radps = v.real("robot.max_angular_radps");
  r.max_linear_accel_mps2 = v.real("robot.max_linear_accel_mps2");
  r.max_angular_accel_radps2 = v.real("robot.max_angular_accel_radps2");
  r.drive = v.text("robot.drive") == "ackermann" ? DriveType::kAckermann : DriveType::kDifferential;
  r.wheelbase_m = v.real("robot.wheelbase_m");
  r.max_steer_rad = v.real("robot.max_steer_rad");

  CommandParams& m = c.command;
  m.turn_slowdown = v.real("command.turn_slowdown");
  m.goal_slowdown_m = v.real("command.goal_slowdown_m");
  m.min_goal_speed_fraction = v.real("command.min_goal_speed_fraction");
  m.heading_full_turn_rad = v.real("command.heading_full_turn_rad");
  m.first_step_dt_s = v.real("command.first_step_dt_s");
  m.side_margin_m = v.real("command.side_margin_m");
  m.stop_margin_m = v.real("command.stop_margin_m");

  FuzzyParams& f = c.fuzzy;
  f.level1_rules = v.text("fuzzy.level1_rules");
  f.level2_rules = v.text("fuzzy.level2_rules");
  f.goal_level1_rules = v.text("fuzzy.goal_level1_rules");
  f.goal_level2_rules = v.text("fuzzy.goal_level2_rules");
  f.danger_weight_exponent = v.real("fuzzy.danger_weight_exponent");
  f.danger_speed_gain = v.real("fuzzy.danger_speed_gain");
  f.barrier_margin_m = v.real("fuzzy.barrier_margin_m");

  ApfParams& a = c.apf;
  a.attractive_gain = v.real("apf.attractive_gain");
  a.attractive_saturation_m = v.real("apf.attractive_saturation_m");
  a.repulsive_gain = v.real("apf.repulsive_gain");
  a.influence_distance_m = v.real("apf.influence_distance_m");
  a.min_clearance_m = v.real("apf.min_clearance_m");
  a.slow_clearance_m = v.real("apf.slow_clearance_m");

  VfhParams& h = c.vfh;
  h.sector_count = static_cast<int>(v.integer("vfh.sector_count"));
  h.safety_distance_m = v.real("vfh.safety_distance_m");
  h.window_m = v.real("vfh.window_m");
  h.threshold_low = v.real("vfh.threshold_low");
  h.threshold_high = v.real("vfh.threshold_high");
  h.wide_valley_sectors = static_cast<int>(v.integer("vfh.wide_valley_sectors"));
  h.mu_target = v.real("vfh.mu_target");
  h.mu_heading = v.real("vfh.mu_heading");
  h.mu_previous = v.real("vfh.mu_previous");
  h.speed_density = v.real("vfh.speed_density");
  if (h.threshold_low > h.threshold_high) {
    v.fail("vfh.threshold_low", "must not exceed vfh.threshold_high");
  }
  if (h.wide_valley_sectors > h.sector_count) {
    v.fail("vfh.wide_valley_sectors", "must not exceed vfh.sector_count");
  }

  TrapParams& t = c.trap;
  t.stall_time_s = v.real("trap.stall_time_s");
  t.progress_m = v.real("trap.progress_m");
  t.spin_limit_rad = v.real("trap.spin_limit_rad");
  t.follow_clearance_m = v.real("trap.follow_clearance_m");
  t.escape_timeout_s = v.real("trap.escape_timeout_s");
  t.leave_margin_m = v.real("trap.leave_margin_m");
  return c;
}

PlannerConfig load_planner_config(const std::string& yaml_path) {
  return parse_planner_config(params::load_yaml_file(yaml_path), yaml_path,
                              params::parent_dir(yaml_path));
}

}  // namespace fuzzynav::core
