#pragma once
// loop.timing_report: the control loop's full timing record, written once at a clean exit
// (after the control thread has joined, so the histograms are read without a race). The
// status topic carries p50/p99/max only; this file keeps every bucket, so a reader can take
// any percentile (p99.9) and draw the histogram.
//
//   {"cycles":N,"event_cycles":N,"overruns":N,"skipped_slots":N,
//    "lateness":{"count":N,"max_ns":N,"p50_ns":N,"p99_ns":N,"p999_ns":N,
//                "buckets":[[upper_edge_ns,count],...]},          // non-empty buckets only
//    "compute":{...},"slack":{...},"reaction":{...},
//    "window":{"marks":N,"open":B,"cycles":N,"overruns":N,          // after a SIGUSR1 only
//              "lateness":{...},"compute":{...},"reaction":{...}}}
#include <string>

#include "server/control/control_loop.hpp"
#include "server/control/timing_histogram.hpp"

namespace fuzzynav::server::control {

// One histogram as the JSON object above.
[[nodiscard]] std::string histogram_json(const TimingHistogram& h);
// The whole report of a stopped loop.
[[nodiscard]] std::string timing_report_json(const ControlLoop& loop);
// Writes timing_report_json(loop) to `path` (replaced atomically through a temporary file);
// throws std::runtime_error naming the path on failure.
void write_timing_report(const std::string& path, const ControlLoop& loop);

}  // namespace fuzzynav::server::control
