#pragma once
// The control loop of fuzzynavd.
//
// Data flow, every period at an absolute deadline (loop.trigger periodic), or whenever a sonar
// scan arrives with the period as the watchdog (loop.trigger event), on the control thread:
//   inbox_.latest_{sonar,pose,goal}(slot) ──validate──▶ robots_[slot] (RobotContext)
//     ──fresh? valid? goal?──▶ planner.step(input, state, now) ──▶ outbox_.publish(command)
//   every status period per robot ──▶ outbox_.publish(status)
//   every debug period per robot (at most loop.debug_per_cycle robots a cycle, round robin)
//     ──▶ outbox_.publish(planner_debug): the planner's internals and obstacle memory
//   timing (lateness, compute, slack) ──▶ histograms;  events_ ──▶ lock-free queue ──▶ logger
// The cycle never allocates, locks, blocks or throws: state lives in fixed tables sized at
// construction, the ports' reads and publishes are lock-free, and a new configuration
// (SIGHUP) is handed over through an atomic pointer, with the planner states of every slot
// made for it by the thread that offers it (and freed, after the swap, by the one that takes
// the old configuration back).
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/planner/planner.hpp"
#include "server/config/daemon_config.hpp"
#include "server/control/cycle_clock.hpp"
#include "server/control/input_validation.hpp"
#include "server/control/loop_events.hpp"
#include "server/control/timing_histogram.hpp"
#include "server/realtime/counters.hpp"
#include "server/realtime/doorbell.hpp"
#include "server/realtime/spsc_queue.hpp"
#include "server/record/cycle_frame.hpp"
#include "server/record/recorder.hpp"
#include "server/transport/inbox.hpp"
#include "server/transport/outbox.hpp"

namespace fuzzynav::server::control {

// The monotonic clock of the loop; tests substitute a fake one.
class MonotonicClock {
 public:
  virtual ~MonotonicClock() = default;
  [[nodiscard]] virtual std::int64_t now_ns() noexcept = 0;
  // Sleeps until the absolute time (CLOCK_MONOTONIC, TIMER_ABSTIME) or returns early on a
  // signal; a fake clock simply jumps there.
  virtual void sleep_until_ns(std::int64_t deadline_ns) noexcept = 0;
  // Event mode: parks until the doorbell's count differs from `seen` or deadline_ns; true when
  // rung. The default (fake clocks) jumps to the deadline unless already rung.
  virtual bool wait_until_ns(realtime::Doorbell& bell, std::uint32_t seen,
                             std::int64_t deadline_ns) noexcept {
    if (bell.rings() == seen) {
      sleep_until_ns(deadline_ns);
    }
    return bell.rings() != seen;
  }
};

// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME).
class SystemClock final : public MonotonicClock {
 public:
  [[nodiscard]] std::int64_t now_ns() noexcept override;
  void sleep_until_ns(std::int64_t deadline_ns) noexcept override;
  // A futex wait on the doorbell with an absolute CLOCK_MONOTONIC timeout.
  bool wait_until_ns(realtime::Doorbell& bell, std::uint32_t seen,
                     std::int64_t deadline_ns) noexcept override;
};

// The seq of one input stream of one robot: a stuck or replayed sensor repeats it, a restarted
// one starts it again lower.
struct SeqTrack {
  std::int64_t seen_ns = -1;  // receive stamp of the newest sample looked at; -1: none yet
  bool seen = false;
  std::uint64_t last = 0;     // its seq, valid sample or not
  std::uint64_t repeats = 0;  // samples with seq == last since it last moved on
};

// Per-robot state, owned by the control thread.
struct RobotContext {
  // The directory slot state (claim generation) this context belongs to; 0: none. A different
  // live state means a new robot took the slot: the context starts afresh.
  std::uint32_t slot_state = 0;
  transport::RobotId id;         // copied at adoption: the control thread's own
  std::int64_t adopted_ns = -1;  // when this context took the slot
  bool active = false;
  // Receive stamps (service clock) of the newest samples already taken in; -1: none yet.
  // Staleness is judged from these: a sample repeating the previous seq is not taken in.
  std::int64_t sonar_rx_ns = -1;
  std::int64_t pose_rx_ns = -1;
  std::int64_t goal_rx_ns = -1;
  std::uint64_t goal_seq = 0;  // the accepted goal's seq and sender stamp, echoed in the status
  std::int64_t goal_stamp_ns = 0;
  SeqTrack sonar_track;
  SeqTrack pose_track;
  std::int64_t last_input_ns = -1;
  std::int64_t last_step_ns = -1;  // event mode: a robot not stepped for a period is due
  std::uint64_t sonar_seq = 0;
  std::int64_t sonar_stamp_ns = 0;
  std::uint64_t pose_seq = 0;
  std::int64_t pose_stamp_ns = 0;
  bool have_sonar = false;  // a valid scan was taken in since the robot appeared
  bool have_pose = false;
  bool sonar_valid = false;  // the newest sample passed validation
  bool pose_valid = false;
  bool sonar_stale = false;
  bool pose_stale = false;
  std::array<core::RangeReading, core::kMaxReadings> readings{};
  std::size_t reading_count = 0;
  core::Pose2D pose;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  core::Goal goal;
  core::PlannerOutput last_output;
  transport::RobotState state = transport::RobotState::kWaiting;
  std::uint64_t command_seq = 0;
  std::uint64_t status_seq = 0;
  std::uint64_t commands = 0;
  std::uint64_t invalid_samples = 0;
  std::uint64_t stale_events = 0;
  std::int64_t next_status_ns = 0;
  std::uint64_t debug_seq = 0;
  std::int64_t next_debug_ns = 0;
  transport::ErrorText last_error;
  TimingHistogram latency;  // sonar receive -> command hand-off
  // Recording (record:): whether this robot is recorded, the planner calls made since its
  // last recorded cycle (record::kCall*), and its cycles the recorder's full queue refused.
  bool recorded = false;
  std::uint8_t pending_calls = 0;
  std::uint32_t dropped_since_frame = 0;
  std::uint64_t records_dropped = 0;
};

// The loop's timing between two marks (ControlLoop::request_mark).
struct TimingWindow {
  bool open = false;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  TimingHistogram lateness;
  TimingHistogram compute;
  TimingHistogram reaction;
};

// Loop-wide counters, readable from any thread as one snapshot (STATUS= lines, tests).
struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t event_cycles = 0;  // event mode: cycles started by a scan (the rest: watchdog)
  std::uint64_t overruns = 0;
  std::uint64_t skipped_slots = 0;
  std::uint64_t overrun_stops = 0;
  std::uint64_t active_robots = 0;
  std::uint64_t invalid_samples = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t config_swaps = 0;
  std::uint64_t robots_expired = 0;   // silent for robots.expire_timeout_s: slot freed
  std::uint64_t robots_evicted = 0;   // table full: the least recently heard stale robot
  std::uint64_t robots_refused = 0;   // table full and nobody stale: the newcomer waits
  std::uint64_t seq_repeats = 0;      // sonar or pose samples repeating their seq: not taken in
  std::uint64_t seq_regressions = 0;  // seq went backwards: counted, taken as a restart
  std::uint64_t records_dropped = 0;  // recorded cycles the recorder's full queue refused
};

class ControlLoop {
 public:
  // `initial` must outlive the loop (or be replaced through offer_config and retired), and so
  // must the ports; the loop reads the inbox's robots and is its only reader.
  // Makes the initial planner's state for every slot (allocates).
  ControlLoop(const config::LoadedConfig& initial, transport::Inbox& inbox,
              transport::Outbox& outbox);
  ~ControlLoop();
  // Records every cycle of the robots `recorder` records (its ring: never waits). Before run()
  // (not thread-safe); nullptr: no recording. The recorder must outlive the loop's run.
  void set_recorder(record::Recorder* recorder) noexcept { recorder_ = recorder; }
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  // --- control thread ---
  // Runs until `stop` is set, in the configured loop.trigger mode; records timing. On exit
  // every known robot is sent a stop command (state shutdown). Applies no RT settings itself.
  //  periodic: sleeps to each absolute slot, then cycle().
  //  event: parks on the inbox's sonar doorbell with the next watchdog deadline (the last
  //         cycle's start + period) as timeout, then cycle_triggered(); the stop flag is seen
  //         within one period.
  void run(const std::atomic<bool>& stop, MonotonicClock& clock) noexcept;
  // One cycle over every robot at time now_ns (what run() calls per slot).
  void cycle(std::int64_t now_ns) noexcept;
  // Event mode: one cycle over the robots whose sonar rang the doorbell since the last take,
  // and those not stepped for a period (staleness, expiry and safe stops still happen).
  void cycle_triggered(std::int64_t now_ns) noexcept;
  // Timing bookkeeping of a finished cycle; returns the outcome (what run() does after cycle()).
  CycleOutcome complete_cycle(CycleClock& schedule, std::int64_t wake_ns,
                              std::int64_t end_ns) noexcept;
  // Event mode: lateness is wake - trigger (the scan's arrival, or the watchdog deadline); an
  // overrun is a cycle ending after trigger + budget. No slots, so none are skipped.
  CycleOutcome complete_triggered_cycle(std::int64_t trigger_ns, std::int64_t wake_ns,
                                        std::int64_t end_ns) noexcept;
  // Stop command to every known robot with `state` (shutdown, overrun stop).
  void command_stop_all(std::int64_t now_ns, transport::RobotState state) noexcept;

  // --- any thread ---
  // Hands a new configuration to the control thread (taken at the next cycle start), with a
  // fresh state of its planner for every slot, made here (allocates; throws std::bad_alloc).
  // False, with nothing made, if a previous offer is still pending. The caller keeps ownership
  // of `next` until take_retired() returns it.
  bool offer_config(const config::LoadedConfig* next);
  // The configuration the control thread let go of after a swap (nullptr if none); the caller
  // deletes it (off the real-time thread). The planner states that went with it are freed here.
  const config::LoadedConfig* take_retired() noexcept;
  [[nodiscard]] bool offer_pending() const noexcept;

  // Opens (an odd number of calls) or closes (even) the timing window: from the cycle that
  // ends after the call, lateness, compute time and reaction are also recorded into the
  // window's own histograms while it is open, so a benchmark compares the loop with a
  // reference over the same seconds. Wait-free; marks_taken() tells when the loop took it.
  void request_mark() noexcept { mark_requests_.fetch_add(1, std::memory_order_release); }
  [[nodiscard]] std::uint64_t marks_taken() const noexcept {
    return marks_taken_.load(std::memory_order_acquire);
  }
  // Cycles completed (the watchdog checks that it moves).
  [[nodiscard]] std::uint64_t progress() const noexcept { return stats_.get(&LoopStats::cycles); }
  [[nodiscard]] LoopStats stats() const noexcept { return stats_.snapshot(); }
  // Single consumer: the event logger thread.
  [[nodiscard]] realtime::SpscQueue<LoopEvent>& events() noexcept { return events_; }

  // --- control thread or tests (not thread-safe against a running loop) ---
  [[nodiscard]] const RobotContext& robot(std::size_t slot) const noexcept { return robots_[slot]; }
  [[nodiscard]] const TimingHistogram& compute_histogram() const noexcept { return compute_; }
  [[nodiscard]] const TimingHistogram& lateness_histogram() const noexcept { return lateness_; }
  [[nodiscard]] const TimingHistogram& slack_histogram() const noexcept { return slack_; }
  // Every robot: sonar receive -> command hand-off to the outbox, planned commands only.
  [[nodiscard]] const TimingHistogram& reaction_histogram() const noexcept { return reaction_; }
  [[nodiscard]] std::uint32_t consecutive_misses() const noexcept { return consecutive_misses_; }
  [[nodiscard]] const TimingWindow& window() const noexcept { return window_; }

 private:
  void run_periodic(const std::atomic<bool>& stop, MonotonicClock& clock) noexcept;
  void run_event(const std::atomic<bool>& stop, MonotonicClock& clock) noexcept;
  void cycle_robots(std::int64_t now_ns, bool every_robot) noexcept;
  void record_outcome(const CycleOutcome& o, std::int64_t end_ns) noexcept;
  void adopt_offered_config() noexcept;
  void take_in_inputs(std::size_t slot, RobotContext& r, std::int64_t now_ns) noexcept;
  void step_robot(std::size_t slot, RobotContext& r, std::int64_t now_ns) noexcept;
  void publish_command(std::size_t slot, RobotContext& r, const core::Command& command,
                       transport::RobotState state, bool safe_stop, std::int64_t now_ns) noexcept;
  void publish_status(std::size_t slot, RobotContext& r, std::int64_t now_ns) noexcept;
  // The planner_debug samples due this cycle (robots [0, n)), round robin from debug_cursor_.
  void publish_debug_due(std::size_t n, std::int64_t now_ns) noexcept;
  void publish_debug(std::size_t slot, RobotContext& r, std::int64_t now_ns) noexcept;
  // Hands the cycle of a recorded robot to the recorder: `call` is kCallStep or kCallStopped.
  void record_cycle(RobotContext& r, std::int64_t now_ns, std::uint8_t call, bool inputs_stale,
                    transport::RobotState state, bool safe_stop,
                    const core::Command& sent) noexcept;
  void adopt_slot(std::size_t slot, RobotContext& r, std::uint32_t state,
                  std::int64_t now_ns) noexcept;
  void forget_robot(std::size_t slot, RobotContext& r) noexcept;
  void evict_for_newcomers(std::int64_t now_ns) noexcept;
  [[nodiscard]] bool owns(std::size_t slot, const RobotContext& r) const noexcept;
  void invalid_sample(std::size_t slot, RobotContext& r, InputKind input, InputFault fault,
                      std::int64_t now_ns) noexcept;
  // Whether the newest sample of a stream (received at `receive_ns`) is to be taken in: not
  // looked at before, and its seq moves the stream on. Counts repeats and regressions, and
  // reports a regression.
  bool takes_in(std::size_t slot, SeqTrack& track, InputKind input, std::int64_t receive_ns,
                std::uint64_t seq, std::int64_t now_ns) noexcept;
  // Queues `e` for the logger, robot_id set from `slot` (none: slot >= max_robots).
  void emit(std::size_t slot, LoopEvent e) noexcept;

  // A configuration with its planner's state for every slot: they are adopted and retired
  // together.
  struct Offer {
    const config::LoadedConfig* config = nullptr;
    std::vector<std::unique_ptr<core::PlannerState>> states;  // one per slot
  };
  // Allocates: never on the control thread.
  [[nodiscard]] std::unique_ptr<Offer> make_offer(const config::LoadedConfig& config) const;
  // The planner and the slot's state of the active configuration.
  [[nodiscard]] const core::Planner& planner() const noexcept { return *active_->planner; }
  [[nodiscard]] core::PlannerState& planner_state(std::size_t slot) noexcept {
    return *active_offer_->states[slot];
  }

  const config::LoadedConfig* active_;  // active_offer_->config
  std::unique_ptr<Offer> active_offer_;
  std::atomic<Offer*> offered_{nullptr};  // owned; deleted by take_retired() or the destructor
  std::atomic<Offer*> retired_{nullptr};
  transport::Inbox& inbox_;           // sonar, pose, goal in; the robot directory
  transport::Outbox& outbox_;         // commands, statuses out
  std::vector<RobotContext> robots_;  // sized once: max_robots
  realtime::SpscQueue<LoopEvent> events_;

  TimingHistogram compute_;
  TimingHistogram lateness_;
  TimingHistogram slack_;  // only non-negative slack is recorded; overruns are counted
  TimingHistogram reaction_;
  TimingWindow window_;
  std::atomic<std::uint64_t> mark_requests_{0};
  std::atomic<std::uint64_t> marks_taken_{0};
  std::uint32_t consecutive_misses_ = 0;
  bool overrun_stop_ = false;
  // planner_debug: the sample is filled here (17 kB: not on the stack), the previous cycle's
  // timing goes with it, and the slot the next cycle's round starts from.
  std::unique_ptr<transport::DebugSample> debug_scratch_;
  std::int64_t last_lateness_ns_ = 0;
  std::int64_t last_compute_ns_ = 0;
  std::size_t debug_cursor_ = 0;

  realtime::Counters<LoopStats> stats_;
  std::uint64_t seen_refusals_ = 0;
  record::Recorder* recorder_ = nullptr;
  std::uint32_t config_generation_ = 0;
};

}  // namespace fuzzynav::server::control
