#pragma once
// cyclictest (rt-tests) as the reference for wake-up lateness: run as a child process with
// the same priority, period and duration as the daemon's loop, its histogram parsed.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "tests/bench/latency/distribution.hpp"
#include "tests/support/child_process.hpp"

namespace fuzzynav::bench {

struct CyclictestResult {
  Distribution latency;  // 1 us buckets; overflows counted at the exact maximum
  std::uint64_t overflows = 0;
  std::int64_t max_us = 0;
  std::string error;  // empty when the run and its parse succeeded
};

// Parses the output of `cyclictest -q -h N -t1` (one thread). Exposed for the smoke test.
CyclictestResult parse_cyclictest(const std::string& text);

class Cyclictest {
 public:
  // Starts `cyclictest -m -p P -i period_us -D seconds -q -h hist_max_us -t1`.
  Cyclictest(int priority, std::int64_t period_us, int seconds, std::int64_t hist_max_us,
             const std::string& log_prefix);
  // Waits for it to finish (bounded: its duration + 15 s) and parses its output.
  CyclictestResult finish(double timeout_s);

 private:
  std::unique_ptr<testing::ChildProcess> process_;
};

[[nodiscard]] std::string find_cyclictest();  // empty when not installed

}  // namespace fuzzynav::bench
