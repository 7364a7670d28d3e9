#pragma once
// The modes of fuzzynav-bench; each runs to completion (or a stop request) and returns its
// report. They throw std::runtime_error when the set-up fails (no daemon, no discovery).
#include <cstdint>
#include <optional>
#include <string>

#include "tests/bench/latency/bench_env.hpp"
#include "tests/bench/latency/report.hpp"

namespace fuzzynav::bench {

Report run_loop(const BenchOptions& options);
Report run_e2e(const BenchOptions& options);
Report run_scale(const BenchOptions& options);
Report run_memory(const BenchOptions& options);
Report run_soak(const BenchOptions& options);
// The hidden echo peer of e2e's raw DDS ping-pong (a second process of the tool).
int run_pong(const BenchOptions& options, const std::string& qos, const std::string& topic_prefix);

// The fleet load of e2e's fleet row (a second process of the tool, every thread at
// `fifo_priority`, 0: SCHED_OTHER): options' fleet_robots robots at fleet_rate_hz to the daemon
// of `daemon_config`, for at most options.seconds or until SIGTERM; its health in `status_file`
// (read_fleet_status).
struct FleetLoadStatus {
  std::size_t active = 0;       // robots whose newest status from the daemon says active
  std::size_t with_status = 0;  // robots with a status at all
  std::uint64_t ticks = 0;      // clock slices run
  std::uint64_t late = 0;       // slices whose publications overran into the next one
  std::uint64_t skipped = 0;    // slices skipped
  std::uint64_t published = 0;  // pose + sonar pairs queued
  std::uint64_t unqueued = 0;   // pairs not queued within their slice
  std::int64_t stamp_ns = 0;    // CLOCK_MONOTONIC when written
};
int run_fleet_load(const BenchOptions& options, const std::string& daemon_config,
                   const std::string& status_file, int fifo_priority);
[[nodiscard]] std::optional<FleetLoadStatus> read_fleet_status(const std::string& path);

}  // namespace fuzzynav::bench
