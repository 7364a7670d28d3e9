// loop: fuzzynavd's wake-up lateness and cycle compute time at each period (10 ms and 1 ms by
// default) for S seconds, next to cyclictest run at the same time with the same SCHED_FIFO
// priority, period and duration. One robot keeps the loop busy (sonar and pose at 100 Hz).
// The daemon's figures come from its status topic (TimingSummary, whole run since start).
#include <cmath>
#include <cstdio>
#include <limits>

#include "tests/bench/latency/cyclictest.hpp"
#include "tests/bench/latency/modes.hpp"
#include "tests/bench/latency/ticker.hpp"

namespace fuzzynav::bench {

namespace {

constexpr double kTargetRatio = 1.2;

// p99.9 when the daemon reports it (a later TimingSummary field), else NaN.
template <class Summary>
double p999_of(const Summary& s) {
  if constexpr (requires { s.p999_us; }) {
    return s.p999_us;
  } else {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

Report run_loop(const BenchOptions& options) {
  Report report;
  report.mode = "loop";
  WorkDir dir(options.work_dir, "loop");
  const bool fifo = can_use_fifo(options.priority);
  if (!fifo) {
    report.notes.push_back("WARNING: SCHED_FIFO at priority " + std::to_string(options.priority) +
                           " not permitted (run as root or with CAP_SYS_NICE): daemon and "
                           "cyclictest run SCHED_OTHER, figures are not real-time figures");
  }
  const std::vector<double> periods =
      options.periods_ms.empty() ? std::vector<double>{10.0, 1.0} : options.periods_ms;
  const int seconds = std::max(1, static_cast<int>(std::lround(options.seconds)));
  Table t;
  t.title = "loop lateness (wake-up minus slot), daemon vs cyclictest, " + options.backend +
            ", SCHED_FIFO " + (fifo ? std::to_string(options.priority) : std::string("off")) +
            ", " + std::to_string(seconds) + " s each";
  t.header = {"period",   "source",  "p50 (us)",  "p99 (us)",     "p99.9 (us)",
              "max (us)", "samples", "p99 ratio", "target <= 1.2"};
  Table c;
  c.title = "daemon cycle compute time (1 robot, 16 sonars)";
  c.header = {"period", "p50 (us)", "p99 (us)", "max (us)", "overruns", "skipped slots"};
  Json runs = Json::array();
  for (const double period_ms : periods) {
    if (g_stop_requested.load()) {
      break;
    }
    const std::string tag = "p" + fmt_num(period_ms * 1000.0, 0) + "us";
    DaemonSettings ds;
    ds.period_s = period_ms / 1e3;
    ds.budget_s = 0.8 * ds.period_s;
    ds.max_robots = 4;
    ds.status_rate_hz = 2.0;
    ds.fifo_priority = fifo ? options.priority : 0;
    ds.mlockall = fifo;  // as cyclictest -m
    DaemonRun daemon(options, ds, dir, tag);
    Fleet fleet(daemon.config_path(), options.backend, 1, options.readings, "loop_" + tag);
    require_discovery(fleet, daemon, dir, "loop");
    fleet.publish_goals();
    // The robot is not real-time: it must not compete with the two threads measured.
    Ticker robot(100.0, 0,
                 [&](std::int64_t slot_ns) { (void)fleet.publish_all(slot_ns + 10'000'000); });
    const std::int64_t active_by = monotonic_ns() + 10'000'000'000;
    while (fleet_counters(fleet).active < 1 && monotonic_ns() < active_by &&
           !g_stop_requested.load()) {
      sleep_interruptible(0.05);
    }
    const FleetCounters before = fleet_counters(fleet);
    const auto period_us = static_cast<std::int64_t>(std::llround(period_ms * 1000.0));
    Cyclictest cyclic(fifo ? options.priority : 0, period_us, seconds,
                      std::max<std::int64_t>(20000, 4 * period_us), dir.file(tag + "_cyclictest"));
    sleep_interruptible(static_cast<double>(seconds));
    const CyclictestResult ct = cyclic.finish(15.0);
    sleep_interruptible(0.7);  // one more status (2 Hz) after the window
    const FleetCounters after = fleet_counters(fleet);
    server::transport::TimingSummary lateness;
    server::transport::TimingSummary compute;
    const server::transport::StatusSample* s = fleet.status(0);
    if (s != nullptr) {
      lateness = s->lateness;
      compute = s->compute;
    }
    robot.stop();
    (void)daemon.stop();
    if (s == nullptr) {
      dir.keep();
      throw std::runtime_error("loop: no status from the daemon (logs in " + dir.path() + ")");
    }
    const Percentiles cp = percentiles(ct.latency);
    const double ratio = cp.p99_us > 0 ? lateness.p99_us / cp.p99_us : std::nan("");
    const bool met = std::isfinite(ratio) && ratio <= kTargetRatio;
    report.targets_met = report.targets_met && met;
    const std::string period_label = fmt_num(period_ms, period_ms < 1 ? 2 : 0) + " ms";
    t.rows.push_back({period_label, "fuzzynavd", fmt_num(lateness.p50_us), fmt_num(lateness.p99_us),
                      fmt_num(p999_of(lateness)), fmt_num(lateness.max_us),
                      std::to_string(after.cycles), fmt_num(ratio, 2), met ? "met" : "NOT met"});
    t.rows.push_back({period_label, "cyclictest", fmt_num(cp.p50_us), fmt_num(cp.p99_us),
                      fmt_num(cp.p999_us), fmt_num(cp.max_us), std::to_string(cp.count), "1.00",
                      ""});
    c.rows.push_back({period_label, fmt_num(compute.p50_us), fmt_num(compute.p99_us),
                      fmt_num(compute.max_us), std::to_string(after.overruns),
                      std::to_string(after.skipped_slots)});
    if (!ct.error.empty()) {
      report.notes.push_back(period_label + ": " + ct.error);
      report.targets_met = false;
    }
    if (ct.overflows > 0) {
      report.notes.push_back(period_label + ": " + std::to_string(ct.overflows) +
                             " cyclictest samples beyond its histogram (counted at its max)");
    }
    report.histograms.emplace_back("cyclictest_" + tag, ct.latency);
    Json run = Json::object();
    run["period_ms"] = period_ms;
    run["seconds"] = seconds;
    run["daemon_lateness_us"]["p50"] = lateness.p50_us;
    run["daemon_lateness_us"]["p99"] = lateness.p99_us;
    run["daemon_lateness_us"]["p999"] = p999_of(lateness);
    run["daemon_lateness_us"]["max"] = lateness.max_us;
    run["daemon_compute_us"]["p50"] = compute.p50_us;
    run["daemon_compute_us"]["p99"] = compute.p99_us;
    run["daemon_compute_us"]["max"] = compute.max_us;
    run["daemon_cycles"] = after.cycles;
    run["daemon_overruns"] = after.overruns;
    run["daemon_skipped_slots"] = after.skipped_slots;
    run["cycles_before_window"] = before.cycles;
    run["cyclictest_us"] = to_json(cp);
    run["cyclictest_overflows"] = ct.overflows;
    run["p99_ratio"] = ratio;
    run["target_met"] = met;
    runs.push(run);
  }
  report.tables.push_back(t);
  report.tables.push_back(c);
  report.notes.push_back(
      "daemon figures are its TimingHistogram over its whole run (discovery included; buckets "
      "of <= 25 % width, upper edges reported); cyclictest's are 1 us buckets over the window");
  if (std::isnan(p999_of(server::transport::TimingSummary{}))) {
    report.notes.push_back("daemon p99.9: n/a (its status carries p50, p99 and max only)");
  }
  Json& j = report.json;
  j["mode"] = "loop";
  j["backend"] = options.backend;
  j["sched_fifo"] = fifo;
  j["priority"] = options.priority;
  j["target_p99_ratio"] = kTargetRatio;
  j["runs"] = runs;
  return report;
}

}  // namespace fuzzynav::bench
