#pragma once
// The modes of fuzzynav-bench; each runs to completion (or a stop request) and returns its
// report. They throw std::runtime_error when the set-up fails (no daemon, no discovery).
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

}  // namespace fuzzynav::bench
