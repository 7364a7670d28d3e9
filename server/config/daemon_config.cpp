#include "server/config/daemon_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "core/params/config_error.hpp"
#include "core/params/yaml_loader.hpp"
#include "core/planner/planner_factory.hpp"
#include "server/realtime/id_index.hpp"
#include "server/transport/config_search.hpp"
#include "server/transport/transport_config.hpp"

namespace fuzzynav::server::config {

namespace params = core::params;

namespace {

// Every per-robot table is sized once at start (tens of kB per robot: server/README.md).
constexpr std::int64_t kMaxRobotsBound = 4096;

std::int64_t to_ns(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * 1e9));
}

params::Schema build_schema() {
  using namespace params;  // NOLINT: the table below reads better unqualified
  Schema s;
  s.add(real("loop.period_s", "s", 0.001, 1.0, 0.05,
             "control period; cycles start at absolute deadlines"));
  s.add(choice("loop.trigger", {"periodic", "event"}, "periodic",
               "periodic: a cycle per period slot; event: a cycle per arriving sonar scan, "
               "with the period as the watchdog (every robot stepped at least once per period)"));
  s.add(real("loop.deadline_budget_s", "s", 0.0001, 1.0, 0.04,
             "compute budget; a cycle finishing later than this after its slot is an overrun"));
  s.add(integer("loop.max_consecutive_misses", "", 1, 1000, 3,
                "K: this many overruns in a row command a safe stop to every robot"));
  s.add(real("loop.status_rate_hz", "Hz", 0.1, 100.0, 2.0, "fuzzynav/status per robot"));
  s.add(real("loop.debug_rate_hz", "Hz", 0.0, 50.0, 5.0,
             "fuzzynav/planner_debug per robot (planner internals for fuzzynav-viz: per-point "
             "dangerousness and steering, goal dangerousness and attention, subgoal, obstacle "
             "memory); 0: none"));
  s.add(integer("loop.debug_per_cycle", "", 1, 64, 4,
                "at most this many robots' planner_debug samples per cycle (bounds the copying "
                "on the control thread for a fleet)"));
  s.add(text("loop.timing_report", "\"\"",  // YAML for the empty string: no report
             "at a clean exit, write the loop's timing histograms (lateness, compute, slack, "
             "reaction: every bucket, p50/p99/p99.9/max) and counters here as JSON (relative to "
             "this file's folder); empty: none"));
  s.add(real("inputs.sonar_stale_timeout_s", "s", 0.01, 60.0, 0.5,
             "sonar older than this (service receive clock) => safe stop, status stale"));
  s.add(real("inputs.pose_stale_timeout_s", "s", 0.01, 60.0, 0.5, "same for pose"));
  s.add(real("inputs.max_range_m", "m", 0.1, 1000.0, 100.0,
             "a reading whose range or max_range exceeds this is invalid"));
  s.add(integer("robots.max_robots", "", 1, kMaxRobotsBound, 16,
                "robots served at once (fixed tables)"));
  s.add(real("robots.expire_timeout_s", "s", 0.1, 3600.0, 10.0,
             "a robot with no input for this long is forgotten (its state reset)"));
  // A fleet split among daemons (server/README "Fleets"); absent: every robot.
  s.add(section("robots.serve",
                "serve only these robot ids, e.g. [robot1, robot2]; the others' samples are "
                "ignored (counted), they get no slot, command or status here; absent: every "
                "robot. Not with robots.shard"));
  s.add(integer("robots.shard.count", "", 1, kMaxRobotsBound, 1,
                "split the fleet into this many shards by robot id: 32-bit FNV-1a of the id's "
                "bytes mod count; 1: no split"));
  s.add(integer("robots.shard.index", "", 0, kMaxRobotsBound - 1, 0,
                "serve the robots whose hash mod robots.shard.count is this (0..count-1)"));
  // Bounds: the planner's own (core::kRobotLimitBounds).
  const core::RobotLimitBounds& b = core::kRobotLimitBounds;
  s.add(real("robot.radius_m", "m", b.radius_m.min, b.radius_m.max, 0.3,
             "overrides planner.yaml robot.radius_m when set"));
  s.add(real("robot.max_linear_mps", "m/s", b.max_linear_mps.min, b.max_linear_mps.max, 0.5,
             "overrides planner.yaml when set"));
  s.add(real("robot.max_angular_radps", "rad/s", b.max_angular_radps.min, b.max_angular_radps.max,
             1.5, "overrides planner.yaml when set"));
  s.add(path("planner.config", "planner.yaml", "planner YAML (kind, mode, rule bases, gains)"));
  s.add(choice("planner.kind", {"as_configured", "fuzzy", "apf", "vfh"}, "as_configured",
               "overrides the planner YAML's kind"));
  s.add(integer("realtime.sched_fifo_priority", "", 0, 99, 0,
                "SCHED_FIFO priority of the control thread; 0 keeps SCHED_OTHER"));
  s.add(integer("realtime.cpu", "", -1, 1023, -1,
                "pin the control thread to this CPU; -1: no pinning"));
  s.add(boolean("realtime.mlockall", false, "lock all memory (no page faults in the loop)"));
  s.add(choice("logging.level", {"trace", "debug", "info", "warn", "error"}, "info", "log level"));
  s.add(real("logging.rate_limit_s", "s", 0.0, 3600.0, 1.0,
             "at most one message per event kind per interval"));
  s.add(boolean("record.enabled", false,
                "record every cycle of the recorded robots to MCAP files (fuzzynav-replay)"));
  s.add(path("record.directory", "/var/lib/fuzzynav/recordings",
             "folder of the recordings (created if missing; relative to this file's folder)"));
  s.add(
      section("record.robots", "robot ids to record, e.g. [robot1, robot2]; absent: every robot"));
  s.add(real("record.max_file_size_mb", "MiB", 1.0, 65536.0, 256.0,
             "a new file when the current one reaches this size"));
  s.add(real("record.max_file_age_s", "s", 1.0, 604800.0, 3600.0,
             "a new file when the current one is this old"));
  s.add(real("record.max_total_mb", "MiB", 2.0, 1.0e8, 4096.0,
             "the oldest recordings of the folder are deleted to keep their total below this "
             "(at least twice max_file_size_mb)"));
  s.add(real("record.queue_mb", "MiB", 1.0, 4096.0, 16.0,
             "control thread -> writer queue (allocated at start); a full queue drops the "
             "cycle and counts it in the robot's status (records_dropped)"));
  s.add(choice("record.compression", {"zstd", "none"}, "zstd", "chunk compression"));
  s.add(integer("record.chunk_kb", "KiB", 16, 65536, 1024,
                "a chunk is written when its records reach this size"));
  s.add(real("record.flush_period_s", "s", 0.05, 60.0, 1.0,
             "the chunk being filled is written at least this often: what a killed daemon "
             "loses at most"));
  transport::add_transport_params(s);
  return s;
}

core::PlannerKind kind_from(const std::string& name, core::PlannerKind fallback) {
  if (name == "fuzzy") {
    return core::PlannerKind::kFuzzy;
  }
  if (name == "apf") {
    return core::PlannerKind::kApf;
  }
  if (name == "vfh") {
    return core::PlannerKind::kVfh;
  }
  return fallback;
}

// Why `id` cannot be a robot id ("" when it can).
std::string robot_id_problem(const std::string& id) {
  if (id.empty()) {
    return "not a robot id";
  }
  if (id.size() > realtime::kMaxRobotIdLength) {
    return "robot id '" + id + "' is longer than " + std::to_string(realtime::kMaxRobotIdLength) +
           " characters";
  }
  return {};
}

// record.robots: a YAML list of distinct robot ids (absent or empty: every robot).
std::vector<std::string> record_robots(const params::ParamValues& values) {
  return params::id_list(values, "record.robots", robot_id_problem);
}

// robots.serve or robots.shard: the daemon's share of a split fleet (default: every robot).
transport::RobotShare robot_share(const params::ParamValues& v, std::size_t max_robots) {
  const bool sharded = v.is_set("robots.shard.count") || v.is_set("robots.shard.index");
  if (v.is_set("robots.serve")) {
    if (sharded) {
      v.fail("robots.serve", "give either robots.serve or robots.shard, not both");
    }
    std::vector<std::string> ids = params::id_list(v, "robots.serve", robot_id_problem);
    if (ids.empty()) {
      v.fail("robots.serve", "an empty list serves no robot (leave it out to serve every robot)");
    }
    if (ids.size() > max_robots) {
      v.fail("robots.serve", std::to_string(ids.size()) + " robots but robots.max_robots is " +
                                 std::to_string(max_robots));
    }
    return transport::RobotShare::listed(std::move(ids));
  }
  const auto count = static_cast<std::uint32_t>(v.integer("robots.shard.count"));
  const auto index = static_cast<std::uint32_t>(v.integer("robots.shard.index"));
  if (index >= count) {
    v.fail("robots.shard.index",
           "must be below robots.shard.count (" + std::to_string(count) + ")");
  }
  return transport::RobotShare::shard(count, index);
}

std::uint64_t mib(double v) {
  return static_cast<std::uint64_t>(std::llround(v * 1024.0 * 1024.0));
}

RecordConfig record_config(const params::ParamValues& v) {
  RecordConfig c;
  c.enabled = v.boolean("record.enabled");
  record::RecorderOptions& r = c.options;
  r.directory = v.text("record.directory");  // a path key: resolved against the file's folder
  r.robots = record_robots(v);
  r.max_file_bytes = mib(v.real("record.max_file_size_mb"));
  r.max_file_age_ns = to_ns(v.real("record.max_file_age_s"));
  r.max_total_bytes = mib(v.real("record.max_total_mb"));
  if (r.max_total_bytes < 2 * r.max_file_bytes) {
    v.fail("record.max_total_mb", "must be at least twice record.max_file_size_mb");
  }
  r.queue_bytes = static_cast<std::size_t>(mib(v.real("record.queue_mb")));
  r.compression = v.text("record.compression") == "zstd" ? record::McapCompression::zstd
                                                         : record::McapCompression::none;
  r.chunk_bytes = static_cast<std::size_t>(v.integer("record.chunk_kb")) * 1024;
  if (r.chunk_bytes > r.max_file_bytes) {
    v.fail("record.chunk_kb", "must not exceed record.max_file_size_mb");
  }
  r.flush_period_ns = to_ns(v.real("record.flush_period_s"));
  return c;
}

}  // namespace

const params::Schema& daemon_schema() {
  static const params::Schema schema = build_schema();
  return schema;
}

DaemonConfig load_daemon_config(const std::string& path, const std::string& backend_override) {
  const params::ParamValues v = params::load_params_file(daemon_schema(), path);
  DaemonConfig c;
  c.source_file = path;
  c.loop.period_ns = to_ns(v.real("loop.period_s"));
  c.loop.trigger = v.text("loop.trigger") == "event" ? LoopTrigger::kEvent : LoopTrigger::kPeriodic;
  c.loop.budget_ns = to_ns(v.real("loop.deadline_budget_s"));
  if (c.loop.budget_ns > c.loop.period_ns) {
    v.fail("loop.deadline_budget_s", "must not exceed loop.period_s");
  }
  c.loop.max_consecutive_misses =
      static_cast<std::uint32_t>(v.integer("loop.max_consecutive_misses"));
  c.loop.status_period_ns = to_ns(1.0 / v.real("loop.status_rate_hz"));
  const double debug_rate_hz = v.real("loop.debug_rate_hz");
  c.loop.debug_period_ns = debug_rate_hz > 0.0 ? to_ns(1.0 / debug_rate_hz) : 0;
  c.loop.debug_per_cycle = static_cast<std::uint32_t>(v.integer("loop.debug_per_cycle"));
  if (const std::string& report = v.text("loop.timing_report"); !report.empty()) {
    std::filesystem::path p(report);
    if (p.is_relative()) {
      p = std::filesystem::path(path).parent_path() / p;
    }
    c.loop.timing_report = p.lexically_normal().string();
  }
  c.inputs.sonar_stale_ns = to_ns(v.real("inputs.sonar_stale_timeout_s"));
  c.inputs.pose_stale_ns = to_ns(v.real("inputs.pose_stale_timeout_s"));
  c.inputs.max_range_m = v.real("inputs.max_range_m");
  c.robots.max_robots = static_cast<std::size_t>(v.integer("robots.max_robots"));
  c.robots.expire_ns = to_ns(v.real("robots.expire_timeout_s"));
  const std::int64_t slowest_stale = std::max(c.inputs.sonar_stale_ns, c.inputs.pose_stale_ns);
  if (c.robots.expire_ns <= slowest_stale) {
    v.fail("robots.expire_timeout_s", "must exceed the stale timeouts");
  }
  c.realtime.sched_fifo_priority = static_cast<int>(v.integer("realtime.sched_fifo_priority"));
  c.realtime.cpu = static_cast<int>(v.integer("realtime.cpu"));
  c.realtime.lock_memory = v.boolean("realtime.mlockall");
  c.logging.level = v.text("logging.level");
  c.logging.rate_limit_ns = to_ns(v.real("logging.rate_limit_s"));
  c.record = record_config(v);

  c.transport = transport::transport_options_from(v, transport::Role::kService, backend_override);
  c.transport.max_robots = c.robots.max_robots;
  c.robots.share = robot_share(v, c.robots.max_robots);
  if (!c.robots.share.every_robot() && c.transport.profile == transport::Profile::kRos2) {
    v.fail(v.is_set("robots.serve") ? "robots.serve" : "robots.shard.count",
           "not with dds.profile ros2: list the daemon's robots in dds.ros2.namespaces");
  }
  c.transport.share = c.robots.share;
  if (c.transport.profile == transport::Profile::kRos2 &&
      c.transport.ros2.namespaces.size() > c.robots.max_robots) {
    v.fail("dds.ros2.namespaces", std::to_string(c.transport.ros2.namespaces.size()) +
                                      " namespaces but robots.max_robots is " +
                                      std::to_string(c.robots.max_robots));
  }

  c.planner_file = v.text("planner.config");
  try {
    c.planner = core::load_planner_config(c.planner_file);
  } catch (const params::ConfigError& e) {
    // A missing planner file is the daemon config's error; errors inside it stay its own.
    if (e.line() == 0 && e.file() == c.planner_file) {
      v.fail("planner.config", e.reason());
    }
    throw;
  }
  c.planner.kind = kind_from(v.text("planner.kind"), c.planner.kind);
  if (v.is_set("robot.radius_m")) {
    c.planner.limits.radius_m = v.real("robot.radius_m");
  }
  if (v.is_set("robot.max_linear_mps")) {
    c.planner.limits.max_linear_mps = v.real("robot.max_linear_mps");
  }
  if (v.is_set("robot.max_angular_radps")) {
    c.planner.limits.max_angular_radps = v.real("robot.max_angular_radps");
  }
  return c;
}

LoadedConfig load_daemon(const std::string& path, const std::string& backend_override) {
  LoadedConfig loaded;
  loaded.config = load_daemon_config(path, backend_override);
  loaded.planner = core::make_planner(loaded.config.planner);
  return loaded;
}

std::string default_daemon_config_path() {
  return transport::find_default_config_file("fuzzynavd.yaml");
}

}  // namespace fuzzynav::server::config
