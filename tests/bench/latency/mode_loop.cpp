// loop: fuzzynavd's wake-up lateness and cycle compute time at each period (10 ms and 1 ms by
// default) for S seconds, next to cyclictest run at the same time with the same SCHED_FIFO
// priority, period and duration. One robot keeps the loop busy (sonar and pose at 100 Hz).
// The daemon's figures come from its loop.timing_report, written at its clean exit: every
// bucket of its lateness and compute histograms over cyclictest's window (SIGUSR1 marks; p99.9
// and the SVG); the status topic's p50/p99/max are the fallback if the report is missing.
// --repeat N (default 5): N complete runs per period (each a fresh daemon and cyclictest
// window; repeat 1 of every period, then repeat 2, ...). The table has one row per run and
// source, then per period a verdict row: the median of the N runs' p99 ratios (target
// <= 1.2) decides met / NOT met, beside the spread (min, max, every run's ratio). A run
// without a ratio (NaN: cyclictest failed, nothing measured) counts as +infinity.
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "server/control/timing_histogram.hpp"
#include "tests/bench/latency/cyclictest.hpp"
#include "tests/bench/latency/daemon_timing.hpp"
#include "tests/bench/latency/modes.hpp"
#include "tests/bench/latency/ticker.hpp"

namespace fuzzynav::bench {

namespace {
// cyclictest's distribution at the daemon's resolution: each value moved to the upper edge of
// its TimingHistogram bucket, capped by the maximum, exactly as the daemon reports its own
// percentiles. The p99 ratio compares like with like (the daemon's buckets are up to 25 %
// wide, cyclictest's 1 us).
Distribution at_daemon_resolution(const Distribution& d) {
  using server::control::TimingHistogram;
  Distribution q;
  const std::int64_t max = d.max_ns();
  for (const auto& [v, n] : d.values()) {
    const std::uint64_t u = v < 1 ? 1 : static_cast<std::uint64_t>(v);
    q.add(std::min(TimingHistogram::upper_edge(TimingHistogram::bucket_of(u)), max), n);
  }
  return q;
}

constexpr double kTargetRatio = 1.2;

// Opens or closes the daemon's timing window. Its loop takes the mark at the next cycle's end,
// within one period (10 ms at most here): 50 ms leaves room for a scheduling delay.
void mark_window(DaemonRun& daemon) {
  (void)::kill(daemon.pid(), SIGUSR1);
  sleep_interruptible(0.05);
}

std::uint64_t window_cycles(const std::optional<DaemonTiming>& timing, std::uint64_t fallback) {
  if (!timing) {
    return fallback;
  }
  return timing->window ? timing->window->cycles : timing->cycles;
}

struct DaemonFigures {
  Percentiles lateness;
  Percentiles compute;
  std::string source;
};

Percentiles from_summary(const server::transport::TimingSummary& t) {
  Percentiles p;
  p.p50_us = t.p50_us;
  p.p99_us = t.p99_us;
  p.p999_us = std::numeric_limits<double>::quiet_NaN();
  p.max_us = t.max_us;
  return p;
}

// One complete run at one period: a fresh daemon and a cyclictest window next to it.
struct LoopRun {
  std::vector<std::vector<std::string>> lateness_rows;  // without the period and run columns
  std::vector<std::string> compute_row;                 // likewise
  double ratio = 0.0;                                   // NaN: no figure (a failing run)
  Json json = Json::object();
};

LoopRun measure_period(const BenchOptions& options, double period_ms, int seconds, bool fifo,
                       WorkDir& dir, const std::string& tag, const std::string& label,
                       Report& report) {
  LoopRun out;
  DaemonSettings ds;
  ds.period_s = period_ms / 1e3;
  ds.budget_s = 0.8 * ds.period_s;
  ds.max_robots = 4;
  ds.status_rate_hz = 2.0;
  ds.fifo_priority = fifo ? options.priority : 0;
  ds.mlockall = fifo;  // as cyclictest -m
  ds.timing_report = dir.file(tag + "_timing_report.json");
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
  // The daemon's figures are taken over cyclictest's run: SIGUSR1 opens its timing window
  // here and closes it once cyclictest has finished (loop.timing_report's "window").
  mark_window(daemon);
  Cyclictest cyclic(fifo ? options.priority : 0, period_us, seconds,
                    std::max<std::int64_t>(20000, 4 * period_us), dir.file(tag + "_cyclictest"));
  sleep_interruptible(static_cast<double>(seconds));
  const CyclictestResult ct = cyclic.finish(15.0);
  mark_window(daemon);
  sleep_interruptible(0.7);  // one more status (2 Hz) after the window
  const FleetCounters after = fleet_counters(fleet);
  DaemonFigures daemon_fig;
  const server::transport::StatusSample* s = fleet.status(0);
  if (s != nullptr) {
    daemon_fig.lateness = from_summary(s->lateness);
    daemon_fig.compute = from_summary(s->compute);
    daemon_fig.source = "status topic (no p99.9)";
  }
  robot.stop();
  (void)daemon.stop();
  const std::optional<DaemonTiming> timing = read_timing_report(ds.timing_report);
  if (timing && timing->window) {
    daemon_fig.lateness = percentiles(timing->window->lateness);
    daemon_fig.compute = percentiles(timing->window->compute);
    daemon_fig.source = "timing report, cyclictest's window";
    report.histograms.emplace_back("fuzzynavd_lateness_" + tag, timing->window->lateness);
    report.histograms.emplace_back("fuzzynavd_compute_" + tag, timing->window->compute);
  } else if (timing) {
    daemon_fig.lateness = percentiles(timing->lateness);
    daemon_fig.compute = percentiles(timing->compute);
    daemon_fig.source = "timing report, whole run (no window)";
    report.notes.push_back("WARNING: " + label +
                           ": the daemon's report has no closed timing window: figures of "
                           "its whole run, not cyclictest's window");
    report.histograms.emplace_back("fuzzynavd_lateness_" + tag, timing->lateness);
    report.histograms.emplace_back("fuzzynavd_compute_" + tag, timing->compute);
  } else if (s == nullptr) {
    dir.keep();
    throw std::runtime_error(
        "loop: neither a status nor a timing report from the daemon (logs in " + dir.path() + ")");
  } else {
    report.notes.push_back("WARNING: " + label + ": no timing report from the daemon (" +
                           ds.timing_report + "): p50/p99/max from its status, p99.9 n/a");
  }
  const Percentiles& lateness = daemon_fig.lateness;
  const Percentiles& compute = daemon_fig.compute;
  const Percentiles cp = percentiles(ct.latency);
  const Percentiles cq = percentiles(at_daemon_resolution(ct.latency));
  // A failed cyclictest leaves the run without a figure: NaN, a failing run for the median.
  out.ratio = cq.p99_us > 0 && ct.error.empty() ? lateness.p99_us / cq.p99_us : std::nan("");
  const bool within = std::isfinite(out.ratio) && out.ratio <= kTargetRatio;
  out.lateness_rows.push_back({"fuzzynavd", fmt_num(lateness.p50_us), fmt_num(lateness.p99_us),
                               fmt_num(lateness.p999_us), fmt_num(lateness.max_us),
                               std::to_string(window_cycles(timing, after.cycles)),
                               fmt_num(out.ratio, 2), "", within ? "within" : "over"});
  out.lateness_rows.push_back({"cyclictest", fmt_num(cp.p50_us), fmt_num(cp.p99_us),
                               fmt_num(cp.p999_us), fmt_num(cp.max_us), std::to_string(cp.count),
                               "", "", ""});
  out.lateness_rows.push_back({"cyclictest, daemon buckets", fmt_num(cq.p50_us), fmt_num(cq.p99_us),
                               fmt_num(cq.p999_us), fmt_num(cq.max_us), std::to_string(cq.count),
                               "1.00", "", ""});
  out.compute_row = {
      fmt_num(compute.p50_us),
      fmt_num(compute.p99_us),
      fmt_num(compute.p999_us),
      fmt_num(compute.max_us),
      std::to_string(timing && timing->window ? timing->window->overruns
                                              : (timing ? timing->overruns : after.overruns)),
      std::to_string(timing ? timing->skipped_slots : after.skipped_slots)};
  if (!ct.error.empty()) {
    report.notes.push_back(label + ": " + ct.error + " (the run counts as failing)");
  }
  if (ct.overflows > 0) {
    report.notes.push_back(label + ": " + std::to_string(ct.overflows) +
                           " cyclictest samples beyond its histogram (counted at its max)");
  }
  report.histograms.emplace_back("cyclictest_" + tag, ct.latency);
  Json& run = out.json;
  run["seconds"] = seconds;
  run["daemon_lateness_us"] = to_json(lateness);
  run["daemon_compute_us"] = to_json(compute);
  run["daemon_figures_from"] = daemon_fig.source;
  run["daemon_cycles"] = timing ? timing->cycles : after.cycles;
  run["daemon_window_cycles"] = window_cycles(timing, after.cycles);
  run["daemon_overruns"] = timing ? timing->overruns : after.overruns;
  run["daemon_skipped_slots"] = timing ? timing->skipped_slots : after.skipped_slots;
  run["cycles_before_window"] = before.cycles;
  run["cyclictest_us"] = to_json(cp);
  run["cyclictest_daemon_buckets_us"] = to_json(cq);
  run["cyclictest_overflows"] = ct.overflows;
  run["cyclictest_error"] = ct.error;
  run["p99_ratio"] = out.ratio;
  run["within_target"] = within;
  return out;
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
  const int repeat = std::max(1, options.repeat);
  // Repeats outermost: the runs of one period are spread over the whole measurement, so one
  // stretch of host stalls hits one run of each period rather than every run of one.
  std::vector<std::vector<LoopRun>> runs(periods.size());
  for (int r = 1; r <= repeat && !g_stop_requested.load(); ++r) {
    for (std::size_t i = 0; i < periods.size() && !g_stop_requested.load(); ++i) {
      const std::string tag = "p" + fmt_num(periods[i] * 1000.0, 0) + "us_r" + std::to_string(r);
      const std::string label =
          fmt_num(periods[i], periods[i] < 1 ? 2 : 0) + " ms run " + std::to_string(r);
      std::printf("loop: %s of %d ...\n", label.c_str(), repeat);
      std::fflush(stdout);
      runs[i].push_back(
          measure_period(options, periods[i], seconds, fifo, dir, tag, label, report));
    }
  }
  Table t;
  t.title = "loop lateness (wake-up minus slot), daemon vs cyclictest, " + options.backend +
            ", SCHED_FIFO " + (fifo ? std::to_string(options.priority) : std::string("off")) +
            ", " + std::to_string(seconds) + " s each, " + std::to_string(repeat) +
            " runs per period; the verdict is the median of the runs' p99 ratios";
  t.header = {"period",       "run",      "source",  "p50 (us)",  "p99 (us)",
              "p99.9 (us)",   "max (us)", "samples", "p99 ratio", "spread of the ratios",
              "target <= 1.2"};
  Table c;
  c.title = "daemon cycle compute time (1 robot, 16 sonars)";
  c.header = {"period",     "run",      "p50 (us)", "p99 (us)",
              "p99.9 (us)", "max (us)", "overruns", "skipped slots"};
  Json per_period = Json::array();
  for (std::size_t i = 0; i < periods.size(); ++i) {
    if (runs[i].empty()) {
      continue;  // stopped before this period was measured
    }
    const double period_ms = periods[i];
    const std::string period_label = fmt_num(period_ms, period_ms < 1 ? 2 : 0) + " ms";
    std::vector<double> ratios;
    Json run_json = Json::array();
    for (std::size_t k = 0; k < runs[i].size(); ++k) {
      const LoopRun& run = runs[i][k];
      const std::string n = std::to_string(k + 1);
      for (const auto& row : run.lateness_rows) {
        std::vector<std::string> full = {period_label, n};
        full.insert(full.end(), row.begin(), row.end());
        t.rows.push_back(std::move(full));
      }
      std::vector<std::string> compute = {period_label, n};
      compute.insert(compute.end(), run.compute_row.begin(), run.compute_row.end());
      c.rows.push_back(std::move(compute));
      ratios.push_back(run.ratio);
      Json j = run.json;
      j["run"] = static_cast<std::uint64_t>(k + 1);
      run_json.push(j);
    }
    const RunSpread spread = run_spread(ratios);
    const bool met = std::isfinite(spread.median) && spread.median <= kTargetRatio;
    report.targets_met = report.targets_met && met;
    t.rows.push_back({period_label, "median of " + std::to_string(ratios.size()),
                      "verdict: daemon p99 / cyclictest p99 (daemon buckets)", "", "", "", "", "",
                      fmt_num(spread.median, 2), fmt_spread(spread, 2), met ? "met" : "NOT met"});
    Json p = Json::object();
    p["period_ms"] = period_ms;
    p["runs"] = run_json;
    add_spread(p, spread);
    p["verdict"] = met ? "met" : "NOT met";
    p["target_met"] = met;
    per_period.push(p);
  }
  report.tables.push_back(t);
  report.tables.push_back(c);
  report.notes.push_back(
      "daemon figures are its TimingHistogram over cyclictest's run (a SIGUSR1 before "
      "cyclictest starts opens the daemon's timing window, one after it ends closes it; "
      "buckets of <= 25 % width, upper edges reported, capped by the exact max); "
      "cyclictest's are 1 us buckets; the p99 ratio uses cyclictest's samples put in the "
      "daemon's buckets (same resolution on both sides)");
  report.notes.push_back(
      "each run is a fresh daemon and cyclictest window; the verdict row's median decides met / "
      "NOT met (the runs' within / over only show the spread); a run without a ratio (n/a) "
      "counts as +infinity, so it can only push the median towards NOT met");
  Json& j = report.json;
  j["mode"] = "loop";
  j["backend"] = options.backend;
  j["sched_fifo"] = fifo;
  j["priority"] = options.priority;
  j["target_p99_ratio"] = kTargetRatio;
  j["repeat"] = repeat;
  j["periods"] = per_period;
  return report;
}

}  // namespace fuzzynav::bench
