#include "server/lifecycle/service.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "server/config/daemon_config.hpp"
#include "server/control/control_loop.hpp"
#include "server/control/timing_report.hpp"
#include "server/lifecycle/event_logger.hpp"
#include "server/lifecycle/realtime.hpp"
#include "server/lifecycle/signal_watch.hpp"
#include "server/lifecycle/systemd_notifier.hpp"
#include "server/record/recorded_config.hpp"
#include "server/record/recorder.hpp"
#include "server/transport/transport.hpp"

namespace fuzzynav::server::lifecycle {

namespace {

constexpr auto kSupervisorTick = std::chrono::milliseconds(20);
constexpr std::int64_t kStatusPeriodNs = 1'000'000'000;
constexpr auto kOfferTimeout = std::chrono::seconds(2);
// How often at most a daemon of a split fleet says that it ignores the other shards' robots
// (their samples keep coming, each is counted: the status line has the count).
constexpr std::int64_t kShareLogPeriodNs = 60'000'000'000;

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Keys that only take effect at start; a reload that changes them says so.
void warn_restart_only(const config::DaemonConfig& now, const config::DaemonConfig& next,
                       spdlog::logger& log) {
  auto warn = [&](const char* key) {
    log.warn("reload: {} changed; it takes effect at the next restart", key);
  };
  if (now.loop.period_ns != next.loop.period_ns || now.loop.budget_ns != next.loop.budget_ns) {
    warn("loop period/budget");
  }
  if (now.loop.trigger != next.loop.trigger) {
    warn("loop.trigger");
  }
  if (now.robots.max_robots != next.robots.max_robots) {
    warn("robots.max_robots");
  }
  if (!(now.robots.share == next.robots.share)) {
    warn("robots.serve/robots.shard (the daemon's share of the fleet)");
  }
  if (now.transport.domain_id != next.transport.domain_id ||
      now.transport.backend != next.transport.backend ||
      now.transport.qos_file != next.transport.qos_file ||
      now.transport.topic_prefix != next.transport.topic_prefix ||
      now.transport.profile != next.transport.profile ||
      now.transport.ros2 != next.transport.ros2) {
    warn("dds");
  }
  if (now.realtime.sched_fifo_priority != next.realtime.sched_fifo_priority ||
      now.realtime.cpu != next.realtime.cpu ||
      now.realtime.lock_memory != next.realtime.lock_memory) {
    warn("realtime");
  }
  if (!(now.record == next.record)) {
    warn("record");
  }
}

// Owns every configuration the control loop may hold; frees retired ones.
class ConfigKeeper {
 public:
  explicit ConfigKeeper(std::unique_ptr<config::LoadedConfig> first) : current_(first.get()) {
    owned_.push_back(std::move(first));
  }
  const config::LoadedConfig& current() const {
    const std::lock_guard lock(mutex_);
    return *current_;
  }
  const config::LoadedConfig* add(std::unique_ptr<config::LoadedConfig> next) {
    const std::lock_guard lock(mutex_);
    owned_.push_back(std::move(next));
    return owned_.back().get();
  }
  void adopted(const config::LoadedConfig* next) {
    const std::lock_guard lock(mutex_);
    current_ = next;
  }
  void release(const config::LoadedConfig* retired) {
    const std::lock_guard lock(mutex_);
    std::erase_if(owned_, [&](const auto& p) { return p.get() == retired; });
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<config::LoadedConfig>> owned_;
  const config::LoadedConfig* current_;
};

class Service {
 public:
  Service(ServiceOptions options, std::unique_ptr<config::LoadedConfig> loaded,
          std::shared_ptr<spdlog::logger> log)
      : options_(std::move(options)), log_(std::move(log)), configs_(std::move(loaded)) {}

  int run();

 private:
  void reload();
  std::string status_line() const;
  void log_outside_share(std::int64_t now_ns);
  void write_timing_report_if_asked() const;

  ServiceOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  ConfigKeeper configs_;
  SystemdNotifier notifier_;
  std::unique_ptr<transport::Transport> transport_;
  std::unique_ptr<record::Recorder> recorder_;  // record.enabled
  std::uint32_t offers_ = 0;                    // accepted offers: the loop's generation
  std::unique_ptr<control::ControlLoop> loop_;
  std::uint64_t outside_share_logged_ = 0;  // robots.serve/shard: samples ignored, as last logged
  std::int64_t next_share_log_ns_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<bool> reloading_{false};
  std::thread reload_thread_;
};

int Service::run() {
  const config::DaemonConfig& cfg = configs_.current().config;
  apply_memory_lock(cfg.realtime, *log_);
  if (cfg.record.enabled) {
    try {
      recorder_ = std::make_unique<record::Recorder>(cfg.record.options,
                                                     record::planner_config_metadata(cfg.planner));
    } catch (const std::exception& e) {
      log_->error("record: {}", e.what());
      return kExitConfig;
    }
    const record::RecorderOptions& ro = cfg.record.options;
    std::string who = ro.robots.empty() ? "every robot" : "robots";
    for (const std::string& id : ro.robots) {
      who += " " + id;
    }
    log_->info("recording {} to {} (files of {} MiB or {:.0f} s, {} MiB in all)", who, ro.directory,
               ro.max_file_bytes >> 20, static_cast<double>(ro.max_file_age_ns) / 1e9,
               ro.max_total_bytes >> 20);
  }
  try {
    transport_ = transport::make_transport(cfg.transport);
    transport_->start();
  } catch (const std::exception& e) {
    log_->error("transport: {}", e.what());
    return kExitUnavailable;
  }
  std::string topics = cfg.transport.topic_prefix + "/*";
  if (cfg.transport.profile == transport::Profile::kRos2) {
    topics = "ROS 2 profile (rt/<ns>/*, rt/diagnostics) for namespaces";
    for (const std::string& ns : cfg.transport.ros2.namespaces) {
      topics += " /" + ns;
    }
  }
  log_->info(
      "fuzzynavd: {} on domain {}, topics {}, QoS {}, planner {} ({}), period {:.1f} ms, {}, "
      "serving {}",
      cfg.transport.backend, cfg.transport.domain_id, topics, cfg.transport.qos_file,
      configs_.current().planner->name(), cfg.planner_file,
      static_cast<double>(cfg.loop.period_ns) / 1e6,
      cfg.loop.trigger == config::LoopTrigger::kEvent ? "event-triggered (period = watchdog)"
                                                      : "periodic",
      cfg.robots.share.describe());
  loop_ = std::make_unique<control::ControlLoop>(configs_.current(), transport_->inbox(),
                                                 transport_->outbox());
  loop_->set_recorder(recorder_.get());
  EventLogger events(*loop_, log_, cfg.logging.rate_limit_ns);

  std::thread control([this, rt = cfg.realtime] {
    // Named, so that per-thread CPU (top -H, /proc/<pid>/task) tells it from the DDS threads.
    (void)pthread_setname_np(pthread_self(), "fuzzynav-ctrl");
    apply_thread_settings(rt, *log_);
    control::SystemClock clock;
    loop_->run(stop_, clock);
  });

  WatchdogGate watchdog(notifier_.watchdog_interval_ns());
  bool ready = false;
  std::int64_t next_status_ns = 0;
  bool reload_wanted = false;
  std::uint64_t timing_marks = 0;
  while (true) {
    const SignalEvent signal = wait_for_signal(kSupervisorTick);
    if (signal == SignalEvent::kStop) {
      log_->info("stop requested: commanding a stop to every robot");
      break;
    }
    if (signal == SignalEvent::kTimingMark) {
      loop_->request_mark();
      log_->info("timing window {} (SIGUSR1)", ++timing_marks % 2 == 1 ? "opened" : "closed");
    }
    // A SIGHUP during a reload is not lost: another reload follows it, which reads the file
    // as it is then (several in a row coalesce into one more).
    if (signal == SignalEvent::kReload) {
      if (!reload_wanted && reloading_.load()) {
        log_->info("reload requested while one runs: one more follows it");
      }
      reload_wanted = true;
    }
    if (reload_wanted && !reloading_.exchange(true)) {
      reload_wanted = false;
      if (reload_thread_.joinable()) {
        reload_thread_.join();
      }
      notifier_.reloading();
      reload_thread_ = std::thread([this] { reload(); });
    }
    const std::int64_t now = monotonic_ns();
    events.poll(now);
    const std::uint64_t progress = loop_->progress();
    if (!ready && progress > 0) {
      ready = true;
      notifier_.ready();
      log_->info("ready: first control cycle done");
    }
    if (watchdog.should_ping(progress, now)) {
      notifier_.watchdog();
    }
    if (now >= next_status_ns) {
      notifier_.status(status_line());
      log_outside_share(now);
      next_status_ns = now + kStatusPeriodNs;
    }
    if (const config::LoadedConfig* retired = loop_->take_retired()) {  // frees its states
      configs_.release(retired);
    }
  }

  notifier_.stopping();
  stop_.store(true, std::memory_order_release);
  control.join();  // the loop sends its final stop commands before returning
  write_timing_report_if_asked();
  if (recorder_) {
    recorder_->stop();  // writes what is queued and closes the file
    const record::RecorderStats r = recorder_->stats();
    log_->info(
        "recording: {} cycles in {} file(s), {} bytes; {} dropped (queue full), {} lost "
        "(write errors: {})",
        r.cycles_written, r.files_opened, r.bytes_written, loop_->stats().records_dropped,
        r.cycles_lost, r.write_errors);
  }
  if (reload_thread_.joinable()) {
    reload_thread_.join();
  }
  transport_->stop();  // flushes the outbox and waits for the reliable stops to be acknowledged
  events.poll(monotonic_ns());
  // The share in force: the one the daemon started with (a reload does not change it).
  const transport::RobotShare& share = transport_->inbox().share();
  if (share.every_robot()) {
    log_->info("stopped after {} cycles", loop_->stats().cycles);
  } else {
    log_->info("stopped after {} cycles; {} samples of robots outside {} ignored",
               loop_->stats().cycles, transport_->counters().outside_share, share.describe());
  }
  log_->flush();
  return kExitOk;
}

void Service::write_timing_report_if_asked() const {
  const std::string& path = configs_.current().config.loop.timing_report;
  if (path.empty()) {
    return;
  }
  try {
    control::write_timing_report(path, *loop_);
    log_->info("timing report written to {}", path);
  } catch (const std::exception& e) {
    log_->error("{}", e.what());  // the stop itself stays clean: the robots were stopped
  }
}

void Service::reload() {
  const std::string path = options_.config_path;
  try {
    auto next = std::make_unique<config::LoadedConfig>(
        config::load_daemon(path, options_.backend_override));
    warn_restart_only(configs_.current().config, next->config, *log_);
    if (recorder_) {
      // The writer starts a file for it with its first cycle.
      recorder_->set_config(offers_ + 1, record::planner_config_metadata(next->config.planner));
    }
    const config::LoadedConfig* offered = configs_.add(std::move(next));
    const auto deadline = std::chrono::steady_clock::now() + kOfferTimeout;
    // An accepted offer carries the new planner's state for every robot slot, made here.
    bool accepted = false;
    while (!(accepted = loop_->offer_config(offered)) &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (accepted) {
      ++offers_;
    }
    while (loop_->offer_pending() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (loop_->offer_pending()) {
      log_->error("reload: the control loop did not take the new configuration in time");
    } else {
      configs_.adopted(offered);
      log_->info("reload: {} applied (planner {})", path, offered->planner->name());
    }
  } catch (const std::exception& e) {
    log_->error("reload failed, keeping the current configuration: {}", e.what());
    notifier_.status(std::string("reload failed: ") + e.what());
  }
  notifier_.ready();
  reloading_.store(false);
}

// The first sample from another shard's robot is logged, then at most once a kShareLogPeriodNs.
void Service::log_outside_share(std::int64_t now_ns) {
  const std::uint64_t n = transport_->counters().outside_share;
  if (n == outside_share_logged_ || now_ns < next_share_log_ns_) {
    return;
  }
  log_->info("{} samples of robots outside this daemon's share ({}) ignored so far", n,
             transport_->inbox().share().describe());
  outside_share_logged_ = n;
  next_share_log_ns_ = now_ns + kShareLogPeriodNs;
}

std::string Service::status_line() const {
  const control::LoopStats s = loop_->stats();
  const transport::EventCounters t = transport_->counters();
  return fmt::format(
      "cycles {}, robots {}, overruns {}, skipped {}, invalid samples {}, seq repeats {}, "
      "seq regressions {}, robots expired {}, evicted {}, refused {}, identity mismatches {}, "
      "outside share {}{}",
      s.cycles, s.active_robots, s.overruns, s.skipped_slots, s.invalid_samples, s.seq_repeats,
      s.seq_regressions, s.robots_expired, s.robots_evicted, s.robots_refused,
      t.identity_mismatches, t.outside_share,
      recorder_ ? fmt::format(", records dropped {}", s.records_dropped) : std::string());
}

}  // namespace

int run_service(const ServiceOptions& options) {
  // Before any thread exists (spdlog's pool, DDS), so every thread inherits the mask.
  block_service_signals();
  ServiceOptions resolved = options;
  if (resolved.config_path.empty()) {
    resolved.config_path = config::default_daemon_config_path();
    if (resolved.config_path.empty()) {
      std::cerr
          << "fuzzynavd: no --config and no fuzzynavd.yaml in /etc/fuzzynav or the source tree\n";
      return kExitConfig;
    }
  }
  std::unique_ptr<config::LoadedConfig> loaded;
  try {
    loaded = std::make_unique<config::LoadedConfig>(
        config::load_daemon(resolved.config_path, resolved.backend_override));
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return kExitConfig;
  }
  auto log = make_service_logger(loaded->config.logging.level);
  log->info("configuration: {}", resolved.config_path);
  Service service(resolved, std::move(loaded), log);
  const int rc = service.run();
  spdlog::shutdown();
  return rc;
}

}  // namespace fuzzynav::server::lifecycle
