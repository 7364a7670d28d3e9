#include "server/lifecycle/systemd_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>

namespace fuzzynav::server::lifecycle {

SystemdNotifier::SystemdNotifier() {
  // Read once at start-up, before any thread that could modify the environment.
  const char* socket = std::getenv("NOTIFY_SOCKET");  // NOLINT(concurrency-mt-unsafe)
  enabled_ = socket != nullptr && socket[0] != '\0';
  std::uint64_t usec = 0;
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0) {
    watchdog_ns_ = static_cast<std::int64_t>(usec) * 1000;
  }
}

void SystemdNotifier::send(const std::string& state) const noexcept {
  if (enabled_) {
    (void)sd_notify(0, state.c_str());
  }
}

void SystemdNotifier::ready() const noexcept {
  send("READY=1");
}
void SystemdNotifier::watchdog() const noexcept {
  send("WATCHDOG=1");
}
void SystemdNotifier::status(const std::string& text) const noexcept {
  send("STATUS=" + text);
}
void SystemdNotifier::reloading() const noexcept {
  send("RELOADING=1");
}
void SystemdNotifier::stopping() const noexcept {
  send("STOPPING=1");
}

}  // namespace fuzzynav::server::lifecycle
