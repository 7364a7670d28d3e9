#include "server/transport/transport.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>

namespace fuzzynav::server::transport {

namespace {
// Outbox depths per topic: commands and statuses scale with the fleet; inputs are per robot
// process and a few in flight suffice (sonar samples are 16 kB each).
constexpr std::size_t kInputOutboxDepth = 8;
std::size_t fleet_depth(const TransportOptions& o) {
  return 2 * o.max_robots + 16;
}

long futex(std::atomic<std::uint32_t>& word, int op, std::uint32_t value,
           const timespec* timeout) noexcept {
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  return syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), op, value, timeout, nullptr,
                 FUTEX_BITSET_MATCH_ANY);
}

}  // namespace

SonarDoorbell::SonarDoorbell(std::size_t capacity)
    : words_((capacity + 63) / 64),
      marks_(std::make_unique<std::atomic<std::uint64_t>[]>(words_ == 0 ? 1 : words_)) {}

void SonarDoorbell::ring(std::size_t slot, std::int64_t now_ns) noexcept {
  if (slot / 64 < words_) {
    marks_[slot / 64].fetch_or(std::uint64_t{1} << (slot % 64), std::memory_order_release);
  }
  last_ring_ns_.store(now_ns, std::memory_order_release);
  // seq_cst pairs with wait(): either the waiter sees the new count, or we see it parked.
  count_.fetch_add(1, std::memory_order_seq_cst);
  if (parked_.load(std::memory_order_seq_cst) != 0) {
    (void)futex(count_, FUTEX_WAKE_PRIVATE, 1, nullptr);
  }
}

bool SonarDoorbell::wait(std::uint32_t seen, std::int64_t deadline_ns) noexcept {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  parked_.store(1, std::memory_order_seq_cst);
  while (count_.load(std::memory_order_seq_cst) == seen) {
    // FUTEX_WAIT_BITSET: an absolute CLOCK_MONOTONIC timeout; the kernel re-checks the count.
    if (futex(count_, FUTEX_WAIT_BITSET_PRIVATE, seen, &deadline) != 0 && errno == ETIMEDOUT) {
      break;
    }
  }
  parked_.store(0, std::memory_order_relaxed);
  return count_.load(std::memory_order_acquire) != seen;
}

std::string_view to_string(RobotState s) noexcept {
  switch (s) {
    case RobotState::kWaiting:
      return "waiting";
    case RobotState::kActive:
      return "active";
    case RobotState::kGoalReached:
      return "goal_reached";
    case RobotState::kNoGoal:
      return "no_goal";
    case RobotState::kStale:
      return "stale";
    case RobotState::kInvalidInput:
      return "invalid_input";
    case RobotState::kOverrunStop:
      return "overrun_stop";
    case RobotState::kShutdown:
      return "shutdown";
  }
  return "unknown";
}

std::string_view to_string(Role r) noexcept {
  switch (r) {
    case Role::kService:
      return "service";
    case Role::kRobot:
      return "robot";
    case Role::kOperator:
      return "operator";
  }
  return "unknown";
}

std::string_view to_string(Topic t) noexcept {
  switch (t) {
    case Topic::kSonar:
      return "sonar";
    case Topic::kPose:
      return "pose";
    case Topic::kGoal:
      return "goal";
    case Topic::kCommand:
      return "cmd";
    case Topic::kStatus:
      return "status";
  }
  return "unknown";
}

bool publishes(Role role, Topic topic) noexcept {
  switch (role) {
    case Role::kService:
      return topic == Topic::kCommand || topic == Topic::kStatus;
    case Role::kRobot:
      return topic == Topic::kSonar || topic == Topic::kPose || topic == Topic::kGoal;
    case Role::kOperator:
      return topic == Topic::kGoal;
  }
  return false;
}

bool subscribes(Role role, Topic topic) noexcept {
  switch (role) {
    case Role::kService:
      return topic == Topic::kSonar || topic == Topic::kPose || topic == Topic::kGoal;
    case Role::kRobot:
      return topic == Topic::kCommand;
    case Role::kOperator:
      return topic == Topic::kStatus;
  }
  return false;
}

Transport::Transport(const TransportOptions& options)
    : options_(options),
      robots_(options.max_robots),
      sonar_bell_(options.max_robots),
      sonar_(options.max_robots),
      pose_(options.max_robots),
      goal_(options.max_robots),
      command_(options.max_robots),
      status_(options.max_robots),
      sonar_out_(kInputOutboxDepth),
      pose_out_(kInputOutboxDepth),
      goal_out_(kInputOutboxDepth),
      command_out_(fleet_depth(options)),
      status_out_(fleet_depth(options)) {
  if (options.max_robots == 0) {
    throw TransportError("transport: max_robots must be at least 1");
  }
}

Transport::~Transport() = default;

std::string Transport::topic_name(Topic topic) const {
  return options_.topic_prefix + "/" + std::string(to_string(topic));
}

EventCounters Transport::counters() const noexcept {
  EventCounters c;
  for (std::size_t t = 0; t < kTopicCount; ++t) {
    c.received[t] = counters_.received[t].load(std::memory_order_relaxed);
    c.published[t] = counters_.published[t].load(std::memory_order_relaxed);
    c.outbox_dropped[t] = counters_.outbox_dropped[t].load(std::memory_order_relaxed);
    c.write_failed[t] = counters_.write_failed[t].load(std::memory_order_relaxed);
    c.deadline_missed[t] = counters_.deadline_missed[t].load(std::memory_order_relaxed);
  }
  c.liveliness_lost = counters_.liveliness_lost.load(std::memory_order_relaxed);
  c.liveliness_changed = counters_.liveliness_changed.load(std::memory_order_relaxed);
  c.samples_lost = counters_.samples_lost.load(std::memory_order_relaxed);
  c.robots_rejected = counters_.robots_rejected.load(std::memory_order_relaxed);
  c.invalid_wire = counters_.invalid_wire.load(std::memory_order_relaxed);
  return c;
}

bool Transport::outbox_empty() const noexcept {
  return sonar_out_.empty() && pose_out_.empty() && goal_out_.empty() && command_out_.empty() &&
         status_out_.empty() && !publisher_busy_.load(std::memory_order_acquire);
}

void Transport::count_deadline_missed(Topic topic, std::uint64_t n) noexcept {
  counters_.deadline_missed[static_cast<std::size_t>(topic)].fetch_add(n,
                                                                       std::memory_order_relaxed);
}
void Transport::count_liveliness_lost(std::uint64_t n) noexcept {
  counters_.liveliness_lost.fetch_add(n, std::memory_order_relaxed);
}
void Transport::count_liveliness_changed(std::uint64_t n) noexcept {
  counters_.liveliness_changed.fetch_add(n, std::memory_order_relaxed);
}
void Transport::count_samples_lost(std::uint64_t n) noexcept {
  counters_.samples_lost.fetch_add(n, std::memory_order_relaxed);
}
void Transport::count_invalid_wire() noexcept {
  counters_.invalid_wire.fetch_add(1, std::memory_order_relaxed);
}

std::int64_t Transport::monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void Transport::wake_publisher() noexcept {
  pending_.fetch_add(1, std::memory_order_release);
  pending_.notify_one();
}

void Transport::start_publisher_thread() {
  if (publisher_running_.exchange(true)) {
    return;
  }
  publisher_ = std::thread([this] { publisher_loop(); });
}

void Transport::stop_publisher_thread(std::int64_t drain_timeout_ns) noexcept {
  if (!publisher_running_.load()) {
    return;
  }
  const std::int64_t deadline_ns = monotonic_now_ns() + drain_timeout_ns;
  while (!outbox_empty() && monotonic_now_ns() < deadline_ns) {
    wake_publisher();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  publisher_running_.store(false);
  wake_publisher();
  if (publisher_.joinable()) {
    publisher_.join();
  }
}

bool Transport::drain_outbox() {
  bool any = false;
  auto drain = [&](Topic topic, auto& queue, auto& sample) {
    const auto t = static_cast<std::size_t>(topic);
    while (queue.pop(sample)) {
      any = true;
      if (write(sample)) {
        counters_.published[t].fetch_add(1, std::memory_order_relaxed);
      } else {
        counters_.write_failed[t].fetch_add(1, std::memory_order_relaxed);
      }
    }
  };
  // Statics of this thread only: the sonar buffer is too big for a comfortable stack frame.
  thread_local SonarSample sonar;
  thread_local PoseSample pose;
  thread_local GoalSample goal;
  thread_local CommandSample command;
  thread_local StatusSample status;
  drain(Topic::kCommand, command_out_, command);  // commands first: they close the loop
  drain(Topic::kSonar, sonar_out_, sonar);
  drain(Topic::kPose, pose_out_, pose);
  drain(Topic::kGoal, goal_out_, goal);
  drain(Topic::kStatus, status_out_, status);
  return any;
}

void Transport::publisher_loop() {
  while (true) {
    const std::uint32_t seen = pending_.load(std::memory_order_acquire);
    publisher_busy_.store(true, std::memory_order_release);
    drain_outbox();
    publisher_busy_.store(false, std::memory_order_release);
    if (!publisher_running_.load(std::memory_order_acquire)) {
      drain_outbox();
      return;
    }
    pending_.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace fuzzynav::server::transport
