#pragma once
// fuzzynavd's supervisor: loads the configuration, starts the transport and the control
// thread, and then, on the main thread, handles signals (SIGTERM/SIGINT stop, SIGHUP reload),
// systemd notification (READY, WATCHDOG from loop progress, STATUS, STOPPING), event logging
// and the collection of retired configurations. Everything slow or fallible happens here or
// on the reload thread, never on the control thread.
#include <string>

namespace fuzzynav::server::lifecycle {

struct ServiceOptions {
  std::string config_path;       // empty: default_daemon_config_path()
  std::string backend_override;  // --backend
};

// Exit codes (sysexits.h): 0 clean stop, 78 configuration error, 69 transport unavailable.
inline constexpr int kExitOk = 0;
inline constexpr int kExitConfig = 78;
inline constexpr int kExitUnavailable = 69;

int run_service(const ServiceOptions& options);

}  // namespace fuzzynav::server::lifecycle
