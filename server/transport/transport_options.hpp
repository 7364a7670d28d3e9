#pragma once
// What a participant is (the dds: config section as data), and the transport's error type:
// for code that configures a transport without running one (config loading, its fuzzer).
#include <cstddef>
#include <stdexcept>
#include <string>

#include "server/transport/security_options.hpp"
#include "server/transport/topics.hpp"

namespace fuzzynav::server::transport {

struct TransportOptions {
  std::string backend = "fastdds";
  int domain_id = 0;
  // QoS source of truth: Fast DDS XML profiles (or the Cyclone config). Empty: the backend's
  // built-in defaults (loopback unicast discovery is then not guaranteed).
  std::string qos_file;
  std::string topic_prefix = "fuzzynav";  // topics are <prefix>/sonar, <prefix>/cmd, ...
  std::string participant_name = "fuzzynav";
  Role role = Role::kService;
  std::size_t max_robots = 64;
  // Fast DDS: false drops the profile's shared-memory transports (UDP only). true here keeps
  // the profile as written (tests and benchmarks choose through the profile file); the config
  // key dds.shared_memory defaults to false.
  bool shared_memory = true;
  bool reply_on_receive = true;  // dds.reply_on_receive (Outbox::ring_and_reply)
  bool hop_trace = false;        // dds.hop_trace (hop_trace.hpp)
  SecurityOptions security;      // off by default
};

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fuzzynav::server::transport
