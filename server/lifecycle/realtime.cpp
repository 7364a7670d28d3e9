#include "server/lifecycle/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>

#include <cerrno>
#include <system_error>

namespace fuzzynav::server::lifecycle {

void apply_memory_lock(const config::RealtimeConfig& rt, spdlog::logger& log) {
  if (!rt.lock_memory) {
    return;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    log.warn("realtime.mlockall: not permitted ({}); continuing with pageable memory",
             std::error_code(errno, std::generic_category()).message());
  } else {
    log.info("realtime.mlockall: memory locked");
  }
}

void apply_thread_settings(const config::RealtimeConfig& rt, spdlog::logger& log) {
  if (rt.sched_fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = rt.sched_fifo_priority;
    if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0) {
      log.warn(
          "realtime.sched_fifo_priority {}: not permitted ({}); the control thread stays "
          "SCHED_OTHER",
          rt.sched_fifo_priority, std::error_code(rc, std::generic_category()).message());
    } else {
      log.info("control thread: SCHED_FIFO priority {}", rt.sched_fifo_priority);
    }
  }
  if (rt.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(rt.cpu), &set);
    if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set); rc != 0) {
      log.warn("realtime.cpu {}: cannot pin the control thread ({}); it may run on any CPU", rt.cpu,
               std::error_code(rc, std::generic_category()).message());
    } else {
      log.info("control thread: pinned to CPU {}", rt.cpu);
    }
  }
}

}  // namespace fuzzynav::server::lifecycle
