# fuzzynavd configuration. Units are SI; relative paths are relative to this file's folder.
# Every key is optional (defaults and bounds: `fuzzynavd --help-config`, README "Configuration").
loop:
  trigger: periodic              # periodic | event (a cycle per arriving scan; period = watchdog)
  period_s: 0.05                 # 20 Hz control loop on absolute deadlines
  deadline_budget_s: 0.04        # a cycle ending later than this after its slot is an overrun
  max_consecutive_misses: 3      # K overruns in a row => safe stop to every robot
  status_rate_hz: 2.0            # fuzzynav/status per robot
  debug_rate_hz: 5.0             # fuzzynav/planner_debug per robot (fuzzynav-viz); 0: none
  # timing_report: timing.json   # at a clean exit: every lateness/compute bucket as JSON (p99.9)

inputs:
  sonar_stale_timeout_s: 0.5     # judged by the service's own receive clock
  pose_stale_timeout_s: 0.5
  max_range_m: 100.0

robots:
  max_robots: 16                 # fixed tables, ~95 kB per robot; at most 4096
  expire_timeout_s: 10.0
  # A fleet split among daemons (server/README.md "Fleets"): this daemon serves a list of robots
  # or one shard of them by id hash (32-bit FNV-1a of the id's bytes, mod count); not both.
  # The others' samples are ignored (counted): no slot, command or status. Absent: every robot.
  # serve: [robot1, robot2]
  # shard: {count: 3, index: 0}  # robots whose hash % 3 == 0; a standby gets the same share

planner:
  config: planner.yaml           # kind, mode, rule bases, gains (core/planner)

realtime:                        # each falls back with one warning where not permitted
  sched_fifo_priority: 0         # e.g. 80 as root or with CAP_SYS_NICE; 0 keeps SCHED_OTHER
  cpu: -1                        # pin the control thread; -1: no pinning
  mlockall: false

logging:
  level: info
  rate_limit_s: 1.0

record:                          # every cycle to MCAP (fuzzynav-replay replays it bit for bit)
  enabled: false
  directory: /var/lib/fuzzynav/recordings  # the unit's StateDirectory; created if missing
  # robots: [robot1, robot2]     # absent: every robot
  max_file_size_mb: 256          # a new file at this size, at this age, or at a reload
  max_file_age_s: 3600
  max_total_mb: 4096             # the oldest recordings are deleted beyond this
  queue_mb: 16                   # control thread -> writer; a full queue drops (records_dropped)
  compression: zstd              # zstd | none
  flush_period_s: 1.0            # what a killed daemon loses at most

dds:
  backend: fastdds               # fastdds | cyclonedds
  domain_id: 0
  fastdds_profiles: qos/fastdds_profiles.xml
  cyclonedds_config: qos/cyclonedds.xml
  topic_prefix: fuzzynav
  participant_name: fuzzynavd
  shared_memory: false           # Fast DDS SHM beside UDP: only for clients of the same user
  # Hot standby (server/README.md "Hot standby"): run a second fuzzynavd with its own
  # participant_name and a lower strength; the robot follows the strongest live daemon.
  ownership_strength: 0          # 0: shared ownership of the commands (no standby)
  command_ownership: auto        # auto (exclusive when ownership_strength > 0) | shared | exclusive;
                                 # a robot's own config sets exclusive when its daemons have a standby
  # Fast DDS Discovery Server (server/README.md "Discovery Server"): discover through these
  # servers only, e.g. ["10.0.0.5:11811"] for `fastdds discovery -i 0 -l 10.0.0.5 -p 11811`
  # (entry n is server id n; the port defaults to 11811). []: simple discovery. fastdds only.
  fastdds_discovery_servers: []
