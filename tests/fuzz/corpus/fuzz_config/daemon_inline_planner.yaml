robot:
  radius_m: 0.5
planner:
  kind: apf
dds:
  domain_id: 9
