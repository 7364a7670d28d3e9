#pragma once
// fuzzynavd.yaml: the service's configuration, validated whole at load time (and by --check).
// Every key has a unit, bounds, a default and a doc (daemon_schema(); README lists them).
// Relative paths are relative to the file's folder. Errors: params::ConfigError or
// fuzzy::LoadError, both reading "FILE:LINE: key: what".
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/params/schema.hpp"
#include "core/planner/planner.hpp"
#include "core/planner/planner_config.hpp"
#include "server/record/recorder_options.hpp"
#include "server/transport/robot_share.hpp"
#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::config {

// What starts a control cycle: the period's absolute slots, or a sonar scan arriving (the
// period then only bounds the gap: a robot is stepped at least once per period regardless).
enum class LoopTrigger : std::uint8_t { kPeriodic, kEvent };

struct LoopConfig {
  LoopTrigger trigger = LoopTrigger::kPeriodic;
  std::int64_t period_ns = 50'000'000;          // control period (absolute deadlines)
  std::int64_t budget_ns = 40'000'000;          // compute budget within the period
  std::uint32_t max_consecutive_misses = 3;     // K: then every robot gets a safe stop
  std::int64_t status_period_ns = 500'000'000;  // fuzzynav/status per robot
  // fuzzynav/planner_debug per robot (the live view's planner internals); 0: none. At most
  // debug_per_cycle robots' debug samples per cycle, the most overdue first.
  std::int64_t debug_period_ns = 200'000'000;
  std::uint32_t debug_per_cycle = 4;
  std::string timing_report;  // written at a clean exit (full histograms as JSON); empty: none
};

struct InputConfig {
  std::int64_t sonar_stale_ns = 500'000'000;  // by the service's own receive clock
  std::int64_t pose_stale_ns = 500'000'000;
  double max_range_m = 100.0;  // readings beyond (or max_range_m beyond) are invalid
};

struct RobotsConfig {
  std::size_t max_robots = 16;
  std::int64_t expire_ns = 10'000'000'000;  // no input for this long: the robot is forgotten
  // robots.serve / robots.shard: this daemon's share of a split fleet (restart-only).
  transport::RobotShare share;
};

struct RealtimeConfig {
  int sched_fifo_priority = 0;  // 0: SCHED_OTHER
  int cpu = -1;                 // -1: no affinity
  bool lock_memory = false;     // mlockall(MCL_CURRENT | MCL_FUTURE)
};

struct LoggingConfig {
  std::string level = "info";
  std::int64_t rate_limit_ns = 1'000'000'000;  // one message per kind per this interval
};

// record: (issue 20) every recorded robot's cycles to rotating MCAP files (server/record).
struct RecordConfig {
  bool enabled = false;
  record::RecorderOptions options;  // directory /var/lib/fuzzynav/recordings by default
  friend bool operator==(const RecordConfig&, const RecordConfig&) = default;
};

struct DaemonConfig {
  std::string source_file;
  LoopConfig loop;
  InputConfig inputs;
  RobotsConfig robots;
  RealtimeConfig realtime;
  LoggingConfig logging;
  RecordConfig record;
  transport::TransportOptions transport;
  std::string planner_file;  // resolved path of the planner YAML
  core::PlannerConfig planner;
};

const core::params::Schema& daemon_schema();

// Loads and validates everything, the planner YAML included (not the rule bases: see
// load_daemon()). `backend_override` replaces dds.backend when not empty.
DaemonConfig load_daemon_config(const std::string& path, const std::string& backend_override = "");

// A configuration with its planner built (rule bases loaded and checked): what a reload swaps.
struct LoadedConfig {
  DaemonConfig config;
  std::unique_ptr<const core::Planner> planner;
};
LoadedConfig load_daemon(const std::string& path, const std::string& backend_override = "");

// --config absent: /etc/fuzzynav/fuzzynavd.yaml, then the source tree's config/fuzzynavd.yaml.
std::string default_daemon_config_path();

}  // namespace fuzzynav::server::config
