// scale: N robots (keyed instances from robot-role transports) at 20 Hz against one daemon
// at 20 Hz; N doubles from start_robots up to --linear-from, then grows by --step-robots,
// until a window of S seconds (30 s in the full run) is not clean: an overrun, a stale
// verdict, a DDS deadline miss or a lost command. The largest clean N, the daemon's CPU per
// robot (utime + stime over the window /
// N), the load generator's own CPU and lateness, and where the CPU went per thread.
// memory: the daemon's VmRSS idle, and with N robots (the largest the scale run allows).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "tests/bench/latency/daemon_timing.hpp"
#include "tests/bench/latency/modes.hpp"
#include "tests/bench/latency/ticker.hpp"

namespace fuzzynav::bench {

namespace {

constexpr double kRobotRateHz = 20.0;
constexpr std::size_t kTargetRobots = 1000;

// Fast DDS' default resource limits hold 10 instances per endpoint: with the shipped profiles
// the daemon serves 10 robots at most. Unless --shipped-qos, every endpoint (daemon and bench)
// gets room for max_robots instances.
DaemonSettings fleet_daemon(const BenchOptions& options, const WorkDir& dir, std::size_t max_robots,
                            Report& report) {
  DaemonSettings ds;
  if (options.backend == "fastdds" && !options.shipped_qos) {
    ds.fastdds_profiles = derived_fastdds_profiles(dir, false, max_robots, options.no_dds_deadline);
    report.notes.push_back(
        "Fast DDS profiles: the shipped config/qos/fastdds_profiles.xml with resourceLimitsQos "
        "max_instances = " +
        std::to_string(max_robots) + " on every endpoint" +
        (options.no_dds_deadline
             ? std::string(", DEADLINE QoS removed (--no-dds-deadline: Fast DDS 2.9 walks "
                           "every instance for the next deadline on each sample)")
             : std::string()));
  }
  ds.period_s = 1.0 / kRobotRateHz;
  ds.budget_s = 0.8 * ds.period_s;
  ds.max_robots = max_robots;
  ds.status_rate_hz = 0.5;  // statuses are only read for their counters
  ds.fifo_priority = can_use_fifo(options.priority) ? options.priority : 0;
  return ds;
}

// As in e2e: every thread of the bench and the daemon SCHED_FIFO (below the control thread),
// so that a deadline miss is the daemon's and not the share the compilers beside it leave.
// Kernel RT throttling (95 %) still leaves the rest of the machine a little air.
class FifoTree {
 public:
  FifoTree(const BenchOptions& options, Report& report)
      : priority_(options.dds_priority < 0 ? kDdsPriority : options.dds_priority),
        applied_(enter_fifo(priority_)) {
    report.notes.push_back(applied_
                               ? "every thread of the bench and of fuzzynavd ran SCHED_FIFO " +
                                     std::to_string(priority_) + ", the daemon's control thread " +
                                     std::to_string(options.priority)
                               : "bench and daemon ran SCHED_OTHER (but the control thread)");
  }
  ~FifoTree() {
    if (applied_) {
      leave_fifo();
    }
  }
  FifoTree(const FifoTree&) = delete;
  FifoTree& operator=(const FifoTree&) = delete;

 private:
  static constexpr int kDdsPriority = 70;
  int priority_;
  bool applied_;
};

struct Window {
  std::size_t robots = 0;
  double seconds = 0.0;
  std::size_t active_at_start = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped = 0;
  std::uint64_t stale_events = 0;
  std::uint64_t invalid = 0;
  std::uint64_t dds_deadline = 0;
  double cpu_s = 0.0;
  std::int64_t rss_kb = 0;
  std::int64_t hwm_kb = 0;
  std::uint64_t late_ticks = 0;
  std::uint64_t unqueued = 0;
  std::uint64_t commands = 0;       // received in the window
  std::uint64_t commands_sent = 0;  // numbered by the daemon in the window
  // Commands the daemon sent in the window that never arrived: a lower bound (the received
  // count covers a little more than the window), so a positive figure is a certain loss.
  std::uint64_t lost_commands = 0;
  double bench_cpu_s = 0.0;
  std::map<std::string, double> daemon_threads_s;  // CPU seconds per thread name in the window
  std::map<std::string, double> bench_threads_s;
  [[nodiscard]] bool clean() const {
    return overruns == 0 && skipped == 0 && stale_events == 0 && dds_deadline == 0 &&
           lost_commands == 0 && active_at_start == robots;
  }
  // Why a window is not clean ("clean" when it is).
  [[nodiscard]] std::string verdict() const {
    std::string why;
    const auto add = [&](bool bad, const char* what) {
      if (bad) {
        why += (why.empty() ? "" : ", ") + std::string(what);
      }
    };
    add(active_at_start != robots, "not all active");
    add(overruns > 0 || skipped > 0, "overrun");
    add(stale_events > 0, "stale");
    add(dds_deadline > 0, "DDS deadline missed");
    add(lost_commands > 0, "commands lost");
    return why.empty() ? "clean" : why;
  }
  [[nodiscard]] double cpu_percent_per_robot() const {
    return robots == 0 ? 0.0 : 100.0 * cpu_s / seconds / static_cast<double>(robots);
  }
};

std::map<std::string, double> thread_cpu_delta(const std::map<std::string, double>& before,
                                               const std::map<std::string, double>& after) {
  std::map<std::string, double> d;
  for (const auto& [name, s] : after) {
    const auto it = before.find(name);
    d[name] = s - (it == before.end() ? 0.0 : it->second);
  }
  return d;
}

// "name 41.2 %, name 12.0 %, ..." (largest first, those >= 0.5 % of a core).
std::string thread_split(const std::map<std::string, double>& threads, double seconds) {
  std::vector<std::pair<double, std::string>> v;
  for (const auto& [name, s] : threads) {
    v.emplace_back(s, name);
  }
  std::sort(v.rbegin(), v.rend());
  std::string out;
  for (const auto& [s, name] : v) {
    const double pct = 100.0 * s / std::max(seconds, 1e-9);
    if (pct < 0.5) {
      continue;
    }
    if (!out.empty()) {
      out += ", ";
    }
    out += name;
    out += ' ';
    out += fmt_num(pct, 1);
    out += " %";
  }
  return out.empty() ? "(all below 0.5 %)" : out;
}

// The first n robots of `fleet` publish at 20 Hz; after all are active, counters are taken
// over `seconds`.
Window run_window(DaemonRun& daemon, Fleet& fleet, std::size_t first_new, std::size_t n,
                  double seconds) {
  Window w;
  w.robots = n;
  // Goals are reliable and transient local: one per robot, before its first inputs.
  fleet.publish_goals(first_new, n);
  std::atomic<std::uint64_t> unqueued{0};
  const auto period_ns = static_cast<std::int64_t>(1e9 / kRobotRateHz);
  // One clock per shard, their slots spread over the period: shard k publishes its robots
  // at k / K of the period, so the daemon sees a steady stream rather than one burst.
  std::vector<std::unique_ptr<Ticker>> tickers;
  const std::size_t shards = std::min(fleet.shard_count(), fleet.shard_of(n - 1) + 1);
  for (std::size_t k = 0; k < shards; ++k) {
    const std::size_t first = fleet.shard_first(k);
    const std::size_t end = std::min(n, fleet.shard_end(k));
    tickers.push_back(std::make_unique<Ticker>(
        kRobotRateHz, 0,
        [&fleet, &unqueued, first, end, period_ns](std::int64_t slot_ns) {
          for (std::size_t i = first; i < end; ++i) {
            if (fleet.publish_inputs(i, slot_ns + period_ns) == 0) {
              unqueued.fetch_add(1);
            }
          }
        },
        static_cast<std::int64_t>(k) * period_ns / static_cast<std::int64_t>(shards)));
  }
  const auto late_ticks = [&] {
    std::uint64_t late = 0;
    for (const auto& t : tickers) {
      late += t->late_ticks();
    }
    return late;
  };
  const std::int64_t active_by = monotonic_ns() + 20'000'000'000;
  FleetCounters c = fleet_counters(fleet);
  while (monotonic_ns() < active_by && !g_stop_requested.load()) {
    c = fleet_counters(fleet);
    std::size_t active = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto* s = fleet.status(i);
      active += (s != nullptr && s->state == std::string_view("active")) ? 1 : 0;
    }
    w.active_at_start = active;
    if (active == n) {
      break;
    }
    sleep_interruptible(0.2);
  }
  sleep_interruptible(2.5);  // statuses at 0.5 Hz: one full round after activation
  const FleetCounters before = fleet_counters(fleet);
  const ProcSample p0 = proc_sample(daemon.pid());
  const ProcSample b0 = proc_sample(getpid());
  const auto dt0 = thread_cpu_s(daemon.pid());
  const auto bt0 = thread_cpu_s(getpid());
  const std::uint64_t late0 = late_ticks();
  const std::uint64_t unq0 = unqueued.load();
  const std::uint64_t cmd0 = fleet.commands_received();
  const std::uint64_t seq0 = fleet.command_seq_sum(n);
  const std::int64_t t0 = monotonic_ns();
  sleep_interruptible(seconds);
  const std::uint64_t seq1 = fleet.command_seq_sum(n);
  const ProcSample p1 = proc_sample(daemon.pid());
  const ProcSample b1 = proc_sample(getpid());
  w.daemon_threads_s = thread_cpu_delta(dt0, thread_cpu_s(daemon.pid()));
  w.bench_threads_s = thread_cpu_delta(bt0, thread_cpu_s(getpid()));
  w.seconds = static_cast<double>(monotonic_ns() - t0) / 1e9;
  w.commands = fleet.commands_received() - cmd0;
  // Received is counted from before the first seq reading to after the second: it holds every
  // command numbered in between, and perhaps a few more.
  w.commands_sent = seq1 - seq0;
  w.lost_commands = w.commands_sent > w.commands ? w.commands_sent - w.commands : 0;
  w.late_ticks = late_ticks() - late0;
  w.unqueued = unqueued.load() - unq0;
  w.bench_cpu_s = b1.cpu_s - b0.cpu_s;
  sleep_interruptible(2.5);  // the statuses that cover the window's end
  const FleetCounters after = fleet_counters(fleet);
  for (auto& t : tickers) {
    t->stop();
  }
  w.overruns = after.overruns - before.overruns;
  w.skipped = after.skipped_slots - before.skipped_slots;
  w.stale_events = after.stale_events - before.stale_events;
  w.invalid = after.invalid_samples - before.invalid_samples;
  w.dds_deadline = after.deadline_missed - before.deadline_missed;
  w.cpu_s = p1.cpu_s - p0.cpu_s;
  w.rss_kb = p1.rss_kb;
  w.hwm_kb = p1.hwm_kb;
  return w;
}

std::vector<std::string> window_row(const Window& w) {
  return {std::to_string(w.robots),
          std::to_string(w.active_at_start),
          std::to_string(w.overruns),
          std::to_string(w.skipped),
          std::to_string(w.stale_events),
          std::to_string(w.dds_deadline),
          fmt_num(100.0 * w.cpu_s / std::max(w.seconds, 1e-9), 1),
          fmt_num(w.cpu_percent_per_robot(), 3),
          std::to_string(w.rss_kb),
          std::to_string(w.commands) + " / " + std::to_string(w.commands_sent),
          std::to_string(w.lost_commands),
          fmt_num(100.0 * w.bench_cpu_s / std::max(w.seconds, 1e-9), 1),
          std::to_string(w.late_ticks) + " / " + std::to_string(w.unqueued),
          w.verdict()};
}

const std::vector<std::string> kWindowHeader = {"robots",
                                                "active",
                                                "overruns",
                                                "skipped",
                                                "stale",
                                                "DDS deadline",
                                                "daemon CPU %",
                                                "CPU % per robot",
                                                "RSS (kB)",
                                                "commands recv / sent",
                                                "commands lost",
                                                "bench CPU %",
                                                "bench late ticks / unqueued",
                                                "verdict"};

Json window_json(const Window& w) {
  Json j = Json::object();
  j["robots"] = static_cast<std::uint64_t>(w.robots);
  j["seconds"] = w.seconds;
  j["active_at_start"] = static_cast<std::uint64_t>(w.active_at_start);
  j["overruns"] = w.overruns;
  j["skipped_slots"] = w.skipped;
  j["stale_events"] = w.stale_events;
  j["invalid_samples"] = w.invalid;
  j["dds_deadline_missed"] = w.dds_deadline;
  j["commands_received"] = w.commands;
  j["commands_sent"] = w.commands_sent;
  j["commands_lost"] = w.lost_commands;
  j["daemon_cpu_s"] = w.cpu_s;
  j["cpu_percent_per_robot"] = w.cpu_percent_per_robot();
  j["rss_kb"] = w.rss_kb;
  j["hwm_kb"] = w.hwm_kb;
  j["commands_received"] = w.commands;
  j["bench_cpu_s"] = w.bench_cpu_s;
  Json dt = Json::object();
  for (const auto& [name, sec] : w.daemon_threads_s) {
    dt[name] = sec;
  }
  j["daemon_thread_cpu_s"] = dt;
  Json bt = Json::object();
  for (const auto& [name, sec] : w.bench_threads_s) {
    bt[name] = sec;
  }
  j["bench_thread_cpu_s"] = bt;
  j["bench_late_ticks"] = w.late_ticks;
  j["bench_unqueued"] = w.unqueued;
  j["clean"] = w.clean();
  return j;
}

}  // namespace

Report run_scale(const BenchOptions& options) {
  Report report;
  report.mode = "scale";
  WorkDir dir(options.work_dir, "scale");
  const FifoTree fifo(options, report);
  const std::size_t max_n = options.max_robots;
  DaemonRun daemon(options, fleet_daemon(options, dir, max_n, report), dir, "scale");
  Fleet fleet(daemon.config_path(), options.backend, max_n, options.readings, "scale",
              options.robots_per_shard);
  require_discovery(fleet, daemon, dir, "scale");
  Table t;
  t.title = "scale: robots at 20 Hz, daemon at 20 Hz, " + options.backend + ", " +
            fmt_num(options.seconds, 0) + " s per step";
  t.header = kWindowHeader;
  Json steps = Json::array();
  std::size_t largest_clean = 0;
  double cpu_per_robot = std::nan("");
  bool limited_by_bench = false;
  std::size_t previous = 0;
  // Doubling up to linear_from, then steps of step_robots, the last step max_n itself.
  const auto next_n = [&](std::size_t n) {
    const std::size_t grown =
        (n >= options.linear_from && options.step_robots > 0) ? n + options.step_robots : n * 2;
    return grown > max_n && n < max_n ? max_n : grown;
  };
  Window last_clean;
  int retries = 0;
  for (std::size_t n = std::min(options.start_robots, max_n); n <= max_n && !g_stop_requested;
       n = next_n(n)) {
    std::printf("scale: %zu robots ...\n", n);
    std::fflush(stdout);
    Window w = run_window(daemon, fleet, previous, n, options.seconds);
    previous = n;
    t.rows.push_back(window_row(w));
    steps.push(window_json(w));
    // One window decides (--attempts 1, the default). With --attempts K a failed step gets
    // up to K-1 more windows; every window is in the table and each retry is named in the
    // notes, so a figure that needed one says so.
    for (int attempt = 1; !w.clean() && attempt < options.attempts && !g_stop_requested;
         ++attempt) {
      std::printf("scale: %zu robots again (attempt %d)\n", n, attempt + 1);
      std::fflush(stdout);
      report.notes.push_back("retry: " + std::to_string(n) + " robots, window " +
                             std::to_string(attempt + 1) + " after " + w.verdict());
      ++retries;
      w = run_window(daemon, fleet, n, n, options.seconds);
      t.rows.push_back(window_row(w));
      steps.push(window_json(w));
    }
    if (!w.clean()) {
      limited_by_bench = w.late_ticks > 0 || w.unqueued > 0;
      report.notes.push_back("failing step (" + std::to_string(n) +
                             " robots), CPU per thread, "
                             "fuzzynavd: " +
                             thread_split(w.daemon_threads_s, w.seconds) +
                             "; bench: " + thread_split(w.bench_threads_s, w.seconds));
      break;
    }
    largest_clean = n;
    last_clean = w;
    cpu_per_robot = w.cpu_percent_per_robot();
    if (n == max_n) {
      report.notes.push_back("reached robots.max_robots (" + std::to_string(max_n) +
                             ", the daemon's configured bound) without a miss");
      break;
    }
  }
  (void)daemon.stop();
  report.tables.push_back(t);
  if (largest_clean > 0) {
    report.notes.push_back(
        "largest clean step (" + std::to_string(largest_clean) +
        " robots), CPU per thread, fuzzynavd: " +
        thread_split(last_clean.daemon_threads_s, last_clean.seconds) +
        "; bench: " + thread_split(last_clean.bench_threads_s, last_clean.seconds));
  }
  report.notes.push_back("load generator: " + std::to_string(fleet.shard_count()) +
                         " robot-role participant(s) of " +
                         std::to_string(fleet.shard_end(0) - fleet.shard_first(0)) +
                         " robots, one publishing clock each, phases spread over the period");
  const bool met = largest_clean >= kTargetRobots;
  report.targets_met = met;
  report.notes.push_back(
      "largest clean N (one window with 0 overruns, 0 stale verdicts, 0 DDS deadline misses, "
      "no command lost" +
      (retries > 0 ? ", after " + std::to_string(retries) + " retried window(s)" : std::string()) +
      "): " + std::to_string(largest_clean) + " (target >= 1000: " + (met ? "met" : "NOT met") +
      "), daemon CPU per robot " + fmt_num(cpu_per_robot, 3) + " % of one core");
  if (limited_by_bench) {
    report.notes.push_back(
        "the failing step also had late or unqueued publications on the "
        "bench side: the load generator shares the machine with the daemon");
  }
  Json& j = report.json;
  j["mode"] = "scale";
  j["backend"] = options.backend;
  j["rate_hz"] = kRobotRateHz;
  j["seconds_per_step"] = options.seconds;
  j["largest_clean_robots"] = static_cast<std::uint64_t>(largest_clean);
  j["retried_windows"] = static_cast<std::int64_t>(retries);
  j["cpu_percent_per_robot"] = cpu_per_robot;
  j["target_robots"] = static_cast<std::uint64_t>(kTargetRobots);
  j["target_met"] = met;
  j["steps"] = steps;
  return report;
}

Report run_memory(const BenchOptions& options) {
  Report report;
  report.mode = "memory";
  WorkDir dir(options.work_dir, "memory");
  const FifoTree fifo(options, report);
  const std::size_t n = options.max_robots;
  DaemonRun daemon(options, fleet_daemon(options, dir, n, report), dir, "memory");
  Fleet fleet(daemon.config_path(), options.backend, n, options.readings, "memory",
              options.robots_per_shard);
  require_discovery(fleet, daemon, dir, "memory");
  sleep_interruptible(2.0);  // idle: discovered, no robot yet
  const ProcSample idle = proc_sample(daemon.pid());
  const Window w = run_window(daemon, fleet, 0, n, options.seconds);
  (void)daemon.stop();
  Table t;
  t.title =
      "daemon memory, " + options.backend + " (robots.max_robots = " + std::to_string(n) + ")";
  t.header = {"state", "VmRSS (kB)", "VmHWM (kB)"};
  t.rows.push_back(
      {"idle (discovered, no robot)", std::to_string(idle.rss_kb), std::to_string(idle.hwm_kb)});
  t.rows.push_back(
      {std::to_string(n) + " robots at 20 Hz", std::to_string(w.rss_kb), std::to_string(w.hwm_kb)});
  report.tables.push_back(t);
  Table wt;
  wt.title = "the window the figure was taken in";
  wt.header = kWindowHeader;
  wt.rows.push_back(window_row(w));
  report.tables.push_back(wt);
  report.notes.push_back("RSS per robot: " +
                         fmt_num(static_cast<double>(w.rss_kb - idle.rss_kb) /
                                     static_cast<double>(std::max<std::size_t>(n, 1)),
                                 1) +
                         " kB");
  Json& j = report.json;
  j["mode"] = "memory";
  j["backend"] = options.backend;
  j["robots"] = static_cast<std::uint64_t>(n);
  j["idle_rss_kb"] = idle.rss_kb;
  j["idle_hwm_kb"] = idle.hwm_kb;
  j["loaded_rss_kb"] = w.rss_kb;
  j["loaded_hwm_kb"] = w.hwm_kb;
  j["window"] = window_json(w);
  return report;
}

}  // namespace fuzzynav::bench
