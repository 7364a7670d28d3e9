// fuzzynav-bench: latency, deadline, scale, memory and soak figures of fuzzynavd, measured
// against the real daemon (a child process on its own DDS domain) over the real transport.
//   fuzzynav-bench loop|e2e|scale|memory|soak [--seconds S] [--json OUT] [--md OUT]
//                  [--svg-dir DIR] [--backend fastdds|cyclonedds] ...
//   fuzzynav-bench loop|e2e ... [--repeat N]
//   fuzzynav-bench e2e ... [--samples N] [--transports udp|shm ...] [--fleet-robots N]
//                  [--fleet-rate-hz R]
// e2e adds a fleet-load row per setup: the event-mode reaction p99 of one robot while N other
// robots (default 500; 0: no row) publish at R Hz (default 20) to the same daemon.
// loop and e2e measure everything N times (default 5, 1..50), each run complete and
// independent, and decide each verdict by the median of the N runs' figures, printing one row
// per run and a verdict row with the median and the spread (min, max, every run's figure).
// Prints the figures (Markdown) on stdout; exit 0 when the run completed (whether or not the
// targets were met: the report says), 1 on a set-up failure, 2 on bad flags.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <map>
#include <string>

#include "tests/bench/latency/modes.hpp"

namespace {

using fuzzynav::bench::BenchOptions;
using fuzzynav::bench::Report;

CLI::Option* add_common(CLI::App& app, BenchOptions& o, bool both_backends = false) {
  app.add_option("--seconds", o.seconds, "duration per measurement, s")
      ->check(CLI::Range(0.5, 86400.0));
  app.add_option("--json", o.json_path, "write the figures as JSON here");
  app.add_option("--md", o.md_path, "write the Markdown tables here");
  app.add_option("--svg-dir", o.svg_dir, "write histograms as SVG into this folder");
  CLI::Option* backend = both_backends
                             ? app.add_option("--backend", o.backend, "DDS backend (default: both)")
                                   ->check(CLI::IsMember({"fastdds", "cyclonedds", "both"}))
                             : app.add_option("--backend", o.backend, "DDS backend")
                                   ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--priority", o.priority, "SCHED_FIFO priority (daemon control thread)")
      ->check(CLI::Range(1, 98));
  app.add_option("--domain", o.domain_id, "DDS domain id (default: from the pid, 100..229)")
      ->check(CLI::Range(0, 232));
  app.add_option("--work-dir", o.work_dir, "keep configs and logs here (default: temporary)");
  app.add_option("--daemon", o.daemon_path, "fuzzynavd executable (default: beside this tool)");
  app.add_option("--readings", o.readings, "sonar readings per scan")->check(CLI::Range(1, 256));
  app.add_option(
         "--planner-mode", o.planner_mode,
         "the fuzzy planner's mode in the daemon (default: config/planner.yaml's, navigator)")
      ->check(CLI::IsMember({"navigator", "paper", "escape"}));
  return backend;
}

// loop and e2e: on this VM one p99 is decided by host stalls, so their verdicts take the
// median over repeated runs.
void add_repeat(CLI::App& app, BenchOptions& o) {
  app.add_option("--repeat", o.repeat,
                 "complete runs per verdict; the median of their figures decides (default 5)")
      ->check(CLI::Range(1, 50));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fuzzynav-bench: latency, deadline, scale, memory and soak benchmarks of fuzzynavd"};
  app.require_subcommand(1);
  BenchOptions o;
  std::map<std::string, std::function<Report(const BenchOptions&)>> modes;

  auto* soak = app.add_subcommand("soak",
                                  "long run at rate_hz with N robots: RSS growth, "
                                  "misses, invalid samples, stale verdicts");
  add_common(*soak, o);
  soak->add_option("--robots", o.robots, "robots")->check(CLI::Range(1, 1024));
  soak->add_option("--rate", o.rate_hz, "loop and publishing rate, Hz")
      ->check(CLI::Range(1.0, 1000.0));
  soak->add_option("--dds-priority", o.dds_priority,
                   "SCHED_FIFO priority of every other thread of the bench and the daemon "
                   "(default: --priority - 5; 0: SCHED_OTHER)")
      ->check(CLI::Range(0, 97));
  soak->add_option("--sample-interval", o.sample_s, "RSS sampling interval, s")
      ->check(CLI::Range(0.1, 600.0));
  soak->add_option("--record", o.record_dir,
                   "the daemon records every robot's cycles into this folder (record:, issue "
                   "20): the figures add the records written and dropped and the bytes per "
                   "robot-hour; a dropped record misses the target");
  modes["soak"] = fuzzynav::bench::run_soak;

  auto* loop = app.add_subcommand("loop",
                                  "wake-up lateness and compute time of the daemon's "
                                  "loop next to cyclictest (same priority and period)");
  add_common(*loop, o);
  loop->add_option("--periods-ms", o.periods_ms, "loop periods, ms (default: 10 1)");
  add_repeat(*loop, o);
  modes["loop"] = fuzzynav::bench::run_loop;

  auto* e2e = app.add_subcommand("e2e",
                                 "reaction latency scan -> command: raw DDS echo, "
                                 "daemon periodic and event-triggered");
  CLI::Option* e2e_backend = add_common(*e2e, o, true);
  e2e->add_option("--samples", o.samples, "samples per path")->check(CLI::Range(10, 10000000));
  e2e->add_option("--dds-priority", o.dds_priority,
                  "SCHED_FIFO priority of every thread of the bench, the pong and the daemon "
                  "(their DDS threads included; default 70; 0: SCHED_OTHER)")
      ->check(CLI::Range(0, 97));
  e2e->add_option("--transports", o.transports, "udp and/or shm (default: both)")
      ->check(CLI::IsMember({"udp", "shm"}));
  e2e->add_option("--fleet-robots", o.fleet_robots,
                  "robots of the fleet-load row, publishing to the event-mode daemon while one "
                  "more is probed (default 500; 0: no fleet row)")
      ->check(CLI::Range(0, 100000));
  e2e->add_option("--fleet-rate-hz", o.fleet_rate_hz,
                  "pose + sonar rate of each fleet robot, Hz (default 20)")
      ->check(CLI::Range(0.1, 1000.0));
  add_repeat(*e2e, o);
  modes["e2e"] = fuzzynav::bench::run_e2e;

  auto* scale = app.add_subcommand("scale",
                                   "robots at 20 Hz, growing until a deadline miss or "
                                   "a stale input");
  add_common(*scale, o);
  scale->add_option("--start-robots", o.start_robots, "first N")->check(CLI::Range(1, 100000));
  scale->add_option("--max-robots", o.max_robots, "last N (the daemon's robots.max_robots)")
      ->check(CLI::Range(1, 100000));
  scale
      ->add_option("--dds-priority", o.dds_priority,
                   "SCHED_FIFO priority of every other thread (default 70; 0: SCHED_OTHER)")
      ->check(CLI::Range(0, 97));
  scale
      ->add_option("--attempts", o.attempts,
                   "windows per step before it counts as failed (default 1; retries are reported)")
      ->check(CLI::Range(1, 10));
  scale->add_flag("--shipped-qos", o.shipped_qos,
                  "Fast DDS profiles as shipped (default resource limits: 10 instances)");
  scale->add_flag("--no-dds-deadline", o.no_dds_deadline,
                  "Fast DDS profiles without DEADLINE QoS (its cost grows with the robots)");
  scale->add_option("--linear-from", o.linear_from, "N doubles up to here, then --step-robots")
      ->check(CLI::Range(1, 100000));
  scale
      ->add_option("--step-robots", o.step_robots, "N grows by this past --linear-from; 0: doubles")
      ->check(CLI::Range(0, 100000));
  scale
      ->add_option("--robots-per-shard", o.robots_per_shard,
                   "robots per robot-role participant (own outbox, publisher thread and clock); "
                   "0: one participant")
      ->check(CLI::Range(0, 100000));
  modes["scale"] = fuzzynav::bench::run_scale;

  auto* memory = app.add_subcommand("memory", "daemon VmRSS idle and with N robots");
  add_common(*memory, o);
  memory->add_option("--robots", o.max_robots, "robots (default: 1024)")
      ->check(CLI::Range(1, 100000));
  memory
      ->add_option("--dds-priority", o.dds_priority,
                   "SCHED_FIFO priority of every other thread (default 70; 0: SCHED_OTHER)")
      ->check(CLI::Range(0, 97));
  memory->add_flag("--shipped-qos", o.shipped_qos, "Fast DDS profiles as shipped");
  memory->add_flag("--no-dds-deadline", o.no_dds_deadline,
                   "Fast DDS profiles without DEADLINE QoS");
  memory->add_option("--robots-per-shard", o.robots_per_shard,
                     "robots per robot-role participant; 0: one participant");
  modes["memory"] = fuzzynav::bench::run_memory;

  // The raw DDS echo peer of e2e: a second process of the tool, not for direct use.
  auto* pong = app.add_subcommand("pong", "")->group("");
  std::string pong_qos;
  std::string pong_prefix = "fuzzynav";
  pong->add_option("--backend", o.backend)->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  pong->add_option("--qos", pong_qos)->required();
  pong->add_option("--domain", o.domain_id)->required();
  pong->add_option("--prefix", pong_prefix);
  // The fleet load of e2e's fleet row: a second process of the tool, not for direct use.
  auto* fleet = app.add_subcommand("fleet", "")->group("");
  std::string fleet_config;
  std::string fleet_status;
  int fleet_priority = 0;
  fleet->add_option("--backend", o.backend)->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  fleet->add_option("--config", fleet_config)->required();
  fleet->add_option("--status-file", fleet_status)->required();
  fleet->add_option("--robots", o.fleet_robots)->check(CLI::Range(1, 100000));
  fleet->add_option("--rate-hz", o.fleet_rate_hz)->check(CLI::Range(0.1, 1000.0));
  fleet->add_option("--readings", o.readings)->check(CLI::Range(1, 256));
  fleet->add_option("--seconds", o.seconds, "lifetime bound, s")->check(CLI::Range(1.0, 86400.0));
  fleet->add_option("--fifo-priority", fleet_priority)->check(CLI::Range(0, 97));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (auto* sub : app.get_subcommands()) {
    o.mode = sub->get_name();
  }
  fuzzynav::bench::install_stop_handler();
  if (o.mode == "e2e" && e2e_backend->count() == 0) {
    o.backend = "both";
  }
  try {
    if (o.mode == "pong") {
      return fuzzynav::bench::run_pong(o, pong_qos, pong_prefix);
    }
    if (o.mode == "fleet") {
      return fuzzynav::bench::run_fleet_load(o, fleet_config, fleet_status, fleet_priority);
    }
    const Report report = modes.at(o.mode)(o);
    const std::string md = report.markdown();
    std::fwrite(md.data(), 1, md.size(), stdout);
    fuzzynav::bench::write_outputs(report, o.md_path, o.json_path, o.svg_dir);
    std::printf("%s: targets %s\n", o.mode.c_str(), report.targets_met ? "met" : "NOT met");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzzynav-bench %s: %s\n", o.mode.c_str(), e.what());
    return 1;
  }
  return 0;
}
