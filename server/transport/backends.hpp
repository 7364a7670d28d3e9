#pragma once
// Entry points of the backends, one per folder under server/ (fastdds/, cyclonedds/). Each
// backend library defines its function; make_transport() picks one by name.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string_view>

#include "server/transport/transport.hpp"

namespace fuzzynav::server::transport {

// Mixed into both DDS backends: samples that a robot's partition carried under another
// robot's id (SecurityOptions::bind_robots), refused before they reach a table.
class RobotBinding {
 public:
  RobotBinding() = default;
  virtual ~RobotBinding() = default;
  RobotBinding(const RobotBinding&) = delete;
  RobotBinding& operator=(const RobotBinding&) = delete;
  [[nodiscard]] std::uint64_t identity_mismatches() const noexcept {
    return mismatches_.load(std::memory_order_relaxed);
  }

 protected:
  // Listener threads: counts a sample that robot `partition`'s reader took keyed `robot_id`.
  // Logs the first and every 1000th, so that a flood cannot fill the log.
  void refuse_sample(std::string_view backend, std::string_view topic, std::string_view partition,
                     std::string_view robot_id) noexcept {
    const std::uint64_t n = mismatches_.fetch_add(1, std::memory_order_relaxed) + 1;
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

 private:
  std::atomic<std::uint64_t> mismatches_{0};
};

// Refused samples of `t` (0 for a transport without the binding).
std::uint64_t identity_mismatches(const Transport& t) noexcept;

}  // namespace fuzzynav::server::transport

namespace fuzzynav::server::fastdds {
std::unique_ptr<transport::Transport> make_fastdds_transport(
    const transport::TransportOptions& options);
}  // namespace fuzzynav::server::fastdds

namespace fuzzynav::server::cyclonedds {
std::unique_ptr<transport::Transport> make_cyclonedds_transport(
    const transport::TransportOptions& options);
}  // namespace fuzzynav::server::cyclonedds
