kind: apf
robot:
  radius_m: 0.2
  drive: ackermann
  wheelbase_m: 0.5
  max_steer_rad: 0.5
apf:
  repulsive_gain: 2.0
