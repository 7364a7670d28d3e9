#pragma once
// Entry points of the backends, one per folder under server/ (fastdds/, cyclonedds/). Each
// backend library defines its function; make_transport() picks one by name.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string_view>

#include "server/transport/transport.hpp"

namespace fuzzynav::server::transport {

// Both DDS backends, listener threads: logs a sample that robot `partition`'s reader took keyed
// `robot_id` (SecurityOptions::bind_robots), `n` = Transport::count_identity_mismatch(). Logs the
// first and every 1000th, so that a flood cannot fill the log.
inline void log_refused_sample(std::string_view backend, std::string_view topic,
                               std::string_view partition, std::string_view robot_id,
                               std::uint64_t n) noexcept {
  if (n == 1 || n % 1000 == 0) {
    std::fprintf(stderr,
                 "%.*s: refused %.*s keyed '%.*s' from robot partition '%.*s' (identity "
                 "mismatch, %llu so far)\n",
                 static_cast<int>(backend.size()), backend.data(), static_cast<int>(topic.size()),
                 topic.data(), static_cast<int>(robot_id.size()), robot_id.data(),
                 static_cast<int>(partition.size()), partition.data(),
                 static_cast<unsigned long long>(n));
  }
}

// Refused samples of `t` (0 for a transport without the binding).
inline std::uint64_t identity_mismatches(const Transport& t) noexcept {
  return t.counters().identity_mismatches;
}

}  // namespace fuzzynav::server::transport

namespace fuzzynav::server::fastdds {
std::unique_ptr<transport::Transport> make_fastdds_transport(
    const transport::TransportOptions& options);
}  // namespace fuzzynav::server::fastdds

namespace fuzzynav::server::cyclonedds {
std::unique_ptr<transport::Transport> make_cyclonedds_transport(
    const transport::TransportOptions& options);
}  // namespace fuzzynav::server::cyclonedds
