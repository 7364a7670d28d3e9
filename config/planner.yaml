# fuzzynav planner configuration (schema: core/planner/planner_config.cpp; every key is
# optional and defaults as listed there). Units are SI; angles in radians.
# Relative paths are relative to this file's folder.
kind: fuzzy          # fuzzy | apf | vfh
mode: paper          # paper (as published) | escape (trap detection + escape, see trap:);
                     # paper is the default, as published (BARN: escape within noise of it)

robot:               # BARN's Clearpath Jackal (circumscribed radius of its collision model)
  radius_m: 0.309
  max_linear_mps: 0.8
  max_angular_radps: 2.0
  max_linear_accel_mps2: 1.5
  max_angular_accel_radps2: 4.0
  drive: differential

command:
  turn_slowdown: 0.7
  goal_slowdown_m: 1.0
  min_goal_speed_fraction: 0.2
  heading_full_turn_rad: 1.2

fuzzy:
  level1_rules: rules/obstacle_level1.fll
  level2_rules: rules/obstacle_level2.fll
  goal_level1_rules: rules/goal_level1.fll
  goal_level2_rules: rules/goal_level2.fll
  danger_weight_exponent: 4.0
  danger_speed_gain: 0.5
  barrier_margin_m: 0.1

apf:
  attractive_gain: 1.0
  attractive_saturation_m: 2.0
  repulsive_gain: 0.5
  influence_distance_m: 1.0

vfh:
  sector_count: 72
  safety_distance_m: 0.02
  window_m: 2.0
  threshold_low: 0.64
  threshold_high: 0.75
  wide_valley_sectors: 16

trap:
  behaviour: side_goal       # side_goal: the planner towards the goal turned by
  side_goal_angle_rad: 2.2   #   this to the escape side | boundary: Bug-like following
  stall_time_s: 15.0
  progress_m: 0.3
  follow_clearance_m: 0.35
  escape_timeout_s: 15.0   # then back to the planner; the next trap takes the other side
  leave_margin_m: 0.2
  leave_lookahead_m: 1.5
