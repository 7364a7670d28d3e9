#pragma once
// A DDS participant of fuzzynav, backend-neutral: the two ports, the endpoint plan, and the
// policy every backend shares; a backend (fastdds/, cyclonedds/) is a thin vendor adapter.
//
//   DDS listener ──receive(endpoint, id, fill)──▶ Inbox ──latest_*()──▶ control loop
//   control loop ──publish()──▶ Outbox ──publisher thread──▶ send(endpoint, sample) ──▶ DDS
//
// start() plans the endpoints (endpoint_plan.hpp), asks the adapter to open the participant
// and create each planned endpoint, then starts the outbox. Here, not in the adapters: the
// robot binding's refusal of foreign ids, which writer a command goes to (by robot, O(1)),
// the error texts, matched counts, and stop() (drain, wait for acknowledgements, close).
// No DDS type crosses this header.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "server/realtime/counters.hpp"
#include "server/realtime/id_index.hpp"
#include "server/transport/endpoint_plan.hpp"
#include "server/transport/inbox.hpp"
#include "server/transport/outbox.hpp"
#include "server/transport/samples.hpp"
#include "server/transport/security_options.hpp"
#include "server/transport/topics.hpp"
#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::transport {

// A listener callback takes at most this many samples, so that a flood cannot pin its thread.
inline constexpr int kMaxTakesPerCallback = 1024;

// The commands a participant received (a robot reads only its own), as they arrived on the
// listener threads: the benchmark of a hot standby's failover (longest_command_gap_s).
struct CommandArrivals {
  std::uint64_t received = 0;
  std::uint64_t stale = 0;          // commands with state stale (a stale stop)
  std::int64_t longest_gap_ns = 0;  // between two consecutive arrivals
  std::int64_t last_ns = 0;         // CLOCK_MONOTONIC of the newest arrival (0: none yet)
  std::int64_t since_ns = 0;        // the last reset_command_arrivals()
};

class Transport : private OutboxWriter {
 public:
  explicit Transport(const TransportOptions& options);
  ~Transport() override;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  // Creates the planned DDS entities and starts the publisher thread; throws TransportError.
  void start();
  // Flushes the outbox (bounded wait), waits for reliable writes to be acknowledged (bounded),
  // then deletes every entity. Idempotent. A backend's destructor calls it.
  void stop() noexcept;

  [[nodiscard]] virtual std::string_view backend_name() const noexcept = 0;
  [[nodiscard]] const TransportOptions& options() const noexcept { return options_; }
  // The DDS topic names of `topic` once started (ROS 2 profile: one per robot namespace), for
  // messages; before start(), fuzzynav's <prefix>/<topic>.
  [[nodiscard]] std::string topic_name(Topic topic) const;
  [[nodiscard]] const EndpointPlan& plan() const noexcept { return plan_; }
  // Remote endpoints matched on `topic`: readers when we publish it, writers when we read it.
  [[nodiscard]] std::size_t matched(Topic topic) const noexcept;
  // The same, counting only the endpoints that carry `robot_id`: shared ones, and with the
  // per-robot binding (or the ROS 2 profile) that robot's own.
  [[nodiscard]] std::size_t matched(Topic topic, std::string_view robot_id) const noexcept;

  [[nodiscard]] Inbox& inbox() noexcept { return inbox_; }
  [[nodiscard]] Outbox& outbox() noexcept { return outbox_; }
  [[nodiscard]] EventCounters counters() const noexcept { return counters_.snapshot(); }
  // Command arrivals since the last reset (any thread; relaxed, for measurements).
  [[nodiscard]] CommandArrivals command_arrivals() const noexcept;
  void reset_command_arrivals() noexcept;

 protected:
  // --- the vendor adapter: entities and wire types only ---
  // The participant (with DDS Security when options().security.enabled) and the topics marked
  // in plan().topics; throws TransportError.
  virtual void open() = 0;
  // Creates plan().endpoints[e] (a writer or a reader with its listener); false when DDS
  // refused it (the error text is made here).
  virtual bool create(std::size_t e) = 0;
  // Waits up to timeout_ns for writer e's reliable samples to be acknowledged.
  virtual void wait_acknowledged(std::size_t e, std::int64_t timeout_ns) noexcept = 0;
  // Deletes every entity, after which no listener of ours runs.
  virtual void close() noexcept = 0;
  // Writes through writer e (the outbox's one consumer at a time calls these).
  virtual bool send(std::size_t e, const SonarSample& s) = 0;
  virtual bool send(std::size_t e, const PoseSample& s) = 0;
  virtual bool send(std::size_t e, const GoalSample& s) = 0;
  virtual bool send(std::size_t e, const CommandSample& s) = 0;
  virtual bool send(std::size_t e, const StatusSample& s) = 0;
  virtual bool send(std::size_t e, const DebugSample& s) = 0;

  // --- listener threads ---
  // A sample taken by reader e, keyed robot_id; fill(Sample&) converts it (wire.hpp).
  template <class Sample, class Fill>
  void receive(std::size_t e, std::string_view robot_id, Fill&& fill) {
    if (const auto& robot = plan_.endpoints[e].robot; robot && plan_.robots[*robot] != robot_id) {
      refuse(e, robot_id);
      return;
    }
    if constexpr (std::is_same_v<Sample, CommandSample>) {
      RobotState state = RobotState::kWaiting;
      if (inbox_.deliver<Sample>(robot_id, [&](Sample& s) {
            const bool ok = fill(s);
            state = s.state;
            return ok;
          })) {
        note_command(state);
      }
    } else {
      (void)inbox_.deliver<Sample>(robot_id, fill);
    }
  }
  // Remote endpoints matched with endpoint e now.
  void set_matched(std::size_t e, std::size_t current) noexcept;
  [[nodiscard]] realtime::Counters<EventCounters>& events() noexcept { return counters_; }

 private:
  bool write(const SonarSample& s) override;
  bool write(const PoseSample& s) override;
  bool write(const GoalSample& s) override;
  bool write(const CommandSample& s) override;
  bool write(const StatusSample& s) override;
  bool write(const DebugSample& s) override;
  template <class Sample>
  bool write_shared(const Sample& s);
  void create_all();
  // matched(), of the endpoints of one robot (and the shared ones) when robot_id is given.
  [[nodiscard]] std::size_t matched_of(Topic topic,
                                       const std::string_view* robot_id) const noexcept;
  void refuse(std::size_t e, std::string_view robot_id) noexcept;
  void note_command(RobotState state) noexcept;

  TransportOptions options_;
  realtime::Counters<EventCounters> counters_;
  Inbox inbox_;
  Outbox outbox_;
  EndpointPlan plan_;
  std::unique_ptr<realtime::IdIndex> served_;            // plan_.robots -> index (built by start())
  std::unique_ptr<std::atomic<std::size_t>[]> matched_;  // per endpoint
  bool started_ = false;
  std::atomic<std::uint64_t> commands_received_{0};
  std::atomic<std::uint64_t> stale_commands_{0};
  std::atomic<std::int64_t> longest_command_gap_ns_{0};
  std::atomic<std::int64_t> last_command_ns_{0};
  std::atomic<std::int64_t> arrivals_since_ns_{0};
};

// The QoS profile of a fuzzynav endpoint: "<topic>_writer" / "<topic>_reader", and for the cmd
// topic under exclusive ownership (TransportOptions::exclusive_commands) "cmd_exclusive_writer"
// / "cmd_exclusive_reader" (Fast DDS profile names; the Cyclone file's ownership="exclusive").
std::string qos_profile_name(const TransportOptions& options, Topic topic, Direction direction);

// Backend names this build knows, e.g. {"fastdds", "cyclonedds"}.
std::vector<std::string> available_backends();
// The backend named by options.backend; throws TransportError naming the built backends when
// it is unknown or not built.
std::unique_ptr<Transport> make_transport(const TransportOptions& options);

}  // namespace fuzzynav::server::transport
