#pragma once
// sd_notify(3) for fuzzynavd: READY=1 after the first control cycle, WATCHDOG=1 only while the
// control loop makes progress, STATUS= summaries, RELOADING=1 and STOPPING=1. Without
// NOTIFY_SOCKET every call is a no-op. Never called from the control thread.
#include <cstdint>
#include <string>

namespace fuzzynav::server::lifecycle {

class SystemdNotifier {
 public:
  SystemdNotifier();

  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  // WATCHDOG_USEC as ns, 0 when the watchdog is off.
  [[nodiscard]] std::int64_t watchdog_interval_ns() const noexcept { return watchdog_ns_; }

  void ready() const noexcept;
  void watchdog() const noexcept;
  void status(const std::string& text) const noexcept;
  void reloading() const noexcept;
  void stopping() const noexcept;

 private:
  void send(const std::string& state) const noexcept;
  bool enabled_ = false;
  std::int64_t watchdog_ns_ = 0;
};

// Decides from the loop's progress counter whether a WATCHDOG=1 is deserved: only when the
// counter moved since the previous ping (a stuck loop must let systemd kill the service).
class WatchdogGate {
 public:
  explicit WatchdogGate(std::int64_t interval_ns) noexcept : interval_ns_(interval_ns) {}
  // True when a ping is due at now_ns and the loop progressed since the last ping.
  bool should_ping(std::uint64_t progress, std::int64_t now_ns) noexcept {
    if (interval_ns_ <= 0 || now_ns < next_ns_) {
      return false;
    }
    if (progress == last_progress_) {
      return false;  // stalled: stay silent until it moves again
    }
    last_progress_ = progress;
    next_ns_ = now_ns + interval_ns_ / 2;  // sd_watchdog_enabled(3): ping at half the interval
    return true;
  }

 private:
  std::int64_t interval_ns_;
  std::int64_t next_ns_ = 0;
  std::uint64_t last_progress_ = 0;
};

}  // namespace fuzzynav::server::lifecycle
