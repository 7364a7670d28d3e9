// soak: the daemon at rate_hz with `robots` robots publishing at the same rate for `seconds`
// (1 h in the full run): RSS growth sampled every sample_s, loop misses, invalid samples,
// stale verdicts, commands received. The daemon's control thread runs under SCHED_FIFO.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "tests/bench/latency/modes.hpp"
#include "tests/bench/latency/ticker.hpp"

namespace fuzzynav::bench {

namespace {

struct SoakSample {
  double t_s = 0.0;
  ProcSample proc;
  FleetCounters counters;
  std::uint64_t commands = 0;
};

// Least-squares slope of RSS (kB) over time (s), in kB per hour.
double rss_slope_kb_per_h(const std::vector<SoakSample>& samples) {
  if (samples.size() < 2) {
    return std::nan("");
  }
  double st = 0;
  double sr = 0;
  for (const auto& s : samples) {
    st += s.t_s;
    sr += static_cast<double>(s.proc.rss_kb);
  }
  const double n = static_cast<double>(samples.size());
  const double mt = st / n;
  const double mr = sr / n;
  double num = 0;
  double den = 0;
  for (const auto& s : samples) {
    num += (s.t_s - mt) * (static_cast<double>(s.proc.rss_kb) - mr);
    den += (s.t_s - mt) * (s.t_s - mt);
  }
  return den > 0 ? num / den * 3600.0 : std::nan("");
}

}  // namespace

Report run_soak(const BenchOptions& options) {
  Report report;
  report.mode = "soak";
  WorkDir dir(options.work_dir, "soak");
  const bool fifo = can_use_fifo(options.priority);
  if (!fifo) {
    report.notes.push_back(
        "SCHED_FIFO not permitted: the daemon's control thread and the robots "
        "run SCHED_OTHER (figures are then load-dependent)");
  }
  // Every thread of this process and of the daemon (DDS threads included) runs SCHED_FIFO
  // below the daemon's control thread: the figures then measure the daemon, not the CPU share
  // left by the compilers and benchmarks running beside it.
  const int dds_priority =
      options.dds_priority < 0 ? (fifo ? options.priority - 5 : 0) : options.dds_priority;
  const bool dds_fifo = enter_fifo(dds_priority);
  report.notes.push_back(dds_fifo
                             ? "every thread of the bench and of fuzzynavd ran SCHED_FIFO " +
                                   std::to_string(dds_priority) + ", the daemon's control thread " +
                                   std::to_string(options.priority)
                             : "DDS threads ran SCHED_OTHER");
  DaemonSettings ds;
  ds.period_s = 1.0 / options.rate_hz;
  ds.budget_s = 0.8 * ds.period_s;
  ds.max_robots = std::max<std::size_t>(options.robots, 1);
  ds.status_rate_hz = 1.0;
  ds.fifo_priority = fifo ? options.priority : 0;
  ds.mlockall = fifo;
  if (!options.record_dir.empty()) {
    ds.record_dir = std::filesystem::absolute(options.record_dir).lexically_normal().string();
  }
  DaemonRun daemon(options, ds, dir, "soak");
  Fleet fleet(daemon.config_path(), options.backend, options.robots, options.readings, "soak");
  require_discovery(fleet, daemon, dir, "soak");
  fleet.publish_goals();
  std::atomic<std::uint64_t> unqueued{0};
  // The robots publish at the loop rate; one priority below the daemon's control thread.
  // A sample that cannot be queued before the next slot is dropped (and counted).
  const auto period_ns = static_cast<std::int64_t>(1e9 / options.rate_hz);
  Ticker ticker(options.rate_hz, fifo ? options.priority - 1 : 0, [&](std::int64_t slot_ns) {
    unqueued.fetch_add(fleet.publish_all(slot_ns + period_ns));
  });
  // Warm-up: every robot active (statuses at 1 Hz).
  const std::int64_t warm_end = monotonic_ns() + 15'000'000'000;
  while (fleet_counters(fleet).active < options.robots && monotonic_ns() < warm_end &&
         !g_stop_requested.load()) {
    sleep_interruptible(0.1);
  }
  const FleetCounters warm = fleet_counters(fleet);
  if (warm.active < options.robots) {
    report.notes.push_back("only " + std::to_string(warm.active) + " of " +
                           std::to_string(options.robots) + " robots active after warm-up");
  }
  const std::string csv_path = dir.file("soak_samples.csv");
  std::ofstream csv(csv_path);
  csv << "t_s,rss_kb,hwm_kb,cpu_s,cycles,overruns,skipped_slots,invalid_samples,stale_events,"
         "deadline_missed,commands_received\n";
  std::vector<SoakSample> samples;
  const std::int64_t t0 = monotonic_ns();
  const auto commands_received = [&] {
    return fleet.robot_transport()
        .counters()
        .received[static_cast<std::size_t>(server::transport::Topic::kCommand)];
  };
  const std::uint64_t commands0 = commands_received();
  auto take_sample = [&] {
    SoakSample s;
    s.t_s = static_cast<double>(monotonic_ns() - t0) / 1e9;
    s.proc = proc_sample(daemon.pid());
    s.counters = fleet_counters(fleet);
    s.commands = commands_received() - commands0;
    samples.push_back(s);
    csv << s.t_s << "," << s.proc.rss_kb << "," << s.proc.hwm_kb << "," << s.proc.cpu_s << ","
        << s.counters.cycles << "," << s.counters.overruns << "," << s.counters.skipped_slots << ","
        << s.counters.invalid_samples << "," << s.counters.stale_events << ","
        << s.counters.deadline_missed << "," << s.commands << "\n";
    csv.flush();
    std::printf(
        "soak t=%7.1f s  rss %6lld kB  cycles %llu  overruns %llu  skipped %llu  "
        "invalid %llu  stale %llu  commands %llu\n",
        s.t_s, static_cast<long long>(s.proc.rss_kb),
        static_cast<unsigned long long>(s.counters.cycles),
        static_cast<unsigned long long>(s.counters.overruns - warm.overruns),
        static_cast<unsigned long long>(s.counters.skipped_slots - warm.skipped_slots),
        static_cast<unsigned long long>(s.counters.invalid_samples),
        static_cast<unsigned long long>(s.counters.stale_events),
        static_cast<unsigned long long>(s.commands));
    std::fflush(stdout);
  };
  take_sample();
  bool daemon_alive = true;
  while (!g_stop_requested.load()) {
    const double elapsed = static_cast<double>(monotonic_ns() - t0) / 1e9;
    if (elapsed >= options.seconds) {
      break;
    }
    if (!sleep_interruptible(std::min(options.sample_s, options.seconds - elapsed))) {
      break;
    }
    if (!daemon.running()) {
      daemon_alive = false;
      break;
    }
    take_sample();
  }
  // Let the last statuses (1 Hz) catch up with the last cycles before the final figures.
  sleep_interruptible(1.2);
  take_sample();
  ticker.stop();
  const double wall_s = samples.back().t_s;
  const SoakSample& first = samples.front();
  const SoakSample& last = samples.back();
  std::int64_t rss_max = 0;
  for (const auto& s : samples) {
    rss_max = std::max(rss_max, s.proc.rss_kb);
  }
  const double slope = rss_slope_kb_per_h(samples);
  // Loop-wide timing since the daemon started, from the newest status.
  server::transport::TimingSummary lateness;
  server::transport::TimingSummary compute;
  if (const server::transport::StatusSample* s0 = fleet.status(0)) {
    lateness = s0->lateness;
    compute = s0->compute;
  }
  // Recording (--record): drops counted by the daemon per robot, in the newest statuses.
  std::uint64_t records_dropped = 0;
  for (std::size_t i = 0; i < options.robots; ++i) {
    if (const server::transport::StatusSample* s = fleet.status(i)) {
      records_dropped += s->records_dropped;
    }
  }
  const auto exit_code = daemon.stop();
  const std::uint64_t overruns = last.counters.overruns - warm.overruns;
  const std::uint64_t skipped = last.counters.skipped_slots - warm.skipped_slots;
  const std::uint64_t deadline = last.counters.deadline_missed - warm.deadline_missed;
  const double expected_commands = wall_s * options.rate_hz * static_cast<double>(options.robots);

  Table t;
  t.title = "soak: " + std::to_string(options.robots) + " robots at " +
            fmt_num(options.rate_hz, 0) + " Hz, " + fmt_num(wall_s, 0) + " s, " + options.backend;
  t.header = {"figure", "value"};
  t.rows = {
      {"daemon RSS first sample (kB)", std::to_string(first.proc.rss_kb)},
      {"daemon RSS last sample (kB)", std::to_string(last.proc.rss_kb)},
      {"RSS growth (kB)", std::to_string(last.proc.rss_kb - first.proc.rss_kb)},
      {"RSS max (kB)", std::to_string(rss_max)},
      {"RSS trend (kB/h, least squares)", fmt_num(slope, 1)},
      {"daemon CPU (% of one core)",
       fmt_num(100.0 * (last.proc.cpu_s - first.proc.cpu_s) / std::max(wall_s, 1e-9), 1)},
      {"loop cycles", std::to_string(last.counters.cycles - first.counters.cycles)},
      {"deadline misses (overruns)", std::to_string(overruns)},
      {"skipped slots", std::to_string(skipped)},
      {"invalid samples", std::to_string(last.counters.invalid_samples)},
      {"stale verdicts", std::to_string(last.counters.stale_events)},
      {"DDS requested-deadline misses (service)", std::to_string(deadline)},
      {"commands received / expected",
       std::to_string(last.commands) + " / " + fmt_num(expected_commands, 0)},
      {"robot ticks late (bench side)", std::to_string(ticker.late_ticks())},
      {"samples not queued (bench side)", std::to_string(unqueued.load())},
      {"loop lateness p50 / p99 / max (us, whole run)", fmt_num(lateness.p50_us) + " / " +
                                                            fmt_num(lateness.p99_us) + " / " +
                                                            fmt_num(lateness.max_us)},
      {"cycle compute p50 / p99 / max (us, whole run)",
       fmt_num(compute.p50_us) + " / " + fmt_num(compute.p99_us) + " / " + fmt_num(compute.max_us)},
      {"daemon exit code", exit_code ? std::to_string(*exit_code) : "killed"},
  };
  if (!options.record_dir.empty()) {
    // The daemon's last words on it: "recording: N cycles in F file(s), B bytes; D dropped
    // (queue full), L lost (write errors: E)".
    // sscanf, not std::regex: GCC 12's <regex> trips -Werror=maybe-uninitialized under the
    // asan preset (as in tests/integration/test_clients.hpp).
    const std::string log = daemon.log();
    std::array<unsigned long long, 7> v{};  // v[1..6]: the six numbers, in the line's order
    bool found = false;
    for (std::size_t at = log.find("recording: "); at != std::string::npos && !found;
         at = log.find("recording: ", at + 1)) {
      found = std::sscanf(log.c_str() + at,
                          "recording: %llu cycles in %llu file(s), %llu bytes; %llu dropped "
                          "(queue full), %llu lost (write errors: %llu)",
                          &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]) == 6;
    }
    const auto field = [&](int i) -> std::uint64_t {
      return found ? static_cast<std::uint64_t>(v[static_cast<std::size_t>(i)]) : 0;
    };
    const auto text = [&](int i) { return std::to_string(field(i)); };
    const double robot_hours = static_cast<double>(options.robots) * wall_s / 3600.0;
    const double bytes = static_cast<double>(field(3));
    t.rows.push_back({"recorded cycles (daemon)", found ? text(1) : "no summary in its log"});
    t.rows.push_back({"recording files / bytes", found ? text(2) + " / " + text(3) : "-"});
    t.rows.push_back({"records dropped (statuses / daemon)",
                      std::to_string(records_dropped) + " / " + (found ? text(4) : "-")});
    t.rows.push_back({"records lost to write errors", found ? text(5) : "-"});
    t.rows.push_back({"file size per robot-hour (MB)", fmt_num(bytes / robot_hours / 1e6, 1)});
    t.rows.push_back({"recorded bytes per cycle",
                      fmt_num(bytes / std::max(1.0, static_cast<double>(field(1))), 0)});
    Json& r = report.json["record"];
    r["dir"] = ds.record_dir;
    r["cycles"] = field(1);
    r["files"] = field(2);
    r["bytes"] = field(3);
    r["dropped_status"] = records_dropped;
    r["dropped"] = field(4);
    r["lost"] = field(5);
    r["write_errors"] = field(6);
    r["mb_per_robot_hour"] = bytes / robot_hours / 1e6;
    if (!found || records_dropped + field(4) + field(5) + field(6) > 0) {
      report.targets_met = false;
      report.notes.push_back(found ? "records were dropped or lost"
                                   : "no recording summary in the daemon's log");
    }
  }
  report.tables.push_back(t);
  if (!daemon_alive) {
    report.notes.push_back("the daemon exited during the soak (log kept in " + dir.path() + ")");
    report.targets_met = false;
    dir.keep();
  }
  if (overruns + skipped + last.counters.invalid_samples + last.counters.stale_events > 0) {
    report.targets_met = false;
  }
  Json& j = report.json;
  j["mode"] = "soak";
  j["backend"] = options.backend;
  j["robots"] = static_cast<std::uint64_t>(options.robots);
  j["rate_hz"] = options.rate_hz;
  j["seconds"] = wall_s;
  j["sched_fifo"] = fifo;
  j["dds_sched_fifo_priority"] = dds_fifo ? dds_priority : 0;
  j["rss_first_kb"] = first.proc.rss_kb;
  j["rss_last_kb"] = last.proc.rss_kb;
  j["rss_growth_kb"] = last.proc.rss_kb - first.proc.rss_kb;
  j["rss_max_kb"] = rss_max;
  j["rss_trend_kb_per_h"] = slope;
  j["cpu_percent"] = 100.0 * (last.proc.cpu_s - first.proc.cpu_s) / std::max(wall_s, 1e-9);
  j["cycles"] = last.counters.cycles - first.counters.cycles;
  j["overruns"] = overruns;
  j["skipped_slots"] = skipped;
  j["invalid_samples"] = last.counters.invalid_samples;
  j["stale_events"] = last.counters.stale_events;
  j["dds_deadline_missed"] = deadline;
  j["commands_received"] = last.commands;
  j["commands_expected"] = expected_commands;
  j["bench_late_ticks"] = ticker.late_ticks();
  j["bench_unqueued"] = unqueued.load();
  j["lateness_us"]["p50"] = lateness.p50_us;
  j["lateness_us"]["p99"] = lateness.p99_us;
  j["lateness_us"]["max"] = lateness.max_us;
  j["compute_us"]["p50"] = compute.p50_us;
  j["compute_us"]["p99"] = compute.p99_us;
  j["compute_us"]["max"] = compute.max_us;
  j["daemon_exit_code"] = exit_code ? Json(*exit_code) : Json();
  j["samples_csv"] = csv_path;
  Json rss = Json::array();
  for (const auto& s : samples) {
    Json row = Json::array();
    row.push(s.t_s);
    row.push(s.proc.rss_kb);
    rss.push(row);
  }
  j["rss_kb_series"] = rss;
  return report;
}

}  // namespace fuzzynav::bench
