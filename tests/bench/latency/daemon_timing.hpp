#pragma once
// What fuzzynav-bench reads from a stopped or running fuzzynavd besides its topics:
//  - the loop.timing_report JSON written at its clean exit (every histogram bucket, so p99.9
//    and the SVG come from the daemon's own record of its whole run);
//  - per-thread CPU time from /proc/<pid>/task/*/stat, summed by thread name, to see where a
//    robot's cost goes (DDS receive threads, the control thread, the publisher).
#include <sys/types.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "tests/bench/latency/distribution.hpp"

namespace fuzzynav::bench {

struct DaemonTiming {
  std::uint64_t cycles = 0;
  std::uint64_t event_cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_slots = 0;
  // Bucket upper edges (capped by the exact max, as the daemon's own percentiles) with counts.
  Distribution lateness;
  Distribution compute;
  Distribution reaction;
  // The window between two SIGUSR1 marks, when the report has a closed one.
  struct Window {
    std::uint64_t cycles = 0;
    std::uint64_t overruns = 0;
    Distribution lateness;
    Distribution compute;
  };
  std::optional<Window> window;
};

// nullopt when the file is missing; throws std::runtime_error (naming the file) when it is
// not a timing report.
[[nodiscard]] std::optional<DaemonTiming> read_timing_report(const std::string& path);

// utime + stime in seconds per thread name (comm) of process `pid`; threads sharing a name
// (a DDS pool) are summed.
[[nodiscard]] std::map<std::string, double> thread_cpu_s(pid_t pid);

}  // namespace fuzzynav::bench
