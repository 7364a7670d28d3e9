#pragma once
// The non-real-time side of the control loop's events: pops the lock-free queue, rate-limits
// per event kind and robot (suppressed repeats are counted and reported), and logs through spdlog's
// asynchronous logger (overrun-oldest: logging never blocks anyone).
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
  void log(const control::LoopEvent& e, std::uint64_t suppressed);

  control::ControlLoop& loop_;
  std::shared_ptr<spdlog::logger> logger_;
  std::int64_t rate_limit_ns_;
  // Per event kind and robot: one robot's flood does not hide another robot's news.
  std::map<std::pair<control::LoopEventKind, std::string>, Limit> limits_;
};

}  // namespace fuzzynav::server::lifecycle
