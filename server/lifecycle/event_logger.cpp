#include "server/lifecycle/event_logger.hpp"

#include <spdlog/async.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

namespace fuzzynav::server::lifecycle {

using control::LoopEventKind;

std::shared_ptr<spdlog::logger> make_service_logger(const std::string& level) {
  if (spdlog::thread_pool() == nullptr) {
    spdlog::init_thread_pool(8192, 1);
  }
  auto logger = spdlog::get("fuzzynavd");
  if (!logger) {
    logger = spdlog::create_async_nb<spdlog::sinks::stderr_sink_mt>("fuzzynavd");
  }
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);  // the recorder's writer thread logs through it too
  return logger;
}

EventLogger::EventLogger(control::ControlLoop& loop, std::shared_ptr<spdlog::logger> logger,
                         std::int64_t rate_limit_ns)
    : loop_(loop), logger_(std::move(logger)), rate_limit_ns_(rate_limit_ns) {}

namespace {
// Lines per event kind per rate-limit interval, across robots.
constexpr std::uint32_t kLinesPerKind = 10;
// Per-robot limits tracked before lapsed ones are pruned.
constexpr std::size_t kMaxTrackedLimits = 1024;
}  // namespace

void EventLogger::poll(std::int64_t now_ns) {
  control::LoopEvent e;
  while (loop_.events().pop(e)) {
    KindWindow& window = kinds_[static_cast<std::size_t>(e.kind) % kinds_.size()];
    if (now_ns >= window.end_ns) {
      window.end_ns = now_ns + rate_limit_ns_;
      window.lines = 0;
    }
    if (window.lines >= kLinesPerKind) {
      ++window.suppressed;
      continue;
    }
    if (limits_.size() >= kMaxTrackedLimits) {
      prune(now_ns);
    }
    Limit& limit = limits_[{e.kind, std::string(e.robot_id.view())}];
    if (now_ns < limit.next_ns) {
      ++limit.suppressed;
      continue;
    }
    log(e, limit.suppressed + window.suppressed);
    limit.suppressed = 0;
    window.suppressed = 0;
    ++window.lines;
    limit.next_ns = now_ns + rate_limit_ns_;
  }
}

void EventLogger::prune(std::int64_t now_ns) {
  for (auto it = limits_.begin(); it != limits_.end();) {
    if (it->second.next_ns <= now_ns) {
      // Its suppressed count is reported with the kind's next line.
      kinds_[static_cast<std::size_t>(it->first.first) % kinds_.size()].suppressed +=
          it->second.suppressed;
      it = limits_.erase(it);
    } else {
      ++it;
    }
  }
}

void EventLogger::log(const control::LoopEvent& e, std::uint64_t suppressed) {
  const std::string_view id = e.robot_id.view();
  const std::string_view what = control::to_string(e.kind);
  const auto more =
      suppressed == 0 ? std::string() : fmt::format(" (+{} similar suppressed)", suppressed);
  switch (e.kind) {
    case LoopEventKind::kRobotAppeared:
    case LoopEventKind::kGoalReached:
    case LoopEventKind::kInputFresh:
    case LoopEventKind::kOverrunRecovered:
      logger_->info("robot {}: {}{}", id, what, more);
      break;
    case LoopEventKind::kConfigSwapped:
      logger_->info("{}{}", what, more);
      break;
    case LoopEventKind::kGoalSet:
      if (!e.goal.active) {
        logger_->info("robot {}: goal cleared{}", id, more);
      } else {
        logger_->info("robot {}: {} ({:.3f}, {:.3f}) m{}", id, what, e.goal.x_m, e.goal.y_m, more);
      }
      break;
    case LoopEventKind::kRobotExpired:
      logger_->warn("robot {}: {} after {:.1f} s without input; slot freed{}", id, what,
                    static_cast<double>(e.age_ns) / 1e9, more);
      break;
    case LoopEventKind::kRobotEvicted:
      logger_->warn("robot {}: {}, last heard {:.1f} s ago{}", id, what,
                    static_cast<double>(e.age_ns) / 1e9, more);
      break;
    case LoopEventKind::kInputStale:
      if (e.count > 0) {
        logger_->warn("robot {}: {} ({}, {:.0f} ms old; seq {} repeated {} times): safe stop{}", id,
                      what, control::to_string(e.input), static_cast<double>(e.age_ns) / 1e6, e.seq,
                      e.count, more);
      } else {
        logger_->warn("robot {}: {} ({}, {:.0f} ms old): safe stop{}", id, what,
                      control::to_string(e.input), static_cast<double>(e.age_ns) / 1e6, more);
      }
      break;
    case LoopEventKind::kSeqRegressed:
      logger_->warn("robot {}: {} on {} ({} after {}): counted, taken as a sensor restart{}", id,
                    what, control::to_string(e.input), e.seq, e.count, more);
      break;
    case LoopEventKind::kInvalidSample:
      logger_->warn("robot {}: {} on {}: {}{}", id, what, control::to_string(e.input),
                    control::to_string(e.fault), more);
      break;
    case LoopEventKind::kOverrun:
      logger_->warn("{}: compute {:.0f} us, wake-up late {:.0f} us{}", what,
                    static_cast<double>(e.compute_ns) / 1e3,
                    static_cast<double>(e.lateness_ns) / 1e3, more);
      break;
    case LoopEventKind::kSkippedSlots:
      logger_->warn("{}: {}{}", what, e.count, more);
      break;
    case LoopEventKind::kOverrunStop:
      logger_->error("{} ({} in a row){}", what, e.count, more);
      break;
    case LoopEventKind::kOutboxFull:
      logger_->error("robot {}: {}{}", id, what, more);
      break;
    case LoopEventKind::kRobotTableFull:
      logger_->error("{}{}", what, more);
      break;
  }
}

}  // namespace fuzzynav::server::lifecycle
