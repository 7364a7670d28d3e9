#pragma once
// The raw DDS echo of e2e, in a process of its own (`fuzzynav-bench pong`): it reads
// <prefix>/sonar and, in the reader's listener, writes a SteeringCommand echoing the scan's
// robot id, seq and stamp on <prefix>/cmd, with the same QoS (profiles or Cyclone config) as
// the daemon. What separates it from fuzzynavd is exactly the daemon: mailboxes, control
// thread wake-up, planner, outbox and publisher thread.
#include <atomic>
#include <cstdint>
#include <string>

namespace fuzzynav::bench {

struct PongOptions {
  std::string backend;
  std::string qos_file;  // Fast DDS profiles XML or the Cyclone config
  int domain_id = 0;
  std::string topic_prefix = "fuzzynav";
};

// Run until `stop`; return the number of echoes written. Throw std::runtime_error on set-up.
// Fast DDS keeps every loaded XML profile process-wide and refuses a second file with the
// same profile names: before a transport on another profile file (e2e's UDP vs SHM) the loaded
// profiles are dropped, so that file's load takes effect. Call with no participant alive.
void forget_fastdds_profiles();

std::uint64_t run_fastdds_pong(const PongOptions& options, const std::atomic<bool>& stop);
std::uint64_t run_cyclonedds_pong(const PongOptions& options, const std::atomic<bool>& stop);

}  // namespace fuzzynav::bench
