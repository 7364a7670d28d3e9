#pragma once
// Signals without handlers: SIGTERM, SIGINT, SIGHUP and SIGUSR1 are blocked in every thread
// (call block_service_signals() before starting any) and collected with sigtimedwait by the
// supervisor, so no code runs in signal context. SIGUSR1 opens, and the next one closes, the
// control loop's timing window (loop.timing_report's "window").
#include <chrono>

namespace fuzzynav::server::lifecycle {

enum class SignalEvent { kNone, kStop, kReload, kTimingMark };

// Blocks the service's signals in the calling thread; threads created afterwards inherit it.
void block_service_signals();
// Waits up to `timeout` for one of them.
SignalEvent wait_for_signal(std::chrono::milliseconds timeout);

}  // namespace fuzzynav::server::lifecycle
