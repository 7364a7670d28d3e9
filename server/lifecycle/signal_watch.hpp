#pragma once
// Signals without handlers: SIGTERM, SIGINT and SIGHUP are blocked in every thread (call
// block_service_signals() before starting any) and collected with sigtimedwait by the
// supervisor, so no code runs in signal context.
#include <chrono>

namespace fuzzynav::server::lifecycle {

enum class SignalEvent { kNone, kStop, kReload };

// Blocks the service's signals in the calling thread; threads created afterwards inherit it.
void block_service_signals();
// Waits up to `timeout` for one of them.
SignalEvent wait_for_signal(std::chrono::milliseconds timeout);

}  // namespace fuzzynav::server::lifecycle
