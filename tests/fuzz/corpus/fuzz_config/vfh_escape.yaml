kind: vfh
mode: escape
vfh:
  sector_count: 128
  threshold_low: 0.5
  threshold_high: 0.9
