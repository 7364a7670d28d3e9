// e2e: reaction latency, a sonar scan published by the robot -> the command echoing its seq
// (CommandSample.sonar_seq) received by the robot, timed by the robot's own clock (send time
// vs the receive stamp its transport puts on the command). Per backend and transport (Fast
// DDS: UDP and shared memory; Cyclone DDS: UDP), three paths in the same run:
//  - raw: a second process of this tool (`pong`) echoes each scan from its DDS reader's
//    listener with a SteeringCommand: the floor set by the middleware alone;
//  - periodic: fuzzynavd with loop.trigger periodic (the reaction waits for the next slot: a
//    random delay before each scan spreads the phase);
//  - event: fuzzynavd with loop.trigger event (a cycle starts when a scan arrives).
// The raw echo and the event-triggered daemon run side by side and are probed alternately, scan
// by scan, so that both see the same machine load; the periodic daemon runs after them.
// Target: event p99 <= raw p99 + 30 us, with at most 0.1 % of either path's probes lost.
// --repeat N (default 5): every setup is measured N times (repeat 1 of every setup, then
// repeat 2, ...; raw and event of one setup always in the same run). The tables have one row
// per run; the verdict table adds per setup a verdict row: the median of the N runs' margins
// (event p99 - raw p99) beside their spread, met only when that median is within 30 us AND no
// run lost more than 0.1 % (losses count, never dropped). A run without a margin (NaN: a path
// measured nothing) counts as +infinity. Each path gets a fresh DDS domain, the 9 ids from
// --domain (or the pid's range) taken in turn.
// Fleet load (--fleet-robots N, default 500; 0: no such row; --fleet-rate-hz R, default 20):
// in every setup, once per repeat right after its raw/event pair, an event-mode daemon (the
// event path's settings, robots.max_robots N + 4; Fast DDS: every endpoint's instance limit
// raised as far, the probe's included; loop.period_s 1/R, as a daemon serving robots at R Hz
// is set) serves N other robots publishing pose + sonar at R Hz with goals (a process of its
// own, `fuzzynav-bench fleet`, SCHED_FIFO 10 below the measuring priority, on the client's CPUs,
// its clock spreading the robots over 10 slices of the period), while the probing robot
// measures with the event path's probe code (same loss and overtaken counting). Before
// probing, the fleet's robots must be Active in the daemon's statuses (up to 20 s); the row reports
// how many were, before and after, and the fleet clock's health (slices run / late / skipped, pairs
// not queued, the rate reached). Its reference is the raw echo p99 of the same setup and run,
// measured without the fleet: the fleet verdict row is the median over the repeats of (fleet
// event p99 - raw p99) with its spread, against the same 30 us target, with the same 0.1 %
// loss rule and every fleet robot Active in every run. It is a separate verdict line and
// counts in targets_met like the event one (the issue asks the daemon to hold the target
// under a fleet's load, not only to show the figure); the clock's health is shown, not judged.
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string_view>
#include <thread>

#include "tests/bench/latency/modes.hpp"
#include "tests/bench/latency/pong.hpp"

namespace fuzzynav::bench {

namespace transport = server::transport;

namespace {

constexpr double kTargetMarginUs = 30.0;
constexpr double kMaxLostFraction = 0.001;      // 0.1 % of the measured probes
constexpr std::size_t kWarmup = 100;            // at most; a short run warms up on a fifth
constexpr std::int64_t kPeriodNs = 10'000'000;  // the daemon's period (event: its watchdog)
constexpr int kDdsPriority = 70;
constexpr std::int64_t kEchoTimeoutNs = 4 * kPeriodNs + 200'000'000;  // a probe's echo, at most
// The raw echo's topics (<prefix>/sonar, <prefix>/cmd): beside the daemon's on one domain.
constexpr const char* kRawPrefix =
    "fuzzynav_raw";  // below a soak's 75: a soak beside it keeps its inputs flowing

// Affinity policy, the same for the raw echo and fuzzynavd: the responder process (pong or
// daemon, every thread of it) on the last CPU, this client (its DDS threads and the measuring
// thread) on the others. Both directions of the wire then cross CPUs alike, and what the
// daemon adds (listener -> control thread -> writer) stays on the responder's CPU, as it would
// on a host that gives the daemon its own core. FUZZYNAV_E2E_PIN=0 in the environment: no
// pinning (every thread floats, as before).
class CpuPlan {
 public:
  CpuPlan() {
    const char* env = std::getenv("FUZZYNAV_E2E_PIN");
    if ((env != nullptr && std::string_view(env) == "0") ||
        sched_getaffinity(0, sizeof(original_), &original_) != 0 || CPU_COUNT(&original_) < 2) {
      return;
    }
    int last = -1;
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      if (CPU_ISSET(c, &original_)) {
        last = c;
      }
    }
    CPU_ZERO(&responder_);
    CPU_SET(last, &responder_);
    client_ = original_;
    CPU_CLR(last, &client_);
    responder_cpu_ = last;
  }
  [[nodiscard]] bool active() const noexcept { return responder_cpu_ >= 0; }
  [[nodiscard]] int responder_cpu() const noexcept { return responder_cpu_; }
  // The calling thread (and so whatever it forks or creates next) on the responder's CPU.
  void for_responder() const noexcept { apply(responder_); }
  void for_client() const noexcept { apply(client_); }
  void restore() const noexcept { apply(original_); }

 private:
  void apply(const cpu_set_t& set) const noexcept {
    if (active()) {
      (void)sched_setaffinity(0, sizeof(set), &set);
    }
  }
  cpu_set_t original_{};
  cpu_set_t responder_{};
  cpu_set_t client_{};
  int responder_cpu_ = -1;
};

struct Setup {
  std::string backend;
  std::string transport;  // udp | shm
  std::string qos_file;   // Fast DDS profiles or the Cyclone config
};

struct PathResult {
  std::string name;
  Distribution latency;
  // The split at the responder's own stamp (CommandSample.stamp_ns, CLOCK_MONOTONIC of this
  // host): the pong stamps in its reader listener, fuzzynavd at the control cycle's wake-up.
  // forward: scan sent -> responder stamp; back: responder stamp -> command received.
  Distribution forward;
  Distribution back;
  // Probes whose echo never came: none within the echo timeout (or the publish was refused),
  // or the command that came echoed a later scan. Both stand in `latency` at the echo timeout
  // (a censored sample, so they push the percentiles up), and a row with more than
  // kMaxLostFraction of them meets no target.
  std::uint64_t lost = 0;
  std::uint64_t overtaken = 0;
  std::uint64_t attempted = 0;
  [[nodiscard]] double lost_fraction() const noexcept {
    return attempted == 0 ? 1.0
                          : static_cast<double>(lost + overtaken) / static_cast<double>(attempted);
  }
  std::string error;
};

constexpr const char* kFleetPath = "fuzzynavd event, fleet load";
constexpr std::size_t kFleetSlices = 10;  // the fleet's period in slices (phases spread)
constexpr double kFleetActiveTimeoutS = 20.0;
constexpr int kFleetPriorityBelow = 10;  // the fleet process: SCHED_FIFO this far below

// The fleet-load row of one run: the event-mode probe while the fleet publishes.
struct FleetRun {
  PathResult probe;
  std::size_t robots = 0;
  std::size_t active = 0;        // fleet robots Active (newest status) when the probing began
  std::size_t active_after = 0;  // ... when it ended
  // The fleet's clock over the probing: slices run, slices late (the next one already due
  // when a slice's publications were done), slots skipped, robots' pose + sonar pairs that
  // could not be queued within their slice, and the rate the robots reached (Hz per robot).
  std::uint64_t ticks = 0;
  std::uint64_t late_ticks = 0;
  std::uint64_t skipped_slots = 0;
  std::uint64_t unqueued = 0;
  double rate_hz = 0.0;
  [[nodiscard]] bool all_active() const noexcept { return robots > 0 && active == robots; }
};

// One run of one setup: raw, periodic and event, in that order; the fleet row beside them.
struct SetupRun {
  std::vector<PathResult> paths;
  std::optional<FleetRun> fleet;
};

// DDS domain ids of one e2e invocation (auto_domain gives each pid 9 of them).
constexpr int kDomains = 9;

// `forget`: drop Fast DDS' loaded profiles first (only while no participant of ours is alive).
transport::TransportOptions client_options(const Setup& s, int domain, bool forget = true,
                                           const std::string& prefix = "fuzzynav") {
#ifdef FUZZYNAV_BENCH_HAVE_FASTDDS
  if (s.backend == "fastdds" && forget) {
    forget_fastdds_profiles();  // this setup's profile file must be the one in effect
  }
#endif
  transport::TransportOptions o;
  o.backend = s.backend;
  o.domain_id = domain;
  o.qos_file = s.qos_file;
  o.role = transport::Role::kRobot;
  o.participant_name = "fuzzynav_bench_e2e_robot";
  o.topic_prefix = prefix;
  o.max_robots = 4;
  return o;
}

// One path's client side, one scan at a time: publish, wait for the command that echoes it.
// `spread_ns` > 0 adds a uniform random delay before each scan (periodic mode: the scan's
// phase within the period).
class Prober {
 public:
  Prober(transport::Transport& t, std::string name, std::uint32_t readings, std::int64_t spread_ns,
         bool daemon)
      : t_(t),
        spread_ns_(spread_ns),
        daemon_(daemon),
        rng_(42),
        phase_(0, std::max<std::int64_t>(spread_ns, 1) - 1) {
    r_.name = std::move(name);
    scan_.robot_id.assign(kRobot);
    const std::uint32_t n = std::min<std::uint32_t>(readings, core::kMaxReadings);
    for (std::uint32_t k = 0; k < n; ++k) {
      scan_.readings[k] = {
          -3.14159 + 6.28318 * (k + 0.5) / n, 0.0, 0.0, 1.5 + 0.5 * (k % 3), 0.05, 5.0, 0.26, true};
    }
    scan_.reading_count = n;
    scan_.received_count = n;
    pose_.robot_id.assign(kRobot);
    if (daemon_) {
      transport::GoalSample g;
      g.robot_id.assign(kRobot);
      g.seq = 1;
      g.goal = {1000.0, 5.0, 0.5, true};
      (void)t_.outbox().publish(g);
      publish_pose();
    }
  }

  // Scan number k (from 0); `record` false: warm-up.
  void probe(std::size_t k, bool record) {
    if (daemon_ && k % 10 == 0) {
      publish_pose();  // the pose stays fresh; never in the outbox with a measured scan
    }
    if (spread_ns_ > 0) {
      sleep_until_ns(monotonic_ns() + phase_(rng_));
    }
    scan_.seq = k + 1;
    const std::int64_t sent = monotonic_ns();
    scan_.stamp_ns = sent;
    r_.attempted += record ? 1 : 0;
    if (!t_.outbox().publish(scan_)) {
      lose(record, r_.lost);
      return;
    }
    const std::int64_t give_up = sent + kEchoTimeoutNs;
    while (monotonic_ns() < give_up && !g_stop_requested.load()) {
      if (!slot_) {
        slot_ = t_.inbox().robots().find(kRobot);
      }
      const transport::CommandSample* c = slot_ ? t_.inbox().latest_command(*slot_) : nullptr;
      if (c != nullptr && c->sonar_seq > scan_.seq) {
        lose(record, r_.overtaken);
        return;
      }
      if (c != nullptr && c->sonar_seq == scan_.seq) {
        if (record) {
          r_.latency.add(c->receive_ns - sent);
          r_.forward.add(c->stamp_ns - sent);
          r_.back.add(c->receive_ns - c->stamp_ns);
        }
        return;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(10));
    }
    lose(record, r_.lost);
  }

  [[nodiscard]] PathResult& result() noexcept { return r_; }

 private:
  static constexpr const char* kRobot = "bench_e2e";

  // A measured probe without its echo: counted, and in the latency at the echo timeout.
  void lose(bool record, std::uint64_t& counter) {
    if (record) {
      ++counter;
      r_.latency.add(kEchoTimeoutNs);
    }
  }

  void publish_pose() {
    ++pose_.seq;
    pose_.stamp_ns = monotonic_ns();
    (void)t_.outbox().publish(pose_);
    for (int i = 0; i < 200 && !t_.outbox().empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
  }

  transport::Transport& t_;
  std::int64_t spread_ns_;
  bool daemon_;
  PathResult r_;
  transport::SonarSample scan_;
  transport::PoseSample pose_;
  std::optional<std::size_t> slot_;
  std::mt19937_64 rng_;
  std::uniform_int_distribution<std::int64_t> phase_;
};

std::size_t warmup_of(std::size_t samples) {
  return std::min(kWarmup, samples / 5);
}

PathResult measure(transport::Transport& t, const std::string& name, std::size_t samples,
                   std::uint32_t readings, std::int64_t spread_ns, bool daemon) {
  Prober p(t, name, readings, spread_ns, daemon);
  const std::size_t warmup = warmup_of(samples);
  for (std::size_t k = 0; k < samples + warmup && !g_stop_requested.load(); ++k) {
    p.probe(k, k >= warmup);
  }
  return std::move(p.result());
}

bool wait_matched(transport::Transport& t, double timeout_s) {
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (monotonic_ns() < end && !g_stop_requested.load()) {
    if (t.matched(transport::Topic::kSonar) > 0 && t.matched(transport::Topic::kCommand) > 0) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Puts the calling thread back on its original CPUs on every way out.
struct AffinityRestore {
  const CpuPlan& cpus;
  ~AffinityRestore() { cpus.restore(); }
};

DaemonSettings daemon_settings(const BenchOptions& options, const Setup& s,
                               const std::string& trigger) {
  DaemonSettings ds;
  ds.period_s = static_cast<double>(kPeriodNs) / 1e9;
  ds.budget_s = 0.8 * ds.period_s;
  ds.max_robots = 4;
  ds.status_rate_hz = 1.0;
  ds.fifo_priority = can_use_fifo(options.priority) ? options.priority : 0;
  ds.mlockall = ds.fifo_priority > 0;
  ds.fastdds_profiles = s.backend == "fastdds" ? s.qos_file : "";
  if (trigger == "event") {
    ds.trigger = "event";
  }
  return ds;
}

std::string daemon_error(DaemonRun& daemon, const std::string& trigger) {
  return !daemon.running() ? "fuzzynavd exited at start (" + trigger +
                                 " mode unsupported by this build?): " + daemon.log().substr(0, 300)
                           : "fuzzynavd not discovered within 20 s";
}

// The raw echo and the event-triggered daemon at once, on one domain (the pong on topics
// fuzzynav_raw/*), probed alternately scan by scan (the order flips every scan): whatever
// load the machine has meanwhile hits both paths alike.
std::pair<PathResult, PathResult> run_raw_and_event(const BenchOptions& options, const Setup& s,
                                                    const WorkDir& dir, int domain,
                                                    const CpuPlan& cpus, const std::string& tag) {
  const AffinityRestore restore{cpus};
  std::pair<PathResult, PathResult> out;
  out.first.name = "raw DDS echo";
  out.second.name = "fuzzynavd event";
  BenchOptions o = options;
  o.backend = s.backend;
  o.domain_id = domain;
  cpus.for_responder();
  testing::ChildProcess pong(
      {self_dir() + "/fuzzynav-bench", "pong", "--backend", s.backend, "--qos", s.qos_file,
       "--domain", std::to_string(domain), "--prefix", kRawPrefix},
      testing::logs_at(dir.file("pong_" + tag)));
  DaemonRun daemon(o, daemon_settings(options, s, "event"), dir, "e2e_" + tag + "_event");
  cpus.for_client();
  auto to_daemon = transport::make_transport(client_options(s, domain));
  auto to_pong = transport::make_transport(client_options(s, domain, false, kRawPrefix));
  to_daemon->start();
  to_pong->start();
  const bool daemon_ok = wait_matched(*to_daemon, 20.0);
  const bool pong_ok = wait_matched(*to_pong, 20.0);
  if (daemon_ok && pong_ok) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // both directions matched
    Prober raw(*to_pong, out.first.name, options.readings, 0, false);
    Prober event(*to_daemon, out.second.name, options.readings, 0, true);
    const std::size_t warmup = warmup_of(options.samples);
    for (std::size_t k = 0; k < options.samples + warmup && !g_stop_requested.load(); ++k) {
      Prober& first = k % 2 == 0 ? raw : event;
      Prober& second = k % 2 == 0 ? event : raw;
      first.probe(k, k >= warmup);
      second.probe(k, k >= warmup);
    }
    out.first = std::move(raw.result());
    out.second = std::move(event.result());
  }
  if (!pong_ok) {
    out.first.error = "the pong process was not discovered (log: " + dir.file("pong_*") + ")";
  }
  if (!daemon_ok) {
    out.second.error = daemon_error(daemon, "event");
  }
  to_pong->stop();
  to_daemon->stop();
  pong.kill_group();
  (void)daemon.stop();
  return out;
}

// The event-mode daemon (room for the fleet, the probe and a few more) serving a fleet of
// --fleet-robots robots at --fleet-rate-hz, while the probing robot measures as the event path
// does. The fleet is a process of its own (`fuzzynav-bench fleet`, SCHED_OTHER, on the client's
// CPUs): see mode_fleet.cpp for why it must not share the probe's process or priority.
// Everything it starts stops on every way out; a failure is the row's error, not the run's.
FleetRun run_fleet_event(const BenchOptions& options, const Setup& s, const WorkDir& dir,
                         int domain, const CpuPlan& cpus, const std::string& tag,
                         int fleet_priority) {
  FleetRun out;
  out.probe.name = kFleetPath;
  const std::size_t n = options.fleet_robots;
  out.robots = n;
  const std::size_t slots = n + 4;
  try {
    const AffinityRestore restore{cpus};
    // Fast DDS' default resource limits hold 10 instances: every endpoint gets room for all.
    Setup fs = s;
    if (s.backend == "fastdds") {
      fs.qos_file = derived_fastdds_profiles(dir, s.transport == "udp", slots);
    }
    BenchOptions o = options;
    o.backend = s.backend;
    o.domain_id = domain;
    DaemonSettings ds = daemon_settings(options, fs, "event");
    ds.max_robots = slots;
    // The watchdog period of a daemon serving robots at R Hz is 1/R (as the scale mode sets it):
    // with the event path's 10 ms, every fleet robot would be stepped and commanded 5 times
    // per scan at 20 Hz, a load no deployment of such a fleet has.
    ds.period_s = 1.0 / options.fleet_rate_hz;
    ds.budget_s = 0.8 * ds.period_s;
    cpus.for_responder();
    DaemonRun daemon(o, ds, dir, "e2e_" + tag + "_fleet");
    // The fleet on the client's CPUs: tried on every CPU, it took the daemon's idle time
    // at the price of the daemon's latency (p99 12.9 ms against 1.3 ms) and still stalled.
    cpus.for_client();
    // The fleet's lifetime is bounded too: discovery, activation and every probe timing out.
    const double lifetime_s = 60.0 + kFleetActiveTimeoutS +
                              static_cast<double>(options.samples + warmup_of(options.samples)) *
                                  (static_cast<double>(kEchoTimeoutNs) / 1e9 + 0.01);
    const std::string status_file = dir.file("fleet_" + tag + ".status");
    std::filesystem::remove(status_file);
    testing::ChildProcess fleet(
        {self_dir() + "/fuzzynav-bench", "fleet", "--backend", s.backend, "--config",
         daemon.config_path(), "--status-file", status_file, "--robots", std::to_string(n),
         "--rate-hz", fmt_num(options.fleet_rate_hz, 3), "--readings",
         std::to_string(options.readings), "--seconds", fmt_num(lifetime_s, 0), "--fifo-priority",
         std::to_string(fleet_priority)},
        testing::logs_at(dir.file("fleet_" + tag)));
    transport::TransportOptions po = client_options(fs, domain);
    po.max_robots = slots;  // its command reader takes the whole fleet's commands (one topic)
    auto probe = transport::make_transport(po);
    probe->start();
    if (!wait_matched(*probe, 20.0)) {
      out.probe.error = daemon_error(daemon, "event");
      probe->stop();
      return out;
    }
    // Every fleet robot Active in the daemon's statuses, up to the timeout (the fleet's own
    // discovery included); the fleet process exiting early is its error.
    const std::int64_t active_by =
        monotonic_ns() + static_cast<std::int64_t>(kFleetActiveTimeoutS * 1e9);
    std::optional<FleetLoadStatus> before;
    while (!g_stop_requested.load() && fleet.running()) {
      before = read_fleet_status(status_file);
      if ((before && before->active == n) || monotonic_ns() >= active_by) {
        break;
      }
      sleep_interruptible(0.2);
    }
    if (!fleet.running()) {
      out.probe.error = "the fleet process exited early (log: " + dir.file("fleet_" + tag) +
                        ".*): " + fleet.err().substr(0, 300);
      probe->stop();
      return out;
    }
    out.active = before ? before->active : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    before = read_fleet_status(status_file);
    out.probe = measure(*probe, kFleetPath, options.samples, options.readings, 0, true);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));  // one more status line
    const std::optional<FleetLoadStatus> after = read_fleet_status(status_file);
    if (before && after) {
      out.ticks = after->ticks - before->ticks;
      out.late_ticks = after->late - before->late;
      out.skipped_slots = after->skipped - before->skipped;
      out.unqueued = after->unqueued - before->unqueued;
      // Over the status lines' own interval (which spans the probing).
      out.rate_hz = static_cast<double>(after->published - before->published) /
                    static_cast<double>(n) /
                    std::max(static_cast<double>(after->stamp_ns - before->stamp_ns) / 1e9, 1e-9);
      out.active_after = after->active;
    }
    probe->stop();
    fleet.kill_group();
    (void)daemon.stop();
  } catch (const std::exception& e) {
    out.probe.error = std::string("fleet run failed: ") + e.what();
  }
  return out;
}

PathResult run_periodic(const BenchOptions& options, const Setup& s, const WorkDir& dir, int domain,
                        const CpuPlan& cpus, const std::string& tag) {
  const AffinityRestore restore{cpus};
  BenchOptions o = options;
  o.backend = s.backend;
  o.domain_id = domain;
  cpus.for_responder();
  DaemonRun daemon(o, daemon_settings(options, s, "periodic"), dir, "e2e_" + tag + "_periodic");
  cpus.for_client();
  auto t = transport::make_transport(client_options(s, domain));
  t->start();
  PathResult r;
  r.name = "fuzzynavd periodic";
  if (!wait_matched(*t, 20.0)) {
    r.error = daemon_error(daemon, "periodic");
    t->stop();
    return r;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  r = measure(*t, r.name, options.samples, options.readings, kPeriodNs, true);
  t->stop();
  (void)daemon.stop();
  return r;
}

}  // namespace

Report run_e2e(const BenchOptions& options) {
  Report report;
  report.mode = "e2e";
  // Echo polling sleeps 10 us: without this the kernel's default 50 us timer slack decides.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  // The middleware's threads decide the tails: under load, SCHED_OTHER listener threads wait
  // for milliseconds behind compilers. With --dds-priority the calling thread goes SCHED_FIFO
  // before anything starts, so every thread created after it (our DDS threads) and every child
  // (the pong, the daemon and theirs) inherits it: raw and daemon paths are scheduled alike.
  const int dds_priority = options.dds_priority < 0 ? kDdsPriority : options.dds_priority;
  const bool dds_fifo = enter_fifo(dds_priority);
  if (dds_priority > 0 && !dds_fifo) {
    report.notes.push_back("WARNING: SCHED_FIFO not permitted: every DDS thread runs SCHED_OTHER");
  }
  report.notes.push_back(
      dds_fifo ? "every thread of the bench, the pong and fuzzynavd ran SCHED_FIFO " +
                     std::to_string(dds_priority) +
                     " (the daemon's control thread: " + std::to_string(options.priority) + ")"
               : "DDS threads ran SCHED_OTHER (--dds-priority 0)");
  WorkDir dir(options.work_dir, "e2e");
  const CpuPlan cpus;
  report.notes.push_back(
      cpus.active() ? "affinity: the responder (pong or fuzzynavd, all its threads) on CPU " +
                          std::to_string(cpus.responder_cpu()) +
                          ", this client on the other CPUs (FUZZYNAV_E2E_PIN=0: unpinned)"
                    : "affinity: none (one CPU, or FUZZYNAV_E2E_PIN=0)");
  std::vector<std::string> backends = {options.backend};
  if (options.backend == "both") {
    backends = {"fastdds", "cyclonedds"};
  }
  std::vector<Setup> setups;
  for (const auto& b : backends) {
    for (const std::string tr : {"udp", "shm"}) {
      if (!options.transports.empty() &&
          std::find(options.transports.begin(), options.transports.end(), tr) ==
              options.transports.end()) {
        continue;
      }
      if (b == "fastdds") {
        setups.push_back({b, tr,
                          tr == "udp" ? derived_fastdds_profiles(dir, true, 0)
                                      : source_path("config/qos/fastdds_profiles.xml")});
      } else if (tr == "udp") {
        setups.push_back({b, tr, source_path("config/qos/cyclonedds.xml")});
      } else {
        report.notes.push_back(
            "cyclonedds shm: not measured. Cyclone DDS 0.10 does shared memory only through "
            "iceoryx, which Debian 12 does not package (libddsc is built without it)");
      }
    }
  }
  const bool with_fleet = options.fleet_robots > 0;
  // The fleet process' threads: SCHED_FIFO below the measuring priority (which every thread of
  // the bench, the pong and the daemon share), so the fleet keeps its rate against the host's
  // other work but never delays the probe; SCHED_OTHER when the bench runs without FIFO.
  const int fleet_priority = dds_fifo ? std::max(1, dds_priority - kFleetPriorityBelow) : 0;
  const int repeat = std::max(1, options.repeat);
  // Repeats outermost: each repeat measures every setup again (raw and event of a setup side
  // by side, probed alternately, as always), so a setup's runs are spread over the whole
  // measurement and one stretch of host stalls hits one run of each setup.
  std::vector<std::vector<SetupRun>> runs(setups.size());
  const int base_domain = options.domain_id >= 0 ? options.domain_id : auto_domain("e2e", kDomains);
  int path_number = 0;
  for (int r = 1; r <= repeat && !g_stop_requested.load(); ++r) {
    for (std::size_t i = 0; i < setups.size() && !g_stop_requested.load(); ++i) {
      const Setup& s = setups[i];
      std::printf("e2e: %s %s run %d of %d ...\n", s.backend.c_str(), s.transport.c_str(), r,
                  repeat);
      std::fflush(stdout);
      // A fresh domain per path: no endpoint of the path just before lingers in discovery.
      // The 9 ids of this pid are reused in turn (every responder exits cleanly on SIGTERM).
      SetupRun run;
      const std::string tag = s.backend + "_" + s.transport + "_r" + std::to_string(r);
      auto [raw, event] =
          run_raw_and_event(options, s, dir, base_domain + path_number++ % kDomains, cpus, tag);
      run.paths.push_back(std::move(raw));
      if (with_fleet && !g_stop_requested.load()) {
        run.fleet = run_fleet_event(options, s, dir, base_domain + path_number++ % kDomains, cpus,
                                    tag, fleet_priority);
      }
      run.paths.push_back(
          run_periodic(options, s, dir, base_domain + path_number++ % kDomains, cpus, tag));
      run.paths.push_back(std::move(event));
      runs[i].push_back(std::move(run));
    }
  }
  Table t;
  t.title = "e2e reaction latency (scan published -> echoing command received), " +
            std::to_string(options.samples) + " samples per row, " +
            std::to_string(options.readings) + " readings per scan, daemon period 10 ms, " +
            std::to_string(repeat) + " runs per setup";
  t.header = {"backend",   "transport", "run",      "path",     "samples",    "lost",
              "overtaken", "lost (%)",  "p50 (us)", "p99 (us)", "p99.9 (us)", "max (us)"};
  Table split;
  split.title =
      "where the time goes: scan sent -> responder's stamp (pong: its reader listener; "
      "fuzzynavd: the control cycle's wake-up) -> command received";
  split.header = {"backend",
                  "transport",
                  "run",
                  "path",
                  "to stamp p50 (us)",
                  "to stamp p99 (us)",
                  "from stamp p50 (us)",
                  "from stamp p99 (us)"};
  Table fl;
  fl.title = "fleet load: fuzzynavd event serving " + std::to_string(options.fleet_robots) +
             " other robots (pose + sonar at " + fmt_num(options.fleet_rate_hz) +
             " Hz, goals set, phases spread over " + std::to_string(kFleetSlices) +
             " slices of the period) while the probing robot measures as the event path does; "
             "reference: the raw DDS echo p99 of the same setup and run, measured beside the "
             "event path WITHOUT the fleet";
  fl.header = {"backend",
               "transport",
               "run",
               "fleet robots",
               "active before / after",
               "fleet rate (Hz)",
               "clock slices / late / skipped",
               "unqueued",
               "raw p99, no fleet (us)",
               "fleet event p99 (us)",
               "margin (us)",
               "lost (%)"};
  Table v;
  v.title =
      "target: event p99 <= raw p99 + 30 us, each with at most 0.1 % of probes lost; the "
      "verdict is the median of the runs' margins, and no run may lose more than 0.1 %" +
      (with_fleet ? std::string("; the fleet row: the same target for the fleet event p99 - "
                                "that run's raw p99 (no fleet), and every fleet robot Active")
                  : std::string());
  v.header = {"backend",        "transport",   "run",      "raw p99 (us)",
              "event p99 (us)", "margin (us)", "lost (%)", "spread of the margins",
              "verdict"};
  Json per_setup = Json::array();
  for (std::size_t i = 0; i < setups.size(); ++i) {
    if (runs[i].empty()) {
      continue;  // stopped before this setup was measured
    }
    const Setup& s = setups[i];
    std::vector<double> margins;
    double worst_lost = 0.0;
    std::vector<double> fleet_margins;
    double fleet_worst_lost = 0.0;
    bool fleet_all_active = true;
    Json run_json = Json::array();
    for (std::size_t k = 0; k < runs[i].size(); ++k) {
      const std::string n = std::to_string(k + 1);
      const std::optional<FleetRun>& fleet = runs[i][k].fleet;
      double raw_p99 = std::nan("");
      double event_p99 = std::nan("");
      double fleet_p99 = std::nan("");
      double raw_lost = 1.0;
      double event_lost = 1.0;
      double fleet_lost = 1.0;
      Json paths = Json::array();
      std::vector<const PathResult*> measured;
      for (const PathResult& p : runs[i][k].paths) {
        measured.push_back(&p);
      }
      if (fleet) {
        measured.push_back(&fleet->probe);
      }
      for (const PathResult* pp : measured) {
        const PathResult& p = *pp;
        const Percentiles pc = percentiles(p.latency);
        t.rows.push_back({s.backend, s.transport, n, p.name, std::to_string(pc.count),
                          std::to_string(p.lost), std::to_string(p.overtaken),
                          fmt_num(100.0 * p.lost_fraction()), fmt_num(pc.p50_us),
                          fmt_num(pc.p99_us), fmt_num(pc.p999_us), fmt_num(pc.max_us)});
        const Percentiles fw = percentiles(p.forward);
        const Percentiles bk = percentiles(p.back);
        split.rows.push_back({s.backend, s.transport, n, p.name, fmt_num(fw.p50_us),
                              fmt_num(fw.p99_us), fmt_num(bk.p50_us), fmt_num(bk.p99_us)});
        if (!p.error.empty()) {
          report.notes.push_back(s.backend + " " + s.transport + " run " + n + " " + p.name + ": " +
                                 p.error);
        }
        if (p.name == "raw DDS echo") {
          raw_p99 = pc.p99_us;
          raw_lost = p.lost_fraction();
        } else if (p.name == "fuzzynavd event") {
          event_p99 = pc.p99_us;
          event_lost = p.lost_fraction();
        } else if (p.name == kFleetPath) {
          fleet_p99 = pc.p99_us;
          fleet_lost = p.lost_fraction();
        }
        std::string stem = s.backend + "_" + s.transport + "_r" + n + "_" + p.name;
        std::replace(stem.begin(), stem.end(), ' ', '_');
        report.histograms.emplace_back(stem, p.latency);
        Json path = Json::object();
        path["path"] = p.name;
        path["latency_us"] = to_json(pc);
        path["to_stamp_us"] = to_json(fw);
        path["from_stamp_us"] = to_json(bk);
        path["lost"] = p.lost;
        path["overtaken"] = p.overtaken;
        path["attempted"] = p.attempted;
        path["error"] = p.error;
        paths.push(path);
      }
      const double margin = event_p99 - raw_p99;  // NaN when either path measured nothing
      const double lost = std::max(raw_lost, event_lost);
      worst_lost = std::max(worst_lost, lost);
      margins.push_back(margin);
      const bool within = std::isfinite(margin) && margin <= kTargetMarginUs;
      v.rows.push_back({s.backend, s.transport, n, fmt_num(raw_p99), fmt_num(event_p99),
                        fmt_num(margin), fmt_num(100.0 * lost), "",
                        lost > kMaxLostFraction ? "losses" : (within ? "within" : "over")});
      Json run = Json::object();
      run["run"] = static_cast<std::uint64_t>(k + 1);
      run["raw_p99_us"] = raw_p99;
      run["event_p99_us"] = event_p99;
      run["margin_us"] = margin;
      run["lost_fraction"] = lost;
      if (fleet) {
        // The fleet row's reference is this run's raw echo, measured without the fleet.
        const double fleet_margin = fleet_p99 - raw_p99;
        const double fl_lost = std::max(raw_lost, fleet_lost);
        fleet_worst_lost = std::max(fleet_worst_lost, fl_lost);
        fleet_all_active = fleet_all_active && fleet->all_active();
        fleet_margins.push_back(fleet_margin);
        fl.rows.push_back(
            {s.backend, s.transport, n, std::to_string(fleet->robots),
             std::to_string(fleet->active) + " / " + std::to_string(fleet->active_after),
             fmt_num(fleet->rate_hz, 2),
             std::to_string(fleet->ticks) + " / " + std::to_string(fleet->late_ticks) + " / " +
                 std::to_string(fleet->skipped_slots),
             std::to_string(fleet->unqueued), fmt_num(raw_p99), fmt_num(fleet_p99),
             fmt_num(fleet_margin), fmt_num(100.0 * fl_lost)});
        if (fleet->late_ticks > 0 || fleet->skipped_slots > 0 || fleet->unqueued > 0) {
          report.notes.push_back(
              s.backend + " " + s.transport + " run " + n + ": the fleet's clock fell behind (" +
              std::to_string(fleet->late_ticks) + " late slices, " +
              std::to_string(fleet->skipped_slots) + " skipped, " +
              std::to_string(fleet->unqueued) +
              " pose + sonar pairs unqueued): the load was lighter than nominal");
        }
        run["fleet_event_p99_us"] = fleet_p99;
        run["fleet_margin_us"] = fleet_margin;
        run["fleet_lost_fraction"] = fl_lost;
        run["fleet_robots"] = static_cast<std::uint64_t>(fleet->robots);
        run["fleet_active"] = static_cast<std::uint64_t>(fleet->active);
        run["fleet_active_after"] = static_cast<std::uint64_t>(fleet->active_after);
        run["fleet_rate_hz"] = fleet->rate_hz;
        run["fleet_ticks"] = fleet->ticks;
        run["fleet_late_ticks"] = fleet->late_ticks;
        run["fleet_skipped_slots"] = fleet->skipped_slots;
        run["fleet_unqueued"] = fleet->unqueued;
      }
      run["paths"] = paths;
      run_json.push(run);
    }
    // Losses are counted, never dropped: one run beyond 0.1 % fails the setup.
    const RunSpread spread = run_spread(margins);
    const bool losses = worst_lost > kMaxLostFraction;
    const bool met = std::isfinite(spread.median) && spread.median <= kTargetMarginUs && !losses;
    report.targets_met = report.targets_met && met;
    const std::string verdict = met ? "met" : (losses ? "NOT met (losses)" : "NOT met");
    v.rows.push_back({s.backend, s.transport, "median of " + std::to_string(margins.size()), "", "",
                      fmt_num(spread.median), fmt_num(100.0 * worst_lost) + " (worst run)",
                      fmt_spread(spread), verdict});
    Json setup = Json::object();
    setup["backend"] = s.backend;
    setup["transport"] = s.transport;
    setup["runs"] = run_json;
    add_spread(setup, spread);
    setup["worst_lost_fraction"] = worst_lost;
    setup["verdict"] = verdict;
    setup["target_met"] = met;
    if (!fleet_margins.empty()) {
      // A separate verdict, counted in targets_met like the event one.
      const RunSpread fs = run_spread(fleet_margins);
      const bool fleet_losses = fleet_worst_lost > kMaxLostFraction;
      const bool fleet_met = std::isfinite(fs.median) && fs.median <= kTargetMarginUs &&
                             !fleet_losses && fleet_all_active;
      report.targets_met = report.targets_met && fleet_met;
      const std::string fleet_verdict =
          fleet_met
              ? "met"
              : (fleet_losses ? "NOT met (losses)"
                              : (!fleet_all_active ? "NOT met (fleet not all active)" : "NOT met"));
      v.rows.push_back({s.backend, s.transport,
                        "fleet: median of " + std::to_string(fleet_margins.size()), "", "",
                        fmt_num(fs.median), fmt_num(100.0 * fleet_worst_lost) + " (worst run)",
                        fmt_spread(fs), fleet_verdict});
      add_spread(setup, fs, "fleet_");
      setup["fleet_worst_lost_fraction"] = fleet_worst_lost;
      setup["fleet_all_active"] = fleet_all_active;
      setup["fleet_verdict"] = fleet_verdict;
      setup["fleet_target_met"] = fleet_met;
    }
    per_setup.push(setup);
  }
  report.tables.push_back(t);
  report.tables.push_back(split);
  if (with_fleet) {
    report.tables.push_back(fl);
  }
  report.tables.push_back(v);
  report.notes.push_back(
      "each run measures every path again (raw and event side by side); the verdict row's "
      "median margin decides, a run's lost (%) counts even when its margin is fine (the "
      "median row shows the worst run's), and a run without a margin (n/a) counts as "
      "+infinity, so it can only push the median towards NOT met");
  if (with_fleet) {
    report.notes.push_back(
        "fleet load: the daemon (event mode, robots.max_robots " +
        std::to_string(options.fleet_robots + 4) +
        "; Fast DDS: every endpoint's resourceLimitsQos raised to as many instances, the probe's "
        "too; loop.period_s 1 / fleet rate, its watchdog) serves the fleet from a process of its "
        "own (fuzzynav-bench fleet: one robot-role participant, on the client's CPUs, " +
        (fleet_priority > 0 ? "SCHED_FIFO " + std::to_string(fleet_priority) +
                                  ", below the "
                                  "measuring priority " +
                                  std::to_string(dds_priority)
                            : std::string("SCHED_OTHER")) +
        "; in the probe's process Fast DDS 2.9.1's flow-controller thread livelocked on a "
        "writer's try_lock under SCHED_FIFO)"
        "; the fleet's commands reach the probe's command reader too (one keyed topic). Active "
        "robots are counted from the daemon's statuses before and after the "
        "probing; 'clock slices / late / skipped' and 'unqueued' are the fleet clock's health "
        "over the probing (shown, not judged); the fleet verdict needs every fleet robot Active");
  }
  if (dds_fifo) {
    leave_fifo();
  }
  Json& j = report.json;
  j["mode"] = "e2e";
  j["samples_per_path"] = static_cast<std::uint64_t>(options.samples);
  j["readings"] = static_cast<std::uint64_t>(options.readings);
  j["daemon_period_ms"] = static_cast<double>(kPeriodNs) / 1e6;
  j["target_margin_us"] = kTargetMarginUs;
  j["dds_sched_fifo_priority"] = dds_fifo ? dds_priority : 0;
  j["responder_cpu"] = static_cast<std::int64_t>(cpus.responder_cpu());  // -1: unpinned
  j["max_lost_fraction"] = kMaxLostFraction;
  j["repeat"] = repeat;
  j["fleet_robots"] = static_cast<std::uint64_t>(options.fleet_robots);
  j["fleet_rate_hz"] = options.fleet_rate_hz;
  j["fleet_slices"] = static_cast<std::uint64_t>(kFleetSlices);
  j["fleet_sched_fifo_priority"] = fleet_priority;
  j["setups"] = per_setup;
  return report;
}

int run_pong(const BenchOptions& options, const std::string& qos, const std::string& prefix) {
  PongOptions p;
  p.backend = options.backend;
  p.qos_file = qos;
  p.domain_id = options.domain_id < 0 ? 0 : options.domain_id;
  p.topic_prefix = prefix;
  std::uint64_t echoes = 0;
  if (p.backend == "cyclonedds") {
#ifdef FUZZYNAV_BENCH_HAVE_CYCLONEDDS
    echoes = run_cyclonedds_pong(p, g_stop_requested);
#else
    throw std::runtime_error("pong: this build has no Cyclone DDS");
#endif
  } else {
#ifdef FUZZYNAV_BENCH_HAVE_FASTDDS
    echoes = run_fastdds_pong(p, g_stop_requested);
#else
    throw std::runtime_error("pong: this build has no Fast DDS");
#endif
  }
  std::printf("pong: %llu echoes\n", static_cast<unsigned long long>(echoes));
  return 0;
}

}  // namespace fuzzynav::bench
