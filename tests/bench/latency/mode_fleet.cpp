// The fleet load of e2e's fleet row, in a process of its own (`fuzzynav-bench fleet`): N robots
// publishing pose + sonar at R Hz to the daemon of a generated config, with goals, their phases
// spread over kSlices slices of the period, at --fifo-priority (0: SCHED_OTHER), whatever the
// parent's policy. It writes
// its health to --status-file about every 200 ms (one line, replaced whole):
//   active <n> with_status <n> ticks <n> late <n> skipped <n> published <n> unqueued <n>
//   stamp_ns <CLOCK_MONOTONIC>
// and exits on SIGTERM or after --seconds, whichever comes first.
//
// Why a process of its own: in one process with the probing robot, every Fast DDS thread of
// the bench under SCHED_FIFO on the client's CPU, Fast DDS 2.9.1's asynchronous flow-controller
// thread (FlowControllerImpl::run) retries a writer's mutex with try_lock and no wait; when the
// holder is a thread of the same or a lower FIFO priority on that CPU, the holder never runs
// again and the retrying thread spins at 100 %: the fleet (and the bench's main thread, so its
// stop flag) starved, the daemon's robots went stale, SIGTERM was never acted on. Should the
// same happen in this process, it starves only the fleet (its rate and Active robots in the
// row say so), never the probe, which runs above it; its parent's SIGTERM, then SIGKILL,
// and the stop watchdog (bench_env.cpp) end it.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "tests/bench/latency/modes.hpp"
#include "tests/bench/latency/ticker.hpp"

namespace fuzzynav::bench {

namespace {

constexpr std::size_t kSlices = 10;
constexpr double kDiscoveryTimeoutS = 20.0;
constexpr std::int64_t kStatusEveryNs = 200'000'000;

void write_status(const std::string& path, const FleetLoadStatus& s) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << "active " << s.active << " with_status " << s.with_status << " ticks " << s.ticks
        << " late " << s.late << " skipped " << s.skipped << " published " << s.published
        << " unqueued " << s.unqueued << " stamp_ns " << s.stamp_ns << "\n";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);  // whole lines only for the reader
}

}  // namespace

std::optional<FleetLoadStatus> read_fleet_status(const std::string& path) {
  std::ifstream in(path);
  FleetLoadStatus s;
  std::string k[8];
  if (!(in >> k[0] >> s.active >> k[1] >> s.with_status >> k[2] >> s.ticks >> k[3] >> s.late >>
        k[4] >> s.skipped >> k[5] >> s.published >> k[6] >> s.unqueued >> k[7] >> s.stamp_ns) ||
      k[0] != "active" || k[7] != "stamp_ns") {
    return std::nullopt;
  }
  return s;
}

int run_fleet_load(const BenchOptions& options, const std::string& daemon_config,
                   const std::string& status_file, int fifo_priority) {
  // Before any thread exists, so that every thread of the fleet (its DDS threads included)
  // runs at the fleet's own priority, below the measurement's.
  leave_fifo();
  (void)enter_fifo(fifo_priority);
  const std::size_t n = options.fleet_robots;
  const std::int64_t end_ns = monotonic_ns() + static_cast<std::int64_t>(options.seconds * 1e9);
  Fleet fleet(daemon_config, options.backend, n, options.readings, "e2e_fleet");
  if (!fleet.wait_discovery(kDiscoveryTimeoutS)) {
    std::fprintf(stderr, "fleet: the daemon was not discovered within %.0f s\n",
                 kDiscoveryTimeoutS);
    return 1;
  }
  fleet.publish_goals();
  // Robot i publishes in slice i % K of the period: a steady stream, not one burst.
  const std::size_t slices = std::min(kSlices, n);
  const double tick_hz = options.fleet_rate_hz * static_cast<double>(slices);
  const auto slice_ns = static_cast<std::int64_t>(1e9 / tick_hz);
  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint64_t> unqueued{0};
  {
    Ticker clock(
        tick_hz, 0,
        [&fleet, &published, &unqueued, n, slices, slice_ns](std::int64_t slot_ns) {
          const auto slice = static_cast<std::size_t>(slot_ns / slice_ns) % slices;
          for (std::size_t i = slice; i < n; i += slices) {
            (fleet.publish_inputs(i, slot_ns + slice_ns) == 0 ? unqueued : published).fetch_add(1);
          }
        },
        0);
    while (!g_stop_requested.load() && monotonic_ns() < end_ns) {
      const FleetCounters c = fleet_counters(fleet);
      write_status(status_file,
                   {c.active, c.with_status, clock.ticks(), clock.late_ticks(),
                    clock.skipped_slots(), published.load(), unqueued.load(), monotonic_ns()});
      sleep_until_ns(monotonic_ns() + kStatusEveryNs);
    }
    clock.stop();
  }
  std::printf("fleet: %llu pose + sonar pairs published, %llu unqueued\n",
              static_cast<unsigned long long>(published.load()),
              static_cast<unsigned long long>(unqueued.load()));
  return 0;
}

}  // namespace fuzzynav::bench
