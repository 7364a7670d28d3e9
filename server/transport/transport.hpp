#pragma once
// The backend-neutral transport of fuzzynav (Fast DDS and Cyclone DDS implement it).
//
// Data flow (role kService):
//   DDS listener threads ──deliver_*()──▶ per-robot LatestTable (triple buffers)
//                                              │ latest_*() : the control thread, lock-free
//   control thread ──publish(Command|Status)──▶ SpscQueue outbox ──publisher thread──▶ write_*()
// In an event-triggered loop the listener whose sonar woke the parked control thread waits for
// that cycle and writes the command itself (one consumer of the outbox at a time), so the
// reaction path has one thread wake-up (the control thread's), not two.
// The robot role (fuzzynav-sim) publishes sonar, pose and goal and reads commands; the operator
// role (fuzzynav-ctl) publishes goals and reads statuses. Samples are plain structs
// (samples.hpp); no DDS type crosses this header.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "server/transport/robot_table.hpp"
#include "server/transport/samples.hpp"
#include "server/transport/security_options.hpp"
#include "server/transport/spsc_queue.hpp"

namespace fuzzynav::server::transport {

enum class Role : std::uint8_t { kService, kRobot, kOperator };
enum class Topic : std::uint8_t { kSonar, kPose, kGoal, kCommand, kStatus };
inline constexpr std::size_t kTopicCount = 5;

std::string_view to_string(Role r) noexcept;
std::string_view to_string(Topic t) noexcept;
// Whether `role` publishes / subscribes `topic`.
bool publishes(Role role, Topic topic) noexcept;
bool subscribes(Role role, Topic topic) noexcept;

struct TransportOptions {
  std::string backend = "fastdds";
  int domain_id = 0;
  // QoS source of truth: Fast DDS XML profiles (or the Cyclone config). Empty: the backend's
  // built-in defaults (loopback unicast discovery is then not guaranteed).
  std::string qos_file;
  std::string topic_prefix = "fuzzynav";  // topics are <prefix>/sonar, <prefix>/cmd, ...
  std::string participant_name = "fuzzynav";
  Role role = Role::kService;
  std::size_t max_robots = 64;
  SecurityOptions security;  // off by default
};

// Sonar arrivals for an event-triggered control loop. A DDS listener marks the robot's slot and
// rings (an atomic add, plus a futex wake only while the control thread is parked); the control
// thread parks on the ring counter with an absolute CLOCK_MONOTONIC deadline, then takes the
// marks. No lock, no allocation on either side.
class SonarDoorbell {
 public:
  explicit SonarDoorbell(std::size_t capacity);

  // --- listener threads ---
  // True when the control thread was parked in wait() (an event-triggered loop, idle): it is
  // woken and will cycle; wait_generation() moves when it parks again after that cycle.
  bool ring(std::size_t slot, std::int64_t now_ns) noexcept;
  // Whether the control thread is parked in wait() now (only an event-triggered loop parks).
  [[nodiscard]] bool parked() const noexcept {
    return parked_.load(std::memory_order_seq_cst) != 0;
  }
  // Bumped each time the control thread enters wait(): its previous cycle has ended, and
  // everything that cycle published is in the outbox.
  [[nodiscard]] std::uint32_t wait_generation() const noexcept {
    return waits_.load(std::memory_order_acquire);
  }

  // --- the control thread ---
  // Monotonic ring count (wraps); a mark is set before the count moves, so marks taken after
  // reading the count include every ring it counts.
  [[nodiscard]] std::uint32_t rings() const noexcept {
    return count_.load(std::memory_order_acquire);
  }
  // CLOCK_MONOTONIC time of the newest ring (0: none yet).
  [[nodiscard]] std::int64_t last_ring_ns() const noexcept {
    return last_ring_ns_.load(std::memory_order_acquire);
  }
  // Parks until rings() != seen or CLOCK_MONOTONIC reaches deadline_ns; true when rung.
  bool wait(std::uint32_t seen, std::int64_t deadline_ns) noexcept;
  // The slots marked in 64-slot word `word` since its last take, cleared (bit i: slot 64w + i).
  [[nodiscard]] std::uint64_t take(std::size_t word) noexcept {
    return marks_[word].exchange(0, std::memory_order_acq_rel);
  }
  [[nodiscard]] std::size_t words() const noexcept { return words_; }

 private:
  std::size_t words_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> marks_;
  alignas(64) std::atomic<std::uint32_t> count_{0};
  std::atomic<std::uint32_t> parked_{0};
  std::atomic<std::uint32_t> waits_{0};
  std::atomic<std::int64_t> last_ring_ns_{0};
};

// Debug/bench-only hop stamps of the command path (FUZZYNAV_TRANSPORT_HOPS=1 in the
// environment; otherwise nothing is allocated and each hop costs one predictable branch). Per
// command: ring -> the cycle's wake-up (its stamp_ns), wake-up -> hand-off to the outbox (the
// cycle's work), hand-off -> writer has it (the
// publisher thread's wake-up, or the listener's spin), the DDS write call. Printed to stderr
// when the publisher thread stops.
class HopTrace {
 public:
  enum Hop : std::uint8_t { kRingToWake, kWakeToHandoff, kHandoffToWriter, kWrite, kHopCount };
  HopTrace();
  [[nodiscard]] bool enabled() const noexcept { return capacity_ != 0; }
  // Any one thread per hop at a time (the hops are recorded by the consumer of the outbox).
  void record(Hop hop, std::int64_t ns) noexcept;
  // Prints and clears the trace (the publisher thread has stopped).
  void print(std::string_view who);

 private:
  std::size_t capacity_ = 0;
  std::unique_ptr<std::int64_t[]> values_[kHopCount];
  std::size_t counts_[kHopCount] = {};
};

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Event counters; each is monotonic over the transport's life.
struct EventCounters {
  std::uint64_t received[kTopicCount] = {};
  std::uint64_t published[kTopicCount] = {};
  std::uint64_t outbox_dropped[kTopicCount] = {};   // publish() found the outbox full
  std::uint64_t write_failed[kTopicCount] = {};     // the DDS write returned an error
  std::uint64_t deadline_missed[kTopicCount] = {};  // requested (reader) or offered (writer)
  std::uint64_t liveliness_lost = 0;                // our writers lost liveliness
  std::uint64_t liveliness_changed = 0;             // a matched remote writer stopped being alive
  std::uint64_t samples_lost = 0;
  std::uint64_t robots_rejected = 0;  // samples of robots with no free slot or a bad id
  std::uint64_t invalid_wire = 0;     // samples the backend could not convert
  // Samples that a robot's partition carried under another robot's id, refused before any table
  // saw them (DDS Security with dds.security.bind_robots).
  std::uint64_t identity_mismatches = 0;
};

class Transport {
 public:
  explicit Transport(const TransportOptions& options);
  virtual ~Transport();
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  // Creates DDS entities and starts the publisher thread; throws TransportError.
  virtual void start() = 0;
  // Flushes the outbox (bounded wait), then tears down. Idempotent.
  virtual void stop() noexcept = 0;
  [[nodiscard]] virtual std::string_view backend_name() const noexcept = 0;
  // Remote endpoints matched on `topic`: readers when we publish it, writers when we read it.
  [[nodiscard]] virtual std::size_t matched(Topic topic) const noexcept = 0;

  [[nodiscard]] const TransportOptions& options() const noexcept { return options_; }
  [[nodiscard]] std::string topic_name(Topic topic) const;

  // --- reading (one reader thread per topic; lock-free, allocation-free) ---
  [[nodiscard]] const RobotDirectory& robots() const noexcept { return robots_; }
  // The control thread only: frees an expired or evicted robot's slot for the next new robot.
  void release_robot(std::size_t slot) noexcept { robots_.release(slot); }
  // Rung by every delivered sonar sample (the event-triggered loop waits on it).
  [[nodiscard]] SonarDoorbell& sonar_doorbell() noexcept { return sonar_bell_; }
  [[nodiscard]] const SonarSample* latest_sonar(std::size_t slot) noexcept {
    return sonar_.latest(slot);
  }
  [[nodiscard]] const PoseSample* latest_pose(std::size_t slot) noexcept {
    return pose_.latest(slot);
  }
  [[nodiscard]] const GoalSample* latest_goal(std::size_t slot) noexcept {
    return goal_.latest(slot);
  }
  [[nodiscard]] const CommandSample* latest_command(std::size_t slot) noexcept {
    return command_.latest(slot);
  }
  [[nodiscard]] const StatusSample* latest_status(std::size_t slot) noexcept {
    return status_.latest(slot);
  }

  // --- publishing (one producer thread per topic): never blocks, never allocates, never
  // throws; false (and counted) when the outbox is full or the role does not publish it ---
  bool publish(const SonarSample& s) noexcept { return enqueue(Topic::kSonar, sonar_out_, s); }
  bool publish(const PoseSample& s) noexcept { return enqueue(Topic::kPose, pose_out_, s); }
  bool publish(const GoalSample& s) noexcept { return enqueue(Topic::kGoal, goal_out_, s); }
  bool publish(const CommandSample& s) noexcept {
    return enqueue(Topic::kCommand, command_out_, s);
  }
  bool publish(const StatusSample& s) noexcept { return enqueue(Topic::kStatus, status_out_, s); }

  [[nodiscard]] EventCounters counters() const noexcept;
  // True once the outbox is empty and the publisher thread is idle.
  [[nodiscard]] bool outbox_empty() const noexcept;

 protected:
  // --- for backends: DDS listener threads deliver received samples. fill(Sample&) converts
  // in place and returns false when the wire sample is unusable. ---
  template <class Fill>
  void deliver_sonar(std::string_view robot_id, Fill&& fill) {
    if (const auto slot = deliver(Topic::kSonar, sonar_, robot_id, fill)) {
      reply_on_receive(*slot);
    }
  }
  template <class Fill>
  void deliver_pose(std::string_view robot_id, Fill&& fill) {
    deliver(Topic::kPose, pose_, robot_id, fill);
  }
  template <class Fill>
  void deliver_goal(std::string_view robot_id, Fill&& fill) {
    deliver(Topic::kGoal, goal_, robot_id, fill);
  }
  template <class Fill>
  void deliver_command(std::string_view robot_id, Fill&& fill) {
    deliver(Topic::kCommand, command_, robot_id, fill);
  }
  template <class Fill>
  void deliver_status(std::string_view robot_id, Fill&& fill) {
    deliver(Topic::kStatus, status_, robot_id, fill);
  }

  // Called on the publisher thread for each dequeued sample; return false on a write error.
  virtual bool write(const SonarSample& s) = 0;
  virtual bool write(const PoseSample& s) = 0;
  virtual bool write(const GoalSample& s) = 0;
  virtual bool write(const CommandSample& s) = 0;
  virtual bool write(const StatusSample& s) = 0;

  void start_publisher_thread();
  // Writes everything queued now, on the calling thread; true when something was written. The
  // publisher thread calls it; a backend without that thread (a test double) may call it too.
  bool drain_outbox();
  // Drains what is queued (up to `drain_timeout_ns`), then joins the publisher thread.
  void stop_publisher_thread(std::int64_t drain_timeout_ns) noexcept;

  // Listener-side event counting (relaxed atomics).
  void count_deadline_missed(Topic topic, std::uint64_t n = 1) noexcept;
  void count_liveliness_lost(std::uint64_t n = 1) noexcept;
  void count_liveliness_changed(std::uint64_t n = 1) noexcept;
  void count_samples_lost(std::uint64_t n = 1) noexcept;
  void count_invalid_wire() noexcept;
  // A sample refused by the robot binding; returns the count so far, for rate-limited logging.
  std::uint64_t count_identity_mismatch() noexcept {
    return counters_.identity_mismatches.fetch_add(1, std::memory_order_relaxed) + 1;
  }

  // CLOCK_MONOTONIC in ns: the receive time stamped on every delivered sample.
  [[nodiscard]] static std::int64_t monotonic_now_ns() noexcept;

 private:
  template <class Sample>
  bool enqueue(Topic topic, SpscQueue<Sample>& queue, const Sample& sample) noexcept;
  // The slot written, or nullopt when the robot was rejected or the sample discarded.
  template <class Sample, class Fill>
  std::optional<std::size_t> deliver(Topic topic, LatestTable<Sample>& table,
                                     std::string_view robot_id, Fill& fill);
  void publisher_loop();
  void wake_publisher() noexcept;
  // Rings the sonar doorbell. When that woke a parked event-triggered control thread, this
  // listener thread waits (spinning, bounded by kReplySpinNs) for the cycle to end and writes
  // its command itself, as a plain DDS echo does in its listener: no publisher-thread wake-up
  // in the reaction path. Otherwise (periodic loop, busy control thread) it only rings.
  void reply_on_receive(std::size_t slot) noexcept;
  // Drains the outbox under drain_lock_ (the outbox has one consumer at a time: the publisher
  // thread, or a replying listener). False when another thread holds it.
  bool try_drain_exclusive();
  // The publisher thread: waits for drain_lock_, then drains.
  void drain_locked();

  struct AtomicCounters {
    std::atomic<std::uint64_t> received[kTopicCount] = {};
    std::atomic<std::uint64_t> published[kTopicCount] = {};
    std::atomic<std::uint64_t> outbox_dropped[kTopicCount] = {};
    std::atomic<std::uint64_t> write_failed[kTopicCount] = {};
    std::atomic<std::uint64_t> deadline_missed[kTopicCount] = {};
    std::atomic<std::uint64_t> liveliness_lost{0};
    std::atomic<std::uint64_t> liveliness_changed{0};
    std::atomic<std::uint64_t> samples_lost{0};
    std::atomic<std::uint64_t> robots_rejected{0};
    std::atomic<std::uint64_t> invalid_wire{0};
    std::atomic<std::uint64_t> identity_mismatches{0};
  };

  TransportOptions options_;
  RobotDirectory robots_;
  SonarDoorbell sonar_bell_;
  LatestTable<SonarSample> sonar_;
  LatestTable<PoseSample> pose_;
  LatestTable<GoalSample> goal_;
  LatestTable<CommandSample> command_;
  LatestTable<StatusSample> status_;
  SpscQueue<SonarSample> sonar_out_;
  SpscQueue<PoseSample> pose_out_;
  SpscQueue<GoalSample> goal_out_;
  SpscQueue<CommandSample> command_out_;
  SpscQueue<StatusSample> status_out_;
  AtomicCounters counters_;
  // Publisher wake-up: producers bump `pending_` and notify (a futex wake, never a wait).
  std::atomic<std::uint32_t> pending_{0};
  std::atomic<bool> publisher_running_{false};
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
  // FUZZYNAV_REPLY_ON_RECEIVE=0 in the environment turns the listener reply off (A/B
  // measurements; every command then goes through the publisher thread).
  bool reply_enabled_ = true;
  std::atomic<bool> drain_lock_{false};
  HopTrace hops_;
  std::atomic<std::int64_t> handoff_ns_{0};  // hop trace only: the newest command's hand-off
  std::thread publisher_;
};

template <class Sample>
bool Transport::enqueue(Topic topic, SpscQueue<Sample>& queue, const Sample& sample) noexcept {
  const auto t = static_cast<std::size_t>(topic);
  if (!publishes(options_.role, topic) || !queue.push(sample)) {
    counters_.outbox_dropped[t].fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  if (hops_.enabled() && topic == Topic::kCommand) {
    handoff_ns_.store(monotonic_now_ns(), std::memory_order_relaxed);
  }
  // Pairs with reply_on_receive(): either we see the replying listener, or it sees this sample
  // after it stopped waiting (handoff_sync_ above). One lock-free RMW, no lock.
  handoff_sync_.fetch_add(1, std::memory_order_acq_rel);
  if (!replying_.load(std::memory_order_relaxed)) {
    wake_publisher();
  }
  return true;
}

template <class Sample, class Fill>
std::optional<std::size_t> Transport::deliver(Topic topic, LatestTable<Sample>& table,
                                              std::string_view robot_id, Fill& fill) {
  const auto t = static_cast<std::size_t>(topic);
  const auto slot = robots_.find_or_claim(robot_id);
  if (!slot) {
    counters_.robots_rejected.fetch_add(1, std::memory_order_relaxed);
    return std::nullopt;
  }
  const std::int64_t now_ns = monotonic_now_ns();
  const bool converted = table.write(*slot, [&](Sample& s) {
    s.robot_id.assign(robot_id);
    s.receive_ns = now_ns;
    return fill(s);  // may refine receive_ns (test doubles on a fake clock)
  });
  counters_.received[t].fetch_add(1, std::memory_order_relaxed);
  if (!converted) {
    counters_.invalid_wire.fetch_add(1, std::memory_order_relaxed);
    return std::nullopt;
  }
  return slot;
}

// Backend names this build knows, e.g. {"fastdds", "cyclonedds"}.
std::vector<std::string> available_backends();
// The backend named by options.backend; throws TransportError naming the built backends when
// it is unknown or not built.
std::unique_ptr<Transport> make_transport(const TransportOptions& options);

}  // namespace fuzzynav::server::transport
