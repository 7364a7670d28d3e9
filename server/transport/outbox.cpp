#include "server/transport/outbox.hpp"

#include <algorithm>
#include <chrono>

namespace fuzzynav::server::transport {

namespace {

// Queue depths per topic: commands and statuses scale with the fleet; inputs with the robots
// one process publishes for (sonar samples are 16 kB each). Debug samples (17 kB each) do not:
// the daemon bounds its debug publications per cycle, and a full queue drops the newest (best
// effort, as on the wire). Topics the role does not publish get none.
constexpr std::size_t kInputDepth = 8;
constexpr std::size_t kDebugDepth = 16;
std::size_t depth(const OutboxOptions& o, Topic topic) {
  if (!publishes(o.role, topic)) {
    return 0;
  }
  if (topic == Topic::kDebug) {
    return kDebugDepth;
  }
  if (topic == Topic::kCommand || topic == Topic::kStatus) {
    return 2 * o.max_robots + 16;
  }
  if (topic != Topic::kGoal && o.role == Role::kRobot) {
    return std::max(kInputDepth, o.max_robots + 8);
  }
  return kInputDepth;
}

}  // namespace

Outbox::Outbox(const OutboxOptions& options, realtime::Counters<EventCounters>& counters)
    : options_(options),
      counters_(counters),
      sonar_(depth(options, Topic::kSonar)),
      pose_(depth(options, Topic::kPose)),
      goal_(depth(options, Topic::kGoal)),
      command_(depth(options, Topic::kCommand)),
      status_(depth(options, Topic::kStatus)),
      debug_(depth(options, Topic::kDebug)),
      hops_(options.hop_trace) {}

Outbox::~Outbox() {
  stop(0);
}

bool Outbox::empty() const noexcept {
  return sonar_.empty() && pose_.empty() && goal_.empty() && command_.empty() && status_.empty() &&
         debug_.empty() && !publisher_busy_.load(std::memory_order_acquire) &&
         !drain_lock_.load(std::memory_order_acquire);
}

void Outbox::wake_publisher() noexcept {
  pending_.fetch_add(1, std::memory_order_release);
  pending_.notify_one();
}

void Outbox::start(OutboxWriter& writer) {
  if (running_.load(std::memory_order_acquire)) {
    return;
  }
  writer_ = &writer;
  drain_lock_.store(false, std::memory_order_release);
  running_.store(true, std::memory_order_release);
  publisher_ = std::thread([this] { publisher_loop(); });
}

void Outbox::stop(std::int64_t drain_timeout_ns) noexcept {
  if (!running_.load()) {
    return;
  }
  const std::int64_t deadline_ns = realtime::monotonic_now_ns() + drain_timeout_ns;
  while (!empty() && realtime::monotonic_now_ns() < deadline_ns) {
    wake_publisher();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  running_.store(false);
  wake_publisher();
  if (publisher_.joinable()) {
    publisher_.join();
  }
  // A replying listener still writing finishes; later ones see running_ false.
  while (drain_lock_.exchange(true, std::memory_order_acquire)) {
    std::this_thread::yield();
  }
  drain_lock_.store(false, std::memory_order_release);
  hops_.print(to_string(options_.role));
}

void Outbox::ring_and_reply(realtime::Doorbell& bell, std::size_t slot) noexcept {
  const std::uint32_t generation = bell.wait_generation();
  // Only for a parked (event-triggered, idle) control thread: a periodic loop never parks, so
  // there the listener never touches the queues. A thread that parks just after this check is
  // woken by the ring below and its command goes through the publisher thread as usual.
  const bool can_reply =
      options_.reply_on_receive && bell.parked() && running_.load(std::memory_order_acquire);
  if (hops_.enabled()) {
    traced_bell_.store(&bell, std::memory_order_relaxed);
  }
  if (can_reply) {
    replying_.store(true, std::memory_order_seq_cst);  // before the ring: the cycle sees it
  }
  const bool woke = bell.ring(slot, realtime::monotonic_now_ns());
  if (!can_reply) {
    return;
  }
  if (woke) {
    // The control thread runs on another core (or preempts us here: it has the higher
    // priority); its command lands in the queue within one short cycle.
    const std::int64_t give_up_ns = realtime::monotonic_now_ns() + options_.reply_wait_ns;
    while (command_.empty() && bell.wait_generation() == generation &&
           realtime::monotonic_now_ns() < give_up_ns) {
      realtime::cpu_relax();
    }
  }
  replying_.store(false, std::memory_order_seq_cst);
  handoff_sync_.fetch_add(1, std::memory_order_acq_rel);  // pairs with enqueue()'s
  if (!command_.empty() || !status_.empty()) {
    if (!try_drain_exclusive()) {
      wake_publisher();  // the publisher thread holds the queues: it drains again
    }
  }
}

bool Outbox::try_drain_exclusive() {
  if (drain_lock_.exchange(true, std::memory_order_acquire)) {
    return false;
  }
  // stop() takes the lock after clearing running_: once stopping, a listener writes nothing
  // (the adapter may be deleting its writers).
  if (running_.load(std::memory_order_acquire)) {
    (void)drain(*writer_);
  }
  drain_lock_.store(false, std::memory_order_release);
  return true;
}

void Outbox::drain_locked() {
  // A replying listener holds the lock for one write at most.
  while (drain_lock_.exchange(true, std::memory_order_acquire)) {
    std::this_thread::yield();
  }
  (void)drain(*writer_);
  drain_lock_.store(false, std::memory_order_release);
}

void Outbox::publisher_loop() {
  while (true) {
    const std::uint32_t seen = pending_.load(std::memory_order_acquire);
    publisher_busy_.store(true, std::memory_order_release);
    drain_locked();
    publisher_busy_.store(false, std::memory_order_release);
    if (!running_.load(std::memory_order_acquire)) {
      drain_locked();
      return;
    }
    pending_.wait(seen, std::memory_order_acquire);
  }
}

template <class Sample>
void Outbox::drain_queue(realtime::SpscQueue<Sample>& queue, Sample& scratch, OutboxWriter& writer,
                         bool& any) {
  constexpr Topic kTopic = kTopicOf<Sample>;
  while (queue.pop(scratch)) {
    any = true;
    std::int64_t popped_ns = 0;
    if constexpr (kTopic == Topic::kCommand) {
      if (hops_.enabled()) {
        popped_ns = realtime::monotonic_now_ns();
        const std::int64_t handoff_ns = handoff_ns_.load(std::memory_order_relaxed);
        const realtime::Doorbell* bell = traced_bell_.load(std::memory_order_relaxed);
        // Not before the first ring; watchdog cycles (no ring) still count, at a period.
        if (const std::int64_t ring_ns = bell != nullptr ? bell->last_ring_ns() : 0; ring_ns > 0) {
          hops_.record(HopTrace::kRingToWake, scratch.stamp_ns - ring_ns);
        }
        hops_.record(HopTrace::kWakeToHandoff, handoff_ns - scratch.stamp_ns);
        hops_.record(HopTrace::kHandoffToWriter, popped_ns - handoff_ns);
      }
    }
    const bool written = writer.write(static_cast<const Sample&>(scratch));
    if (popped_ns != 0) {
      hops_.record(HopTrace::kWrite, realtime::monotonic_now_ns() - popped_ns);
    }
    counters_.add(written ? &EventCounters::published : &EventCounters::write_failed,
                  index(kTopic));
  }
}

bool Outbox::drain(OutboxWriter& writer) {
  bool any = false;
  // Statics of this thread only: the sonar and debug buffers are too big for a comfortable
  // stack frame.
  thread_local SonarSample sonar;
  thread_local PoseSample pose;
  thread_local GoalSample goal;
  thread_local CommandSample command;
  thread_local StatusSample status;
  thread_local DebugSample debug;
  drain_queue(command_, command, writer, any);  // commands first: they close the loop
  drain_queue(sonar_, sonar, writer, any);
  drain_queue(pose_, pose, writer, any);
  drain_queue(goal_, goal, writer, any);
  drain_queue(status_, status, writer, any);
  drain_queue(debug_, debug, writer, any);  // last: the viewers' low-rate extra
  return any;
}

}  // namespace fuzzynav::server::transport
