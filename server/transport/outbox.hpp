#pragma once
// The sending port: producers (the control thread, a tool's main thread) queue samples; one
// consumer at a time writes them through the vendor adapter (an OutboxWriter).
//   producer ──publish(sample)──▶ SpscQueue per topic ──publisher thread──▶ writer.write(sample)
//   listener whose scan woke the parked control thread ──ring_and_reply()──▶ writes that
//                                                   cycle's command itself (no second wake-up)
// publish() never blocks, allocates or throws. The hand-off between publish() and a replying
// listener, and the one-consumer rule of the queues, are synchronised here and nowhere else.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <thread>

#include "server/realtime/counters.hpp"
#include "server/realtime/doorbell.hpp"
#include "server/realtime/spsc_queue.hpp"
#include "server/transport/hop_trace.hpp"
#include "server/transport/samples.hpp"
#include "server/transport/topics.hpp"

namespace fuzzynav::server::transport {

// The write side of a vendor adapter; called by one thread at a time. False: the write failed.
class OutboxWriter {
 public:
  virtual ~OutboxWriter() = default;
  virtual bool write(const SonarSample& s) = 0;
  virtual bool write(const PoseSample& s) = 0;
  virtual bool write(const GoalSample& s) = 0;
  virtual bool write(const CommandSample& s) = 0;
  virtual bool write(const StatusSample& s) = 0;
  virtual bool write(const DebugSample& s) = 0;
};

struct OutboxOptions {
  Role role = Role::kService;
  // Commands and statuses: two per robot in flight. Robot role: the robots this process
  // publishes for (a fleet gateway, the scale bench), one tick of each fitting the queues.
  std::size_t max_robots = 64;
  bool reply_on_receive = true;  // dds.reply_on_receive
  bool hop_trace = false;        // dds.hop_trace
  // How long a listener that woke the parked control thread waits for that cycle's command
  // before it leaves the write to the publisher thread (a cycle of one robot takes tens of
  // microseconds; tests that check who writes give it longer).
  std::int64_t reply_wait_ns = 500'000;
};

class Outbox {
 public:
  Outbox(const OutboxOptions& options, realtime::Counters<EventCounters>& counters);
  ~Outbox();
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;

  // --- producers (one thread per topic): false (and counted) when the queue is full or the
  // role does not publish the topic ---
  bool publish(const SonarSample& s) noexcept { return enqueue(sonar_, s); }
  bool publish(const PoseSample& s) noexcept { return enqueue(pose_, s); }
  bool publish(const GoalSample& s) noexcept { return enqueue(goal_, s); }
  bool publish(const CommandSample& s) noexcept { return enqueue(command_, s); }
  bool publish(const StatusSample& s) noexcept { return enqueue(status_, s); }
  bool publish(const DebugSample& s) noexcept { return enqueue(debug_, s); }

  // --- the owner ---
  // Starts the publisher thread writing through `writer` (which outlives stop()).
  void start(OutboxWriter& writer);
  // Drains what is queued (up to `drain_timeout_ns`), then joins the publisher thread; after
  // it no listener writes either. Idempotent.
  void stop(std::int64_t drain_timeout_ns) noexcept;
  // Without a publisher thread (tests): writes everything queued now, on the calling thread;
  // true when something was written.
  bool drain(OutboxWriter& writer);
  // True once every queue is empty and no thread is writing.
  [[nodiscard]] bool empty() const noexcept;

  // --- listener threads ---
  // Rings `bell` for a delivered scan of `slot`. When that woke a parked event-triggered
  // control thread, waits (spinning, bounded) for the cycle to end and writes its command on
  // this thread, as a plain DDS echo does in its listener. Otherwise (periodic loop, busy
  // control thread, reply_on_receive off) it only rings.
  void ring_and_reply(realtime::Doorbell& bell, std::size_t slot) noexcept;

 private:
  template <class Sample>
  bool enqueue(realtime::SpscQueue<Sample>& queue, const Sample& sample) noexcept;
  void wake_publisher() noexcept;
  void publisher_loop();
  // Drains under drain_lock_ (the queues have one consumer at a time: the publisher thread or
  // a replying listener). False when another thread holds it.
  bool try_drain_exclusive();
  void drain_locked();
  template <class Sample>
  void drain_queue(realtime::SpscQueue<Sample>& queue, Sample& scratch, OutboxWriter& writer,
                   bool& any);

  OutboxOptions options_;
  realtime::Counters<EventCounters>& counters_;
  realtime::SpscQueue<SonarSample> sonar_;
  realtime::SpscQueue<PoseSample> pose_;
  realtime::SpscQueue<GoalSample> goal_;
  realtime::SpscQueue<CommandSample> command_;
  realtime::SpscQueue<StatusSample> status_;
  realtime::SpscQueue<DebugSample> debug_;
  OutboxWriter* writer_ = nullptr;
  // Publisher wake-up: producers bump `pending_` and notify (a futex wake, never a wait).
  std::atomic<std::uint32_t> pending_{0};
  std::atomic<bool> running_{false};
  std::atomic<bool> publisher_busy_{false};
  // A listener is waiting to write the coming command itself: enqueue() leaves the publisher
  // thread asleep.
  std::atomic<bool> replying_{false};
  // The hand-off between enqueue() and a replying listener is store-buffering (each side
  // stores, then loads what the other stored). Both sides do an acq_rel read-modify-write of
  // this word in between: the RMWs are totally ordered, so the later one sees everything before
  // the earlier one. Standalone fences would do the same, but ThreadSanitizer does not model
  // them (GCC refuses them under -fsanitize=thread).
  std::atomic<std::uint32_t> handoff_sync_{0};
  std::atomic<bool> drain_lock_{false};
  std::atomic<const realtime::Doorbell*> traced_bell_{nullptr};  // hop trace: the ringing bell
  HopTrace hops_;
  std::atomic<std::int64_t> handoff_ns_{0};  // hop trace only: the newest command's hand-off
  std::thread publisher_;
};

template <class Sample>
bool Outbox::enqueue(realtime::SpscQueue<Sample>& queue, const Sample& sample) noexcept {
  constexpr Topic kTopic = kTopicOf<Sample>;
  if (!publishes(options_.role, kTopic) || !queue.push(sample)) {
    counters_.add(&EventCounters::outbox_dropped, index(kTopic));
    return false;
  }
  if (kTopic == Topic::kCommand && hops_.enabled()) {
    handoff_ns_.store(realtime::monotonic_now_ns(), std::memory_order_relaxed);
  }
  // Pairs with ring_and_reply(): either we see the replying listener, or it sees this sample
  // after it stopped waiting (handoff_sync_ above). One lock-free RMW, no lock.
  handoff_sync_.fetch_add(1, std::memory_order_acq_rel);
  if (!replying_.load(std::memory_order_relaxed)) {
    wake_publisher();
  }
  return true;
}

}  // namespace fuzzynav::server::transport
