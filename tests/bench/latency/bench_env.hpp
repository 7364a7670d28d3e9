#pragma once
// The environment every mode of fuzzynav-bench runs in: a work folder, a generated daemon
// config (own DDS domain, the source tree's planner and QoS), the real fuzzynavd as a child
// process, and a fleet of robots (one robot-role transport publishing every robot, plus an
// operator-role transport reading their statuses).
#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/transport/transport.hpp"
#include "tests/support/child_process.hpp"

namespace fuzzynav::bench {

// Set by SIGINT/SIGTERM; every loop of the tool polls it.
extern std::atomic<bool> g_stop_requested;
void install_stop_handler();

struct BenchOptions {
  std::string mode;
  double seconds = 10.0;
  std::string json_path;
  std::string md_path;
  std::string svg_dir;
  std::string backend = "fastdds";
  int priority = 80;              // SCHED_FIFO priority (daemon control thread, cyclictest)
  int domain_id = -1;             // -1: auto_domain()                   // -1: derived from the pid
  std::string work_dir;           // empty: a temporary folder, removed after a clean run
  std::string daemon_path;        // empty: fuzzynavd beside this executable
  std::uint32_t readings = 16;    // sonar readings per scan (a 16-sonar ring)
  std::size_t robots = 10;        // soak
  double rate_hz = 100.0;         // soak: daemon loop and robot publishing rate
  double sample_s = 10.0;         // soak: RSS sampling interval
  std::string record_dir;         // soak: the daemon records every cycle here (record:)
  std::size_t samples = 10000;    // e2e: samples per configuration
  int dds_priority = -1;          // e2e, soak: SCHED_FIFO of every thread of every process; 0: off
  std::size_t start_robots = 16;  // scale
  std::size_t max_robots = 1024;  // scale: the daemon's robots.max_robots bound
  std::size_t linear_from = 512;  // scale: N doubles up to here, then grows by step_robots
  std::size_t step_robots = 256;  // scale: 0 keeps doubling
  std::size_t robots_per_shard = 0;     // scale, memory: robots per robot-role participant; 0: one
  int attempts = 1;                     // scale: windows per step before it counts as failed
  bool shipped_qos = false;             // scale, memory: Fast DDS profiles exactly as shipped
  bool no_dds_deadline = false;         // scale, memory: Fast DDS profiles without DEADLINE QoS
  std::vector<std::string> transports;  // e2e: udp, shm (empty: both where possible)
  std::vector<double> periods_ms;       // loop: (empty: 10 and 1)
  int repeat = 5;                       // loop, e2e: complete runs per verdict (the median decides)
  std::size_t fleet_robots = 500;       // e2e: robots of the fleet-load row; 0: no such row
  double fleet_rate_hz = 20.0;          // e2e: their pose + sonar rate
  std::string planner_mode;  // empty: config/planner.yaml as shipped; else its copy in that mode
};

// Everything the generated fuzzynavd.yaml sets.
struct DaemonSettings {
  double period_s = 0.05;
  double budget_s = 0.04;
  std::size_t max_robots = 16;
  double status_rate_hz = 2.0;
  int fifo_priority = 0;
  bool mlockall = false;
  std::string trigger;           // empty: the daemon's default (periodic)
  std::string fastdds_profiles;  // empty: the source tree's
  double stale_timeout_s = 0.5;
  std::string log_level = "info";
  std::string timing_report;  // loop.timing_report (written at the daemon's clean exit)
  std::string record_dir;     // non-empty: record: enabled, every robot, into this folder
};

// A DDS domain id for `mode` when --domain is not given: a range per mode (so that modes run
// side by side never meet), the pid choosing within it. e2e gets `span` consecutive ids.
[[nodiscard]] int auto_domain(const std::string& mode, int span = 1);

// Puts the calling thread under SCHED_FIFO `priority` before anything else starts: every
// thread it creates afterwards (DDS threads included) and every child process inherits it.
// Returns whether it applied (false also for priority 0); leave_fifo() goes back.
bool enter_fifo(int priority) noexcept;
void leave_fifo() noexcept;

// Whether this process may use SCHED_FIFO at `priority` (probed on a throwaway thread).
[[nodiscard]] bool can_use_fifo(int priority);
// Applies SCHED_FIFO to the calling thread; false (and nothing changed) if not permitted.
bool set_thread_fifo(int priority) noexcept;

[[nodiscard]] std::int64_t monotonic_ns() noexcept;
// Sleeps until `deadline_ns` (CLOCK_MONOTONIC, absolute).
void sleep_until_ns(std::int64_t deadline_ns) noexcept;
// Sleeps `seconds` in short steps; false when a stop was requested meanwhile.
bool sleep_interruptible(double seconds);

// The source tree (compiled in) and the folder of this executable.
[[nodiscard]] std::string source_path(const std::string& relative);
[[nodiscard]] std::string self_dir();

// /proc/<pid>/status VmRSS and VmHWM in kB; utime + stime in seconds.
struct ProcSample {
  std::int64_t rss_kb = -1;
  std::int64_t hwm_kb = -1;
  double cpu_s = -1.0;
};
[[nodiscard]] ProcSample proc_sample(pid_t pid);

class WorkDir;

// config/qos/fastdds_profiles.xml adapted for a measurement, written into `dir`:
//  - udp_only: without SHM in the participant's transports (the shipped file has SHM and UDP,
//    and data then goes over SHM between processes of one host);
//  - max_instances > 0: every endpoint may hold that many keyed instances (robots); Fast DDS'
//    default resource limits stop at 10.
//  - without_deadline: no DEADLINE QoS on any endpoint (Fast DDS 2.9 walks every instance
//    to find the next deadline on each sample: O(robots) per sample).
[[nodiscard]] std::string derived_fastdds_profiles(const WorkDir& dir, bool udp_only,
                                                   std::size_t max_instances,
                                                   bool without_deadline = false);

class WorkDir {
 public:
  WorkDir(const std::string& requested, const std::string& tag);
  ~WorkDir();
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const;
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  void keep() noexcept { keep_ = true; }

 private:
  std::string path_;
  bool keep_ = false;
};

// fuzzynavd with a generated config, started in the constructor and stopped by stop() or the
// destructor.
class DaemonRun {
 public:
  DaemonRun(const BenchOptions& options, const DaemonSettings& settings, const WorkDir& dir,
            const std::string& tag);
  [[nodiscard]] const std::string& config_path() const noexcept { return config_path_; }
  [[nodiscard]] pid_t pid() const noexcept { return process_->pid(); }
  [[nodiscard]] bool running() { return process_->running(); }
  // SIGTERM to its process group, SIGKILL after 5 s; the exit code (137: it was killed).
  std::optional<int> stop();
  [[nodiscard]] std::string log() const;  // stdout + stderr so far
  [[nodiscard]] int domain_id() const noexcept { return domain_id_; }

 private:
  std::string config_path_;
  int domain_id_ = 0;
  std::unique_ptr<testing::ChildProcess> process_;
};

// Robots bench_r0000.. published from robot-role transports (shards of `robots_per_shard`
// robots each, 0: one shard for all): each shard is its own DDS participant with its own
// outbox and publisher thread, so a large fleet is not bound to one publisher thread and one
// 8-deep outbox. But every shard's command reader takes the whole fleet's commands (one keyed
// topic, no filter): K shards cost K times the command traffic on both sides. Statuses are
// read by one operator transport.
class Fleet {
 public:
  Fleet(const std::string& daemon_config, const std::string& backend, std::size_t robots,
        std::uint32_t readings, const std::string& tag, std::size_t robots_per_shard = 0);
  ~Fleet();
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  // Waits for the daemon's endpoints (sonar, pose, goal, command and status); false on timeout.
  bool wait_discovery(double timeout_s);
  // An active goal far ahead for robots [begin, end) (all when end is 0); reliable, transient
  // local. A goal makes the daemon take a robot in, so only robots about to publish get one.
  void publish_goals(std::size_t begin = 0, std::size_t end = 0);
  // Pose then sonar of robot i, stamped now; retries a full outbox until `give_up_ns`.
  // Returns the sonar seq, 0 if it could not be queued. Robots of different shards may be
  // published from different threads at once; one shard's robots from one thread only.
  std::uint64_t publish_inputs(std::size_t i, std::int64_t give_up_ns);
  // Pose and sonar for every robot (one tick); returns how many could not be queued.
  std::size_t publish_all(std::int64_t give_up_ns);

  [[nodiscard]] std::size_t size() const noexcept { return ids_.size(); }
  [[nodiscard]] const std::string& id(std::size_t i) const { return ids_[i]; }
  [[nodiscard]] std::size_t shard_count() const noexcept { return shards_.size(); }
  [[nodiscard]] std::size_t shard_of(std::size_t i) const noexcept { return i / per_shard_; }
  // Robots [first, end) of shard k.
  [[nodiscard]] std::size_t shard_first(std::size_t k) const noexcept { return k * per_shard_; }
  [[nodiscard]] std::size_t shard_end(std::size_t k) const noexcept {
    return std::min(ids_.size(), (k + 1) * per_shard_);
  }
  [[nodiscard]] const server::transport::StatusSample* status(std::size_t i);
  [[nodiscard]] const server::transport::CommandSample* command(std::size_t i);
  // Shard 0's transport (the only one unless robots_per_shard was given).
  [[nodiscard]] server::transport::Transport& robot_transport() noexcept {
    return *shards_.front()->robot;
  }
  [[nodiscard]] server::transport::Transport& operator_transport() noexcept { return *operator_; }
  // Commands received (every shard receives all of them: shard 0's count).
  [[nodiscard]] std::uint64_t commands_received() const noexcept;
  // The sum over robots [0, n) of the newest command's seq (0 for none yet): the daemon numbers
  // each robot's commands 1, 2, ..., so between two readings it sent their difference.
  [[nodiscard]] std::uint64_t command_seq_sum(std::size_t n);
  [[nodiscard]] std::uint64_t outbox_retries() const noexcept;

 private:
  struct Shard {
    std::unique_ptr<server::transport::Transport> robot;
    server::transport::SonarSample scan;  // 16 kB: reused by the shard's publishing thread
    std::atomic<std::uint64_t> outbox_retries{0};
  };
  std::vector<std::string> ids_;
  std::vector<std::uint64_t> seq_;
  std::vector<std::optional<std::size_t>> status_slot_;
  std::vector<std::optional<std::size_t>> command_slot_;
  std::size_t per_shard_ = 1;
  std::vector<std::unique_ptr<Shard>> shards_;
  std::unique_ptr<server::transport::Transport> operator_;
};

// Waits up to 30 s for the daemon's endpoints; throws (naming `what`, keeping the logs in
// `dir`, with the daemon's exit code if it died) when they do not appear.
void require_discovery(Fleet& fleet, DaemonRun& daemon, WorkDir& dir, const std::string& what);

// Total of a per-robot status counter over every robot that has a status.
struct FleetCounters {
  std::size_t with_status = 0;
  std::size_t active = 0;  // state "active" in the newest status
  std::uint64_t invalid_samples = 0;
  std::uint64_t stale_events = 0;
  std::uint64_t overruns = 0;         // loop-wide: the max over statuses
  std::uint64_t skipped_slots = 0;    // loop-wide
  std::uint64_t deadline_missed = 0;  // DDS requested deadline, service side (loop-wide)
  std::uint64_t cycles = 0;
  std::uint64_t stale_now = 0;  // robots whose newest status says sonar or pose stale
};
[[nodiscard]] FleetCounters fleet_counters(Fleet& fleet);

}  // namespace fuzzynav::bench
