# fuzzynav planner configuration (schema: core/planner/planner_config.cpp; every key is
# optional and defaults as listed there). Units are SI; angles in radians.
# Relative paths are relative to this file's folder.
kind: fuzzy          # fuzzy | apf | vfh
mode: navigator      # navigator (obstacle memory + searched subgoal, see navigator:) | paper
                     # (as published, no trap handling) | escape (trap detection + escape,
                     # see trap:); navigator is the default: it beats both on BARN (README)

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

navigator:                 # mode: navigator (core/planner/navigator.hpp)
  map_size_m: 8.0          # rolling obstacle memory centred on the robot
  resolution_m: 0.1
  hit_log_odds: 0.85       # a return's arc (weighted towards the cone's axis)
  miss_log_odds: 0.4       # the inside of a cone / a beam's ray
  occupied_log_odds: 1.0
  decay_time_s: 30.0       # an obstacle unseen this long fades (moving things go)
  clear_range_m: 3.0
  mark_range_m: 4.0
  memory_sectors: 16       # remembered obstacle points for the fuzzy obstacle unit (0: off)
  memory_range_m: 0.6
  footprint_margin_m: 0.05 # search: lethal nearer than radius - this
  clearance_band_m: 0.4
  clearance_weight: 2.0
  visit_weight: 3.0        # places already driven through cost more (no looping)
  expansions_per_step: 250
  replan_period_s: 0.3
  switch_hysteresis: 0.15
  subgoal_lookahead_m: 1.0
  blocked_check_m: 2.0
  speed_clearance_m: 0.6
  side_margin_m: 0.04      # braking governor in this mode: a sonar cone's return (anywhere
  beam_side_margin_m: 0.02 #   on its arc) and a narrow beam's (lidar: its bearing is exact)
  memory_side_margin_m: 0.02 # ... and a memory cell fused from sonar cones
  blocked_turn_to_way_s: 2.0 # governor blocks the way: turn towards the subgoal first (a gap is
  blocked_aligned_rad: 0.4 #   entered straight) this long, unless facing it within this; then away
  blocked_turn_steering: 0.6 # ... turning at least this hard (normalised steering)
  moving_horizon_s: 2.0    # moving obstacles (returns in space seen free, followed as objects):
  moving_predicted_steps: 2 #   not marked in memory; predicted points at 1 s and 2 s for the
  moving_min_speed_mps: 0.15 #  obstacle unit; the command that keeps moving_margin_m from
  moving_margin_m: 0.15    #   them over the horizon (slower, a stop, turning); 0 s: off
  moving_reverse_fraction: 1.0 # ... or backing away at up to this fraction of max_linear_mps when
                           #   nothing forward nor a stop keeps clear (differential drive; 0: never)
