#pragma once
// Real-time settings of the configuration, each falling back with one clear warning where the
// process is not permitted (no root / CAP_SYS_NICE / CAP_IPC_LOCK, or a CPU that is not ours).
#include <memory>

#include "server/config/daemon_config.hpp"

namespace spdlog {
class logger;
}

namespace fuzzynav::server::lifecycle {

// mlockall(MCL_CURRENT | MCL_FUTURE) when configured; call once, early, from main.
void apply_memory_lock(const config::RealtimeConfig& rt, spdlog::logger& log);
// SCHED_FIFO priority and CPU affinity of the calling thread (the control thread).
void apply_thread_settings(const config::RealtimeConfig& rt, spdlog::logger& log);

}  // namespace fuzzynav::server::lifecycle
