#include "server/lifecycle/signal_watch.hpp"

#include <pthread.h>

#include <cerrno>
#include <csignal>
#include <ctime>
#include <system_error>

namespace fuzzynav::server::lifecycle {

namespace {
sigset_t service_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  sigaddset(&set, SIGUSR1);
  return set;
}
}  // namespace

void block_service_signals() {
  const sigset_t set = service_signals();
  if (const int rc = pthread_sigmask(SIG_BLOCK, &set, nullptr); rc != 0) {
    throw std::system_error(rc, std::generic_category(), "pthread_sigmask");
  }
}

SignalEvent wait_for_signal(std::chrono::milliseconds timeout) {
  const sigset_t set = service_signals();
  const auto ms = timeout.count();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ms / 1000);
  ts.tv_nsec = static_cast<long>((ms % 1000) * 1'000'000);
  const int sig = sigtimedwait(&set, nullptr, &ts);
  if (sig == SIGTERM || sig == SIGINT) {
    return SignalEvent::kStop;
  }
  if (sig == SIGHUP) {
    return SignalEvent::kReload;
  }
  if (sig == SIGUSR1) {
    return SignalEvent::kTimingMark;
  }
  return SignalEvent::kNone;  // timeout or EINTR
}

}  // namespace fuzzynav::server::lifecycle
