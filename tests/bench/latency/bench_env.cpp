#include "tests/bench/latency/bench_env.hpp"

#include <pthread.h>
#include <sched.h>
#include <semaphore.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "server/transport/transport_config.hpp"

namespace fuzzynav::bench {

namespace transport = server::transport;
using transport::Topic;

std::atomic<bool> g_stop_requested{false};

constexpr auto kOutboxRetryPause = std::chrono::microseconds(50);

namespace {

// After a stop request the tool winds down (each child gets SIGTERM, then SIGKILL after 5 s);
// if it has not exited this long after the request, the stop watchdog ends the process.
constexpr int kStopGraceS = 30;
sem_t g_stop_sem;

void on_stop_signal(int /*sig*/) {
  g_stop_requested.store(true);
  (void)sem_post(&g_stop_sem);  // async-signal-safe
}

// A stop must end the tool even when its own threads cannot run: under SCHED_FIFO a thread
// of the middleware that spins (see mode_fleet.cpp) starves every thread of its priority or
// below on its CPU, the one that polls g_stop_requested included. This thread waits on the
// semaphore at the highest FIFO priority it may have (SCHED_OTHER otherwise, which the kernel's
// real-time throttling still lets run), and _exits the process if the tool has not stopped
// within the grace time; the children die with it (PR_SET_PDEATHSIG).
void stop_watchdog() {
  (void)set_thread_fifo(sched_get_priority_max(SCHED_FIFO));
  while (sem_wait(&g_stop_sem) != 0) {
  }
  const std::int64_t until = monotonic_ns() + std::int64_t{kStopGraceS} * 1'000'000'000;
  timespec ts{};
  ts.tv_sec = until / 1'000'000'000;
  ts.tv_nsec = until % 1'000'000'000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  std::fprintf(stderr, "fuzzynav-bench: still running %d s after the stop request: exiting\n",
               kStopGraceS);
  std::_Exit(128 + SIGTERM);
}

}  // namespace

void install_stop_handler() {
  (void)sem_init(&g_stop_sem, 0, 0);
  std::thread(stop_watchdog).detach();
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

bool set_thread_fifo(int priority) noexcept {
  if (priority <= 0) {
    return false;
  }
  sched_param p{};
  p.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
}

int auto_domain(const std::string& mode, int span) {
  const auto pick = static_cast<int>(getpid() % 10);
  if (mode == "loop") {
    return 100 + pick;
  }
  if (mode == "scale") {
    return 110 + pick;
  }
  if (mode == "memory") {
    return 120 + pick;
  }
  if (mode == "soak") {
    return 130 + pick;
  }
  return 140 + pick * std::min(span, 9);  // e2e: 140 .. 229
}

bool enter_fifo(int priority) noexcept {
  return priority > 0 && set_thread_fifo(priority);
}

void leave_fifo() noexcept {
  sched_param none{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &none);
}

bool can_use_fifo(int priority) {
  bool ok = false;
  std::thread probe([&] { ok = set_thread_fifo(priority); });
  probe.join();
  return ok;
}

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = deadline_ns / 1'000'000'000;
  ts.tv_nsec = deadline_ns % 1'000'000'000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (g_stop_requested.load()) {
      return;
    }
  }
}

bool sleep_interruptible(double seconds) {
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (!g_stop_requested.load()) {
    const std::int64_t now = monotonic_ns();
    if (now >= end) {
      return true;
    }
    sleep_until_ns(std::min(end, now + 100'000'000));
  }
  return false;
}

std::string source_path(const std::string& relative) {
  return std::string(FUZZYNAV_SOURCE_DIR) + "/" + relative;
}

std::string self_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

ProcSample proc_sample(pid_t pid) {
  ProcSample s;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      status >> s.rss_kb;
    } else if (key == "VmHWM:") {
      status >> s.hwm_kb;
    }
    status.ignore(4096, '\n');
  }
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (std::getline(stat, line)) {
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    const auto close = line.rfind(')');
    if (close != std::string::npos) {
      std::istringstream rest(line.substr(close + 2));
      std::string field;
      std::uint64_t utime = 0;
      std::uint64_t stime = 0;
      for (int i = 3; i <= 15 && rest >> field; ++i) {
        if (i == 14) {
          utime = std::stoull(field);
        } else if (i == 15) {
          stime = std::stoull(field);
        }
      }
      s.cpu_s = static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
    }
  }
  return s;
}

WorkDir::WorkDir(const std::string& requested, const std::string& tag) {
  if (requested.empty()) {
    path_ = (std::filesystem::temp_directory_path() /
             ("fuzzynav_bench_" + tag + "_" + std::to_string(getpid())))
                .string();
    std::filesystem::remove_all(path_);
  } else {
    path_ = requested;
    keep_ = true;  // the caller's folder is never removed
  }
  std::filesystem::create_directories(path_);
}

WorkDir::~WorkDir() {
  if (!keep_) {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
}

std::string WorkDir::file(const std::string& name) const {
  return (std::filesystem::path(path_) / name).string();
}

std::string derived_fastdds_profiles(const WorkDir& dir, bool udp_only, std::size_t max_instances,
                                     bool without_deadline) {
  const std::string source = source_path("config/qos/fastdds_profiles.xml");
  std::ifstream in(source);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  if (udp_only) {
    const auto users = xml.find("<userTransports>");
    const std::string shm = "<transport_id>fuzzynav_shm</transport_id>";
    const auto at = users == std::string::npos ? users : xml.find(shm, users);
    if (at == std::string::npos) {
      throw std::runtime_error(source + ": no fuzzynav_shm in userTransports");
    }
    xml.erase(at, shm.size());
  }
  if (max_instances > 0) {
    // The shipped limits (if any) give way to the requested ones.
    for (auto at = xml.find("<resourceLimitsQos>"); at != std::string::npos;
         at = xml.find("<resourceLimitsQos>", at)) {
      const std::string close = "</resourceLimitsQos>";
      const auto end = xml.find(close, at);
      if (end == std::string::npos) {
        throw std::runtime_error(source + ": unterminated resourceLimitsQos");
      }
      xml.erase(at, end + close.size() - at);
    }
    const std::string history = "</historyQos>";
    const std::string n = std::to_string(max_instances);
    std::string limits = "<resourceLimitsQos><max_samples>";
    limits += n;
    limits += "</max_samples><max_instances>";
    limits += n;
    limits += "</max_instances><max_samples_per_instance>1</max_samples_per_instance>";
    limits += "</resourceLimitsQos>";
    std::size_t count = 0;
    for (auto at = xml.find(history); at != std::string::npos;
         at = xml.find(history, at + history.size() + limits.size())) {
      xml.insert(at + history.size(), limits);
      ++count;
    }
    if (count == 0) {
      throw std::runtime_error(source + ": no historyQos to add resource limits to");
    }
  }
  if (without_deadline) {
    const std::string open = "<deadline>";
    const std::string close = "</deadline>";
    for (auto at = xml.find(open); at != std::string::npos; at = xml.find(open, at)) {
      const auto end = xml.find(close, at);
      if (end == std::string::npos) {
        throw std::runtime_error(source + ": unterminated deadline");
      }
      xml.erase(at, end + close.size() - at);
    }
  }
  std::string name = "fastdds_profiles";
  if (without_deadline) {
    name += "_nodeadline";
  }
  if (udp_only) {
    name += "_udp";
  }
  if (max_instances > 0) {
    name += "_";
    name += std::to_string(max_instances);
  }
  name += ".xml";
  const std::string path = dir.file(name);
  std::ofstream(path) << xml;
  return path;
}

namespace {

// config/planner.yaml as shipped, or (--planner-mode) a copy of it in `dir` in another mode:
// the `mode:` line replaced and the rule files' paths made absolute, nothing else changed.
std::string planner_config_for(const BenchOptions& options, const WorkDir& dir,
                               const std::string& tag) {
  const std::string shipped = source_path("config/planner.yaml");
  if (options.planner_mode.empty()) {
    return shipped;
  }
  std::ifstream in(shipped);
  if (!in) {
    throw std::runtime_error(shipped + ": cannot read");
  }
  const std::string rules_dir = source_path("config/rules/");
  const std::string path = dir.file(tag + "_planner.yaml");
  std::ofstream out(path);
  bool mode_set = false;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("mode:", 0) == 0) {
      line = "mode: " + options.planner_mode + "  # fuzzynav-bench --planner-mode";
      mode_set = true;
    } else if (const auto at = line.find(": rules/"); at != std::string::npos) {
      line = line.substr(0, at) + ": " + rules_dir + line.substr(at + 8);
    }
    out << line << "\n";
  }
  if (!mode_set || !out) {
    throw std::runtime_error(path + ": could not write the planner config in mode " +
                             options.planner_mode);
  }
  return path;
}

}  // namespace

DaemonRun::DaemonRun(const BenchOptions& options, const DaemonSettings& settings,
                     const WorkDir& dir, const std::string& tag) {
  // Own domain per run (several benches and tests share the machine): 100..229 from the pid.
  domain_id_ = options.domain_id >= 0 ? options.domain_id : auto_domain(options.mode);
  config_path_ = dir.file(tag + "_fuzzynavd.yaml");
  const std::string profiles = settings.fastdds_profiles.empty()
                                   ? source_path("config/qos/fastdds_profiles.xml")
                                   : settings.fastdds_profiles;
  std::ofstream cfg(config_path_);
  cfg << "# generated by fuzzynav-bench " << options.mode << "\n"
      << "loop:\n"
      << "  period_s: " << settings.period_s << "\n"
      << "  deadline_budget_s: " << settings.budget_s << "\n"
      << "  max_consecutive_misses: 3\n"
      << "  status_rate_hz: " << settings.status_rate_hz << "\n";
  if (!settings.trigger.empty()) {
    cfg << "  trigger: " << settings.trigger << "\n";
  }
  if (!settings.timing_report.empty()) {
    cfg << "  timing_report: " << settings.timing_report << "\n";
  }
  cfg << "inputs:\n"
      << "  sonar_stale_timeout_s: " << settings.stale_timeout_s << "\n"
      << "  pose_stale_timeout_s: " << settings.stale_timeout_s << "\n"
      << "robots:\n"
      << "  max_robots: " << settings.max_robots << "\n"
      << "  expire_timeout_s: 10.0\n"
      << "planner:\n"
      << "  config: " << planner_config_for(options, dir, tag) << "\n"
      << "realtime:\n"
      << "  sched_fifo_priority: " << settings.fifo_priority << "\n"
      << "  mlockall: " << (settings.mlockall ? "true" : "false") << "\n"
      << "logging:\n"
      << "  level: " << settings.log_level << "\n"
      << "dds:\n"
      << "  backend: " << options.backend << "\n"
      << "  domain_id: " << domain_id_ << "\n"
      << "  fastdds_profiles: " << profiles << "\n"
      << "  cyclonedds_config: " << source_path("config/qos/cyclonedds.xml") << "\n"
      << "  topic_prefix: fuzzynav\n"
      << "  participant_name: fuzzynavd_bench\n"
      << "  shared_memory: true\n";  // the transports are the profile file's choice
  if (!settings.record_dir.empty()) {
    cfg << "record:\n"
        << "  enabled: true\n"
        << "  directory: " << settings.record_dir << "\n"
        << "  max_file_size_mb: 256\n"
        << "  max_total_mb: 65536\n";
  }
  cfg.close();
  if (!cfg) {
    throw std::runtime_error(config_path_ + ": cannot write");
  }
  const std::string daemon =
      options.daemon_path.empty() ? self_dir() + "/fuzzynavd" : options.daemon_path;
  if (!std::filesystem::exists(daemon)) {
    throw std::runtime_error(daemon + ": no such file (build the fuzzynavd target, or --daemon)");
  }
  process_ = std::make_unique<testing::ChildProcess>(
      std::vector<std::string>{daemon, "--config", config_path_},
      testing::logs_at(dir.file(tag + "_fuzzynavd")));
}

std::optional<int> DaemonRun::stop() {
  process_->kill_group();
  return process_->wait_exit(std::chrono::milliseconds(0));
}

std::string DaemonRun::log() const {
  return process_->out() + process_->err();
}

Fleet::Fleet(const std::string& daemon_config, const std::string& backend, std::size_t robots,
             std::uint32_t readings, const std::string& tag, std::size_t robots_per_shard)
    : seq_(robots, 0),
      status_slot_(robots),
      command_slot_(robots),
      per_shard_(std::max<std::size_t>(1, robots_per_shard == 0 ? robots : robots_per_shard)) {
  for (std::size_t i = 0; i < robots; ++i) {
    char id[32];
    std::snprintf(id, sizeof id, "bench_r%04zu", i);
    ids_.emplace_back(id);
  }
  const std::size_t shards = std::max<std::size_t>(1, (robots + per_shard_ - 1) / per_shard_);
  for (std::size_t k = 0; k < shards; ++k) {
    transport::TransportOptions ro =
        transport::load_transport_options(daemon_config, transport::Role::kRobot, backend);
    ro.participant_name = "fuzzynav_bench_" + tag + "_robots";
    if (shards > 1) {
      ro.participant_name += '_';
      ro.participant_name += std::to_string(k);
    }
    // Every robot-role reader takes every robot's commands (one keyed topic): a shard's table
    // holds the whole fleet, or it would claim its slots for other shards' robots.
    ro.max_robots = std::max<std::size_t>(1, robots);
    auto shard = std::make_unique<Shard>();
    shard->robot = transport::make_transport(ro);
    shard->robot->start();
    shards_.push_back(std::move(shard));
  }
  transport::TransportOptions oo =
      transport::load_transport_options(daemon_config, transport::Role::kOperator, backend);
  oo.participant_name = "fuzzynav_bench_" + tag + "_operator";
  oo.max_robots = std::max<std::size_t>(1, robots);
  operator_ = transport::make_transport(oo);
  operator_->start();

  // A ring of sonars around the robot with obstacles at 1.2 .. 3.6 m: the planner has work.
  const std::uint32_t n = std::min<std::uint32_t>(readings, core::kMaxReadings);
  transport::SonarSample& scan = shards_.front()->scan;
  for (std::uint32_t k = 0; k < n; ++k) {
    core::RangeReading& r = scan.readings[k];
    double bearing = 2.0 * std::numbers::pi * k / n;
    if (bearing > std::numbers::pi) {
      bearing -= 2.0 * std::numbers::pi;
    }
    r.bearing_rad = bearing;
    r.mount_x_m = 0.2 * std::cos(bearing);
    r.mount_y_m = 0.2 * std::sin(bearing);
    r.range_m = 1.2 + 0.8 * (k % 4);
    r.min_range_m = 0.05;
    r.max_range_m = 5.0;
    r.cone_width_rad = 0.26;
    r.valid = true;
  }
  scan.reading_count = n;
  scan.received_count = n;
  for (auto& shard : shards_) {
    shard->scan = scan;
  }
}

Fleet::~Fleet() {
  for (auto& shard : shards_) {
    shard->robot->stop();
  }
  if (operator_) {
    operator_->stop();
  }
}

bool Fleet::wait_discovery(double timeout_s) {
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  auto found = [&] {
    for (const auto& shard : shards_) {
      transport::Transport& r = *shard->robot;
      if (r.matched(Topic::kSonar) == 0 || r.matched(Topic::kPose) == 0 ||
          r.matched(Topic::kGoal) == 0 || r.matched(Topic::kCommand) == 0) {
        return false;
      }
    }
    return operator_->matched(Topic::kStatus) > 0;
  };
  while (!found() && monotonic_ns() < end && !g_stop_requested.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return found();
}

void Fleet::publish_goals(std::size_t begin, std::size_t end) {
  end = end == 0 ? ids_.size() : std::min(end, ids_.size());
  for (std::size_t i = begin; i < end; ++i) {
    transport::GoalSample g;
    g.robot_id.assign(ids_[i]);
    g.seq = 1;
    g.stamp_ns = monotonic_ns();
    g.goal.x_m = 1000.0;  // far ahead: the robot never arrives, the planner always works
    g.goal.y_m = 5.0;
    g.goal.tolerance_m = 0.5;
    g.goal.active = true;
    const std::int64_t give_up = monotonic_ns() + 2'000'000'000;
    transport::Transport& robot = *shards_[shard_of(i)]->robot;
    while (!robot.outbox().publish(g) && monotonic_ns() < give_up) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
}

std::uint64_t Fleet::publish_inputs(std::size_t i, std::int64_t give_up_ns) {
  Shard& shard = *shards_[shard_of(i)];
  const std::int64_t now = monotonic_ns();
  const std::uint64_t seq = ++seq_[i];
  transport::PoseSample pose;
  pose.robot_id.assign(ids_[i]);
  pose.seq = seq;
  pose.stamp_ns = now;
  shard.scan.robot_id.assign(ids_[i]);
  shard.scan.seq = seq;
  shard.scan.stamp_ns = now;
  // The outbox holds a few samples per topic (8): a full one is retried after a pause in
  // which the publisher thread drains several (~10 us per write), not after each one: fewer
  // wake-ups. Longer pauses cap the fleet: 2 N / 8 pauses must fit in one 50 ms tick.
  while (!shard.robot->outbox().publish(pose)) {
    shard.outbox_retries.fetch_add(1, std::memory_order_relaxed);
    if (monotonic_ns() >= give_up_ns) {
      return 0;
    }
    std::this_thread::sleep_for(kOutboxRetryPause);
  }
  while (!shard.robot->outbox().publish(shard.scan)) {
    shard.outbox_retries.fetch_add(1, std::memory_order_relaxed);
    if (monotonic_ns() >= give_up_ns) {
      return 0;
    }
    std::this_thread::sleep_for(kOutboxRetryPause);
  }
  return seq;
}

std::size_t Fleet::publish_all(std::int64_t give_up_ns) {
  std::size_t failed = 0;
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (publish_inputs(i, give_up_ns) == 0) {
      ++failed;
    }
  }
  return failed;
}

std::uint64_t Fleet::commands_received() const noexcept {
  // Each shard receives the whole fleet's commands: count one shard's.
  return shards_.front()->robot->counters().received[static_cast<std::size_t>(Topic::kCommand)];
}

std::uint64_t Fleet::command_seq_sum(std::size_t n) {
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < std::min(n, ids_.size()); ++i) {
    const transport::CommandSample* c = command(i);
    sum += c == nullptr ? 0 : c->seq;
  }
  return sum;
}

std::uint64_t Fleet::outbox_retries() const noexcept {
  std::uint64_t n = 0;
  for (const auto& shard : shards_) {
    n += shard->outbox_retries.load(std::memory_order_relaxed);
  }
  return n;
}

const transport::StatusSample* Fleet::status(std::size_t i) {
  if (!status_slot_[i]) {
    status_slot_[i] = operator_->inbox().robots().find(ids_[i]);
    if (!status_slot_[i]) {
      return nullptr;
    }
  }
  return operator_->inbox().latest_status(*status_slot_[i]);
}

const transport::CommandSample* Fleet::command(std::size_t i) {
  transport::Transport& robot = *shards_[shard_of(i)]->robot;
  if (!command_slot_[i]) {
    command_slot_[i] = robot.inbox().robots().find(ids_[i]);
    if (!command_slot_[i]) {
      return nullptr;
    }
  }
  return robot.inbox().latest_command(*command_slot_[i]);
}

void require_discovery(Fleet& fleet, DaemonRun& daemon, WorkDir& dir, const std::string& what) {
  if (fleet.wait_discovery(30.0)) {
    return;
  }
  dir.keep();
  const std::string state =
      daemon.running() ? "not discovered within 30 s" : "exited at start: " + daemon.log();
  throw std::runtime_error(what + ": fuzzynavd " + state + " (logs in " + dir.path() + ")");
}

FleetCounters fleet_counters(Fleet& fleet) {
  FleetCounters c;
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    const transport::StatusSample* s = fleet.status(i);
    if (s == nullptr) {
      continue;
    }
    ++c.with_status;
    c.active += s->state == std::string_view("active") ? 1 : 0;
    c.invalid_samples += s->invalid_samples;
    c.stale_events += s->stale_events;
    c.stale_now += (s->sonar_stale || s->pose_stale) ? 1 : 0;
    c.overruns = std::max(c.overruns, s->overruns);
    c.skipped_slots = std::max(c.skipped_slots, s->skipped_slots);
    c.deadline_missed = std::max(c.deadline_missed, s->deadline_missed);
    c.cycles = std::max(c.cycles, s->cycles);
  }
  return c;
}

}  // namespace fuzzynav::bench
