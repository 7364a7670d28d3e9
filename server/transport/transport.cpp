#include "server/transport/transport.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <type_traits>

namespace fuzzynav::server::transport {

namespace {
// Outbox depths per topic: commands and statuses scale with the fleet; inputs scale with the
// robots one process publishes for (sonar samples are 16 kB each).
constexpr std::size_t kInputOutboxDepth = 8;
std::size_t fleet_depth(const TransportOptions& o) {
  return 2 * o.max_robots + 16;
}
// A robot-role process may publish for several robots (a fleet gateway, the scale bench): one
// sample per robot in flight, so one tick of the whole fleet fits without retries.
std::size_t input_depth(const TransportOptions& o) {
  return o.role == Role::kRobot ? std::max<std::size_t>(kInputOutboxDepth, o.max_robots + 8)
                                : kInputOutboxDepth;
}

// How long a listener that woke the control thread waits for that cycle's command before it
// leaves the write to the publisher thread: a cycle of one robot takes tens of microseconds.
constexpr std::int64_t kReplySpinNs = 500'000;
// Hop trace: values kept per hop (the first ones of a run; enough for a 10,000-sample e2e).
constexpr std::size_t kHopTraceCapacity = 1 << 16;

void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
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

bool SonarDoorbell::ring(std::size_t slot, std::int64_t now_ns) noexcept {
  if (slot / 64 < words_) {
    marks_[slot / 64].fetch_or(std::uint64_t{1} << (slot % 64), std::memory_order_release);
  }
  last_ring_ns_.store(now_ns, std::memory_order_release);
  // seq_cst pairs with wait(): either the waiter sees the new count, or we see it parked.
  count_.fetch_add(1, std::memory_order_seq_cst);
  if (parked_.load(std::memory_order_seq_cst) != 0) {
    (void)futex(count_, FUTEX_WAKE_PRIVATE, 1, nullptr);
    return true;
  }
  return false;
}

bool SonarDoorbell::wait(std::uint32_t seen, std::int64_t deadline_ns) noexcept {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  waits_.fetch_add(1, std::memory_order_release);  // the previous cycle is over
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

HopTrace::HopTrace() {
  const char* env = std::getenv("FUZZYNAV_TRANSPORT_HOPS");
  if (env == nullptr || std::string_view(env) != "1") {
    return;
  }
  capacity_ = kHopTraceCapacity;
  for (auto& v : values_) {
    v = std::make_unique<std::int64_t[]>(capacity_);
  }
}

void HopTrace::record(Hop hop, std::int64_t ns) noexcept {
  if (counts_[hop] < capacity_) {
    values_[hop][counts_[hop]++] = ns;
  }
}

void HopTrace::print(std::string_view who) {
  if (!enabled()) {
    return;
  }
  static constexpr const char* kNames[kHopCount] = {
      "sonar ring -> control cycle wake-up (command stamp)",
      "wake-up -> command handed to the outbox (the cycle's work)",
      "hand-off -> a writer thread has it (publisher wake-up or listener spin)", "DDS write call"};
  for (std::size_t h = 0; h < kHopCount; ++h) {
    std::int64_t* v = values_[h].get();
    const std::size_t n = counts_[h];
    if (n == 0) {
      continue;
    }
    std::sort(v, v + n);  // the run is over: the trace may be reordered
    auto at = [&](double q) {
      return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(n - 1))]) / 1e3;
    };
    std::fprintf(stderr, "hops %.*s: %s: n %zu p50 %.1f us p99 %.1f us max %.1f us\n",
                 static_cast<int>(who.size()), who.data(), kNames[h], n, at(0.5), at(0.99),
                 at(1.0));
    counts_[h] = 0;
  }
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
      sonar_out_(input_depth(options)),
      pose_out_(input_depth(options)),
      goal_out_(kInputOutboxDepth),
      command_out_(fleet_depth(options)),
      status_out_(fleet_depth(options)) {
  if (options.max_robots == 0) {
    throw TransportError("transport: max_robots must be at least 1");
  }
  if (const char* env = std::getenv("FUZZYNAV_REPLY_ON_RECEIVE")) {
    reply_enabled_ = std::string_view(env) != "0";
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
  c.identity_mismatches = counters_.identity_mismatches.load(std::memory_order_relaxed);
  return c;
}

bool Transport::outbox_empty() const noexcept {
  return sonar_out_.empty() && pose_out_.empty() && goal_out_.empty() && command_out_.empty() &&
         status_out_.empty() && !publisher_busy_.load(std::memory_order_acquire) &&
         !drain_lock_.load(std::memory_order_acquire);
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
  drain_lock_.store(false, std::memory_order_release);
  publisher_ = std::thread([this] { publisher_loop(); });
}

void Transport::reply_on_receive(std::size_t slot) noexcept {
  const std::uint32_t generation = sonar_bell_.wait_generation();
  // Only for a parked (event-triggered, idle) control thread: a periodic loop never parks, so
  // there the listener never touches the outbox. A thread that parks just after this check is
  // woken by the ring below and its command goes through the publisher thread as usual.
  const bool can_reply =
      reply_enabled_ && sonar_bell_.parked() && publisher_running_.load(std::memory_order_acquire);
  if (can_reply) {
    replying_.store(true, std::memory_order_seq_cst);  // before the ring: the cycle sees it
  }
  const bool woke = sonar_bell_.ring(slot, monotonic_now_ns());
  if (!can_reply) {
    return;
  }
  if (woke) {
    // The control thread runs on another core (or preempts us here: it has the higher
    // priority); its command lands in the outbox within one short cycle.
    const std::int64_t give_up_ns = monotonic_now_ns() + kReplySpinNs;
    while (command_out_.empty() && sonar_bell_.wait_generation() == generation &&
           monotonic_now_ns() < give_up_ns) {
      cpu_relax();
    }
  }
  replying_.store(false, std::memory_order_seq_cst);
  handoff_sync_.fetch_add(1, std::memory_order_acq_rel);  // pairs with enqueue()'s
  if (!command_out_.empty() || !status_out_.empty()) {
    if (!try_drain_exclusive()) {
      wake_publisher();  // the publisher thread holds the outbox: it drains again
    }
  }
}

bool Transport::try_drain_exclusive() {
  if (drain_lock_.exchange(true, std::memory_order_acquire)) {
    return false;
  }
  // stop_publisher_thread() passes the lock after clearing publisher_running_: once stopping,
  // a listener writes nothing (the backend may be deleting its writers).
  if (publisher_running_.load(std::memory_order_acquire)) {
    (void)drain_outbox();
  }
  drain_lock_.store(false, std::memory_order_release);
  return true;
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
  // A replying listener still writing finishes; later ones see publisher_running_ false.
  while (drain_lock_.exchange(true, std::memory_order_acquire)) {
    std::this_thread::yield();
  }
  drain_lock_.store(false, std::memory_order_release);
  hops_.print(to_string(options_.role));
}

bool Transport::drain_outbox() {
  bool any = false;
  auto drain = [&](Topic topic, auto& queue, auto& sample) {
    const auto t = static_cast<std::size_t>(topic);
    while (queue.pop(sample)) {
      any = true;
      std::int64_t popped_ns = 0;
      if (hops_.enabled() && topic == Topic::kCommand) {
        popped_ns = monotonic_now_ns();
        const std::int64_t handoff_ns = handoff_ns_.load(std::memory_order_relaxed);
        if constexpr (std::is_same_v<std::decay_t<decltype(sample)>, CommandSample>) {
          // Not before the first ring; watchdog cycles (no ring) still count, at a period.
          if (const std::int64_t ring_ns = sonar_bell_.last_ring_ns(); ring_ns > 0) {
            hops_.record(HopTrace::kRingToWake, sample.stamp_ns - ring_ns);
          }
          hops_.record(HopTrace::kWakeToHandoff, handoff_ns - sample.stamp_ns);
        }
        hops_.record(HopTrace::kHandoffToWriter, popped_ns - handoff_ns);
      }
      const bool written = write(sample);
      if (popped_ns != 0) {
        hops_.record(HopTrace::kWrite, monotonic_now_ns() - popped_ns);
      }
      if (written) {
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

void Transport::drain_locked() {
  // A replying listener holds the lock for one write at most.
  while (drain_lock_.exchange(true, std::memory_order_acquire)) {
    std::this_thread::yield();
  }
  (void)drain_outbox();
  drain_lock_.store(false, std::memory_order_release);
}

void Transport::publisher_loop() {
  while (true) {
    const std::uint32_t seen = pending_.load(std::memory_order_acquire);
    publisher_busy_.store(true, std::memory_order_release);
    drain_locked();
    publisher_busy_.store(false, std::memory_order_release);
    if (!publisher_running_.load(std::memory_order_acquire)) {
      drain_locked();
      return;
    }
    pending_.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace fuzzynav::server::transport
