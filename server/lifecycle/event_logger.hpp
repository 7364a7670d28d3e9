#pragma once
// The non-real-time side of the control loop's events: pops the lock-free queue, rate-limits
// per event kind and robot, and per kind across robots (a churn of thousands of ids logs a few
// lines per interval); suppressed repeats are counted and reported. Memory stays bounded: the
// per-robot limits are pruned once they lapse. Logs through spdlog's asynchronous logger
// (overrun-oldest: logging never blocks anyone).
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "server/control/control_loop.hpp"

namespace spdlog {
class logger;
}

namespace fuzzynav::server::lifecycle {

// The service logger: async, stderr (journald captures it), level from the config.
std::shared_ptr<spdlog::logger> make_service_logger(const std::string& level);

class EventLogger {
 public:
  EventLogger(control::ControlLoop& loop, std::shared_ptr<spdlog::logger> logger,
              std::int64_t rate_limit_ns);
  // Drains the queue; call periodically from a non-RT thread. now_ns: monotonic.
  void poll(std::int64_t now_ns);

 private:
  struct Limit {
    std::int64_t next_ns = 0;
    std::uint64_t suppressed = 0;
  };
  struct KindWindow {
    std::int64_t end_ns = 0;
    std::uint32_t lines = 0;
    std::uint64_t suppressed = 0;
  };
  void log(const control::LoopEvent& e, std::uint64_t suppressed);
  void prune(std::int64_t now_ns);

  control::ControlLoop& loop_;
  std::shared_ptr<spdlog::logger> logger_;
  std::int64_t rate_limit_ns_;
  // Per event kind and robot: one robot's flood does not hide another robot's news.
  std::map<std::pair<control::LoopEventKind, std::string>, Limit> limits_;
  std::array<KindWindow, control::kLoopEventKindCount> kinds_{};
};

}  // namespace fuzzynav::server::lifecycle
