# fuzzynav-sim configuration (schema: sim_client/app/sim_config.cpp; every key is optional
# and defaults as listed there). SI units, angles in radians. Relative paths are relative to
# this file's folder. The simulated robot's limits are the planner's (planner.yaml `robot:`);
# a world file's robot_radius overrides the radius.
planner_config: planner.yaml

episode:
  control_period_s: 0.1        # 10 Hz sensing and planning (a Pioneer's sonar ring cycle)
  physics_step_s: 0.01         # kinematics + exact collision check every 10 ms (<= 1 cm travel)
  trap_progress_m: 0.3         # progress = best goal distance so far drops by this ...
  trap_window_s: 8.0           # ... else one trap event after this long
  stuck_time_s: 60.0           # ... else the episode ends as stuck (room for several escape
                               #     attempts: planner.yaml trap.escape_timeout_s = 15 s, then
                               #     the planner takes over and the next trap takes the other side)
  clock_start_distance_m: 0.1  # BARN: the clock starts once the robot has moved 0.1 m

# The sonar ring ("ring<N>", N = number of sonars). Without `sonars:` it is the Pioneer 3-DX
# ring (ARIA p3dx.p): 8 in front at +-10, +-30, +-50, +-90 deg and 8 behind.
sonar:
  # [bearing_rad, mount_x_m, mount_y_m] in the robot frame (x forward, y left)
  sonars:
    - [ 1.5708,  0.069,  0.136]
    - [ 0.8727,  0.114,  0.119]
    - [ 0.5236,  0.148,  0.078]
    - [ 0.1745,  0.166,  0.027]
    - [-0.1745,  0.166, -0.027]
    - [-0.5236,  0.148, -0.078]
    - [-0.8727,  0.114, -0.119]
    - [-1.5708,  0.069, -0.136]
    - [-1.5708, -0.157, -0.136]
    - [-2.2689, -0.203, -0.119]
    - [-2.6180, -0.237, -0.078]
    - [-2.9671, -0.255, -0.027]
    - [ 2.9671, -0.255,  0.027]
    - [ 2.6180, -0.237,  0.078]
    - [ 2.2689, -0.203,  0.119]
    - [ 1.5708, -0.157,  0.136]
  cone_width_rad: 0.4363       # 25 deg, a Polaroid 6500 transducer's main lobe
  min_range_m: 0.1
  max_range_m: 5.0
  noise:
    range_stddev_m: 0.02
    range_stddev_fraction: 0.01
    dropout_probability: 0.01

# Narrow beams, "lidar<N>": N beams spread evenly over fov_rad, from the robot's centre.
beams:
  fov_rad: 6.2832              # all around
  min_range_m: 0.05
  max_range_m: 5.0
  noise:
    range_stddev_m: 0.01
    range_stddev_fraction: 0.0
    dropout_probability: 0.0

sensor: ring16                 # default of `fuzzynav-sim run`
bench:
  sensors: ring16,lidar72
  planners: fuzzy/navigator,fuzzy/paper,fuzzy/escape,apf,vfh
seed: 1
