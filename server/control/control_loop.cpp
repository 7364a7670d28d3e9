#include "server/control/control_loop.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <ctime>

namespace fuzzynav::server::control {

using transport::RobotState;

namespace {

constexpr std::size_t kEventQueueDepth = 1024;
constexpr std::int64_t kNsPerS = 1'000'000'000;

timespec to_timespec(std::int64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}

bool finite_command(const core::Command& c) noexcept {
  return std::isfinite(c.linear_mps) && std::isfinite(c.angular_radps) && std::isfinite(c.steering);
}

double us(std::int64_t ns) noexcept {
  return static_cast<double>(ns) / 1e3;
}

transport::TimingSummary summary(const TimingHistogram& h) noexcept {
  return {us(h.percentile_ns(0.5)), us(h.percentile_ns(0.99)), us(h.max_ns())};
}

}  // namespace

std::string_view to_string(LoopEventKind k) noexcept {
  switch (k) {
    case LoopEventKind::kRobotAppeared:
      return "robot appeared";
    case LoopEventKind::kRobotExpired:
      return "robot expired";
    case LoopEventKind::kInputStale:
      return "input stale";
    case LoopEventKind::kInputFresh:
      return "input fresh again";
    case LoopEventKind::kInvalidSample:
      return "invalid sample";
    case LoopEventKind::kGoalSet:
      return "goal set";
    case LoopEventKind::kGoalReached:
      return "goal reached";
    case LoopEventKind::kOverrun:
      return "cycle overrun";
    case LoopEventKind::kSkippedSlots:
      return "slots skipped";
    case LoopEventKind::kOverrunStop:
      return "consecutive overruns: safe stop";
    case LoopEventKind::kOverrunRecovered:
      return "overruns cleared";
    case LoopEventKind::kOutboxFull:
      return "outbox full";
    case LoopEventKind::kConfigSwapped:
      return "configuration swapped";
    case LoopEventKind::kRobotTableFull:
      return "robot table full, no stale robot to evict: a new robot was refused";
    case LoopEventKind::kRobotEvicted:
      return "robot evicted (table full; least recently heard stale robot)";
    case LoopEventKind::kSeqRegressed:
      return "seq went backwards";
  }
  return "unknown";
}

std::string_view to_string(InputKind k) noexcept {
  switch (k) {
    case InputKind::kSonar:
      return "sonar";
    case InputKind::kPose:
      return "pose";
    case InputKind::kGoal:
      return "goal";
  }
  return "unknown";
}

std::int64_t SystemClock::now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void SystemClock::sleep_until_ns(std::int64_t deadline_ns) noexcept {
  const timespec ts = to_timespec(deadline_ns);
  // EINTR: a signal (SIGTERM, SIGHUP) woke us; the caller re-checks its flags and re-sleeps.
  (void)clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

bool SystemClock::wait_until_ns(realtime::Doorbell& bell, std::uint32_t seen,
                                std::int64_t deadline_ns) noexcept {
  return bell.wait(seen, deadline_ns);
}

ControlLoop::ControlLoop(const config::LoadedConfig& initial, transport::Inbox& inbox,
                         transport::Outbox& outbox)
    : active_(&initial),
      inbox_(inbox),
      outbox_(outbox),
      robots_(inbox.robots().capacity()),
      events_(kEventQueueDepth),
      debug_scratch_(std::make_unique<transport::DebugSample>()) {
  active_offer_ = make_offer(initial);
}

ControlLoop::~ControlLoop() {
  delete offered_.load(std::memory_order_acquire);
  delete retired_.load(std::memory_order_acquire);
}

std::unique_ptr<ControlLoop::Offer> ControlLoop::make_offer(
    const config::LoadedConfig& config) const {
  auto offer = std::make_unique<Offer>();
  offer->config = &config;
  offer->states.reserve(robots_.size());
  for (std::size_t slot = 0; slot < robots_.size(); ++slot) {
    offer->states.push_back(config.planner->make_state());
  }
  return offer;
}

bool ControlLoop::offer_config(const config::LoadedConfig* next) {
  if (offer_pending()) {
    return false;
  }
  std::unique_ptr<Offer> offer = make_offer(*next);
  Offer* expected = nullptr;
  if (!offered_.compare_exchange_strong(expected, offer.get(), std::memory_order_acq_rel)) {
    return false;  // another thread offered meanwhile: ours is freed here
  }
  (void)offer.release();  // the control thread's now
  return true;
}

const config::LoadedConfig* ControlLoop::take_retired() noexcept {
  const std::unique_ptr<Offer> retired(retired_.exchange(nullptr, std::memory_order_acq_rel));
  return retired != nullptr ? retired->config : nullptr;  // its planner states are freed here
}

bool ControlLoop::offer_pending() const noexcept {
  return offered_.load(std::memory_order_acquire) != nullptr;
}

void ControlLoop::emit(std::size_t slot, LoopEvent e) noexcept {
  if (slot < robots_.size()) {
    e.robot_id = robots_[slot].id;
  }
  if (!events_.push(e)) {
    stats_.add(&LoopStats::events_dropped);
  }
}

void ControlLoop::invalid_sample(std::size_t slot, RobotContext& r, InputKind input,
                                 InputFault fault, std::int64_t now_ns) noexcept {
  ++r.invalid_samples;
  stats_.add(&LoopStats::invalid_samples);
  r.last_error.assign(to_string(fault));
  emit(slot,
       {.kind = LoopEventKind::kInvalidSample, .stamp_ns = now_ns, .input = input, .fault = fault});
}

bool ControlLoop::takes_in(std::size_t slot, SeqTrack& track, InputKind input,
                           std::int64_t receive_ns, std::uint64_t seq,
                           std::int64_t now_ns) noexcept {
  if (receive_ns == track.seen_ns) {
    return false;  // looked at in an earlier cycle
  }
  track.seen_ns = receive_ns;
  if (track.seen && seq == track.last) {
    ++track.repeats;
    stats_.add(&LoopStats::seq_repeats);
    return false;
  }
  if (track.seen && seq < track.last) {
    stats_.add(&LoopStats::seq_regressions);
    emit(slot, {.kind = LoopEventKind::kSeqRegressed,
                .stamp_ns = now_ns,
                .input = input,
                .count = track.last,
                .seq = seq});
  }
  track.seen = true;
  track.last = seq;
  track.repeats = 0;
  return true;
}

void ControlLoop::adopt_offered_config() noexcept {
  Offer* next = offered_.load(std::memory_order_acquire);
  if (next == nullptr || retired_.load(std::memory_order_acquire) != nullptr) {
    return;  // nothing offered, or the previous retiree is not collected yet
  }
  // Planner state belongs to a planner: the new one starts from the fresh states it made.
  retired_.store(active_offer_.release(), std::memory_order_release);
  active_offer_.reset(next);
  active_ = next->config;
  offered_.store(nullptr, std::memory_order_release);
  stats_.add(&LoopStats::config_swaps);
  ++config_generation_;
  for (RobotContext& r : robots_) {
    r.pending_calls |= record::kCallFreshState;  // every slot's state is the offer's, fresh
  }
  emit(robots_.size(), {.kind = LoopEventKind::kConfigSwapped});
}

void ControlLoop::adopt_slot(std::size_t slot, RobotContext& r, std::uint32_t state,
                             std::int64_t now_ns) noexcept {
  const auto fresh = static_cast<std::uint8_t>(r.pending_calls & record::kCallFreshState);
  r = RobotContext{};
  planner().reset(planner_state(slot));
  r.slot_state = state;
  r.id = inbox_.robots().id(slot);  // stable: the slot is live and only we release it
  r.adopted_ns = now_ns;
  r.recorded = recorder_ != nullptr && recorder_->records(r.id.view());
  r.pending_calls = static_cast<std::uint8_t>(fresh | record::kCallReset);
}

bool ControlLoop::owns(std::size_t slot, const RobotContext& r) const noexcept {
  return r.slot_state != 0 && inbox_.robots().state(slot) == r.slot_state;
}

void ControlLoop::forget_robot(std::size_t slot, RobotContext& r) noexcept {
  inbox_.release_robot(slot);
  const auto fresh = static_cast<std::uint8_t>(r.pending_calls & record::kCallFreshState);
  r = RobotContext{};
  r.pending_calls = fresh;
}

void ControlLoop::evict_for_newcomers(std::int64_t now_ns) noexcept {
  const std::uint64_t refusals = inbox_.robots().refusals();
  if (refusals == seen_refusals_) {
    return;
  }
  // Bounded work per cycle; refusals that keep coming are served by the next cycles.
  constexpr std::uint64_t kMaxEvictionsPerCycle = 8;
  const std::uint64_t wanted = std::min(refusals - seen_refusals_, kMaxEvictionsPerCycle);
  seen_refusals_ = refusals;
  const config::DaemonConfig& cfg = active_->config;
  const std::int64_t stale_ns = std::max(cfg.inputs.sonar_stale_ns, cfg.inputs.pose_stale_ns);
  const std::size_t n = std::min(inbox_.robots().size(), robots_.size());
  for (std::uint64_t k = 0; k < wanted; ++k) {
    std::size_t oldest = n;
    std::int64_t oldest_heard_ns = 0;
    for (std::size_t slot = 0; slot < n; ++slot) {
      const RobotContext& r = robots_[slot];
      if (!owns(slot, r)) {
        continue;
      }
      const std::int64_t heard_ns = std::max(r.last_input_ns, r.adopted_ns);
      if (now_ns - heard_ns > stale_ns && (oldest == n || heard_ns < oldest_heard_ns)) {
        oldest = slot;
        oldest_heard_ns = heard_ns;
      }
    }
    if (oldest == n) {  // every robot is live: never evict one
      stats_.add(&LoopStats::robots_refused);
      emit(robots_.size(), {.kind = LoopEventKind::kRobotTableFull, .stamp_ns = now_ns});
      return;
    }
    RobotContext& r = robots_[oldest];
    emit(oldest, {.kind = LoopEventKind::kRobotEvicted,
                  .stamp_ns = now_ns,
                  .age_ns = now_ns - oldest_heard_ns});
    if (r.active) {
      publish_command(oldest, r, {}, RobotState::kStale, true, now_ns);
    }
    stats_.add(&LoopStats::robots_evicted);
    forget_robot(oldest, r);
  }
}

void ControlLoop::take_in_inputs(std::size_t slot, RobotContext& r, std::int64_t now_ns) noexcept {
  const config::InputConfig& limits = active_->config.inputs;
  bool fresh_input = false;
  // A sample whose id is not the slot owner's was written for the slot's previous robot just
  // before it was recycled: never taken in.
  // A sample repeating its stream's seq (a stuck or replayed sensor) is looked at once and not
  // taken in: it neither freshens the robot nor reaches the planner.
  if (const transport::SonarSample* s = inbox_.latest_sonar(slot);
      s != nullptr && s->robot_id == r.id &&
      takes_in(slot, r.sonar_track, InputKind::kSonar, s->receive_ns, s->seq, now_ns)) {
    r.sonar_rx_ns = s->receive_ns;
    fresh_input = true;
    std::size_t count = 0;
    const InputFault fault = validate_sonar(*s, limits.max_range_m, r.readings, count);
    r.sonar_valid = fault == InputFault::kNone;
    if (r.sonar_valid) {
      r.reading_count = count;
      r.sonar_seq = s->seq;
      r.sonar_stamp_ns = s->stamp_ns;
      r.have_sonar = true;
    } else {
      r.reading_count = 0;
      invalid_sample(slot, r, InputKind::kSonar, fault, now_ns);
    }
  }
  if (const transport::PoseSample* p = inbox_.latest_pose(slot);
      p != nullptr && p->robot_id == r.id &&
      takes_in(slot, r.pose_track, InputKind::kPose, p->receive_ns, p->seq, now_ns)) {
    r.pose_rx_ns = p->receive_ns;
    fresh_input = true;
    const InputFault fault = validate_pose(*p);
    r.pose_valid = fault == InputFault::kNone;
    if (r.pose_valid) {
      r.pose = p->pose;
      r.linear_mps = p->linear_mps;
      r.angular_radps = p->angular_radps;
      r.pose_seq = p->seq;
      r.pose_stamp_ns = p->stamp_ns;
      r.have_pose = true;
    } else {
      invalid_sample(slot, r, InputKind::kPose, fault, now_ns);
    }
  }
  if (const transport::GoalSample* g = inbox_.latest_goal(slot);
      g != nullptr && g->receive_ns != r.goal_rx_ns && g->robot_id == r.id) {
    r.goal_rx_ns = g->receive_ns;
    fresh_input = true;
    const InputFault fault = validate_goal(*g);
    if (fault == InputFault::kNone) {
      r.goal = g->goal;
      r.goal_seq = g->seq;
      r.goal_stamp_ns = g->stamp_ns;
      planner().new_goal(planner_state(slot), r.goal, now_ns);  // progress is measured per goal
      r.pending_calls |= record::kCallNewGoal;
      emit(slot, {.kind = LoopEventKind::kGoalSet, .stamp_ns = now_ns, .goal = g->goal});
    } else {
      invalid_sample(slot, r, InputKind::kGoal, fault, now_ns);
    }
  }
  if (fresh_input) {
    r.last_input_ns = now_ns;
  }
}

void ControlLoop::step_robot(std::size_t slot, RobotContext& r, std::int64_t now_ns) noexcept {
  const config::DaemonConfig& cfg = active_->config;
  take_in_inputs(slot, r, now_ns);
  if (!r.active) {
    // A robot appears with its first sample taken in. A slot claimed for samples that were
    // never usable (discarded on conversion, or another robot's) is freed after the timeout.
    if (r.last_input_ns < 0) {
      if (now_ns - r.adopted_ns > cfg.robots.expire_ns) {
        stats_.add(&LoopStats::robots_expired);
        forget_robot(slot, r);
      }
      return;
    }
    r.active = true;
    r.next_status_ns = now_ns;
    r.next_debug_ns = now_ns;
    emit(slot, {.kind = LoopEventKind::kRobotAppeared, .stamp_ns = now_ns});
  } else if (now_ns - r.last_input_ns > cfg.robots.expire_ns) {
    emit(slot, {.kind = LoopEventKind::kRobotExpired,
                .stamp_ns = now_ns,
                .age_ns = now_ns - r.last_input_ns});
    publish_command(slot, r, {}, RobotState::kStale, true, now_ns);
    stats_.add(&LoopStats::robots_expired);
    forget_robot(slot, r);
    return;
  }

  // Staleness by our own receive clock; the rising edge is an event.
  const bool sonar_stale = r.sonar_rx_ns < 0 || now_ns - r.sonar_rx_ns > cfg.inputs.sonar_stale_ns;
  const bool pose_stale = r.pose_rx_ns < 0 || now_ns - r.pose_rx_ns > cfg.inputs.pose_stale_ns;
  if ((sonar_stale && !r.sonar_stale && r.have_sonar) ||
      (pose_stale && !r.pose_stale && r.have_pose)) {
    ++r.stale_events;
    const SeqTrack& track = sonar_stale ? r.sonar_track : r.pose_track;
    emit(slot, {.kind = LoopEventKind::kInputStale,
                .stamp_ns = now_ns,
                .input = sonar_stale ? InputKind::kSonar : InputKind::kPose,
                .age_ns = now_ns - (sonar_stale ? r.sonar_rx_ns : r.pose_rx_ns),
                .count = track.repeats,
                .seq = track.last});
    if (track.repeats > 0) {
      r.last_error.assign(sonar_stale ? "sonar seq stuck: a repeated seq is not fresh input"
                                      : "pose seq stuck: a repeated seq is not fresh input");
    }
  } else if (!sonar_stale && !pose_stale && (r.sonar_stale || r.pose_stale) && r.have_sonar &&
             r.have_pose) {
    emit(slot, {.kind = LoopEventKind::kInputFresh, .stamp_ns = now_ns});
  }
  r.sonar_stale = sonar_stale;
  r.pose_stale = pose_stale;

  RobotState state = RobotState::kActive;
  if (overrun_stop_) {
    state = RobotState::kOverrunStop;
  } else if (!r.have_sonar || !r.have_pose) {
    state = (r.sonar_rx_ns >= 0 && !r.sonar_valid) || (r.pose_rx_ns >= 0 && !r.pose_valid)
                ? RobotState::kInvalidInput
                : RobotState::kWaiting;
  } else if (sonar_stale || pose_stale) {
    state = RobotState::kStale;
  } else if (!r.sonar_valid || !r.pose_valid) {
    state = RobotState::kInvalidInput;
  } else if (!r.goal.active) {
    state = RobotState::kNoGoal;
  }

  if (state != RobotState::kActive) {
    // A safe stop; the next planner step ramps up from rest.
    planner().stopped(planner_state(slot));
    r.last_output = core::PlannerOutput{};
    r.last_output.status = state == RobotState::kStale ? core::PlannerStatus::kStaleInput
                                                       : (state == RobotState::kInvalidInput
                                                              ? core::PlannerStatus::kInvalidInput
                                                              : core::PlannerStatus::kNoGoal);
    publish_command(slot, r, {}, state, true, now_ns);
    record_cycle(r, now_ns, record::kCallStopped, sonar_stale || pose_stale, state, true, {});
    return;
  }

  core::PlannerInput input;
  input.readings = std::span<const core::RangeReading>(r.readings.data(), r.reading_count);
  input.pose = r.pose;
  input.linear_mps = r.linear_mps;
  input.angular_radps = r.angular_radps;
  input.goal = r.goal;
  input.limits = cfg.planner.limits;
  const core::PlannerStatus previous = r.last_output.status;
  r.last_output = planner().step(input, planner_state(slot), now_ns);
  core::Command command = r.last_output.command;
  bool safe_stop = false;
  if (!finite_command(command)) {  // defence in depth: the planner promises finite output
    command = {};
    safe_stop = true;
    r.last_error.assign("planner returned a non-finite command");
  }
  if (r.last_output.status == core::PlannerStatus::kGoalReached) {
    state = RobotState::kGoalReached;
    if (previous != core::PlannerStatus::kGoalReached) {
      emit(slot, {.kind = LoopEventKind::kGoalReached, .stamp_ns = now_ns});
    }
  }
  publish_command(slot, r, command, state, safe_stop, now_ns);
  record_cycle(r, now_ns, record::kCallStep, false, state, safe_stop, command);
}

// A recorded frame holds every robot id whole.
static_assert(record::kMaxRecordedIdLength >= realtime::kMaxRobotIdLength);

void ControlLoop::record_cycle(RobotContext& r, std::int64_t now_ns, std::uint8_t call,
                               bool inputs_stale, RobotState state, bool safe_stop,
                               const core::Command& sent) noexcept {
  if (recorder_ == nullptr || !r.recorded) {
    return;
  }
  r.pending_calls |= call;
  record::CycleHead h;
  h.now_ns = now_ns;
  h.config_generation = config_generation_;
  h.dropped_before = r.dropped_since_frame;
  h.planner_calls = r.pending_calls;
  h.robot_state = static_cast<std::uint8_t>(state);
  h.safe_stop = safe_stop;
  h.inputs_stale = inputs_stale;
  h.set_robot_id(r.id.view());
  h.pose = r.pose;
  h.linear_mps = r.linear_mps;
  h.angular_radps = r.angular_radps;
  h.goal = r.goal;
  h.limits = active_->config.planner.limits;
  h.sent = sent;
  // The output goes from the robot's context straight into the ring.
  if (record::push_cycle(recorder_->ring(), h, r.last_output,
                         std::span<const core::RangeReading>(r.readings.data(), r.reading_count))) {
    r.pending_calls = 0;
    r.dropped_since_frame = 0;
  } else {
    // The calls that set up the state (fresh, reset, new goal) go with the next frame.
    r.pending_calls &= static_cast<std::uint8_t>(~(record::kCallStopped | record::kCallStep));
    ++r.dropped_since_frame;
    ++r.records_dropped;
    stats_.add(&LoopStats::records_dropped);
  }
}

void ControlLoop::publish_command(std::size_t slot, RobotContext& r, const core::Command& command,
                                  RobotState state, bool safe_stop, std::int64_t now_ns) noexcept {
  transport::CommandSample c;
  c.robot_id = r.id;
  c.seq = ++r.command_seq;
  c.stamp_ns = now_ns;
  c.command = command;
  c.sonar_seq = r.sonar_seq;
  c.sonar_stamp_ns = r.sonar_stamp_ns;
  c.pose_seq = r.pose_seq;
  c.pose_stamp_ns = r.pose_stamp_ns;
  c.planner_status = r.last_output.status;
  c.state = state;
  c.safe_stop = safe_stop;
  r.state = state;
  if (outbox_.publish(c)) {
    ++r.commands;
    if (state == RobotState::kActive || state == RobotState::kGoalReached) {
      r.latency.record(now_ns - r.sonar_rx_ns);
      reaction_.record(now_ns - r.sonar_rx_ns);
      if (window_.open) {
        window_.reaction.record(now_ns - r.sonar_rx_ns);
      }
    }
  } else {
    emit(slot, {.kind = LoopEventKind::kOutboxFull, .stamp_ns = now_ns});
  }
}

void ControlLoop::publish_status(std::size_t /*slot*/, RobotContext& r,
                                 std::int64_t now_ns) noexcept {
  const transport::EventCounters tc = inbox_.counters().snapshot();
  transport::StatusSample s;
  s.robot_id = r.id;
  s.seq = ++r.status_seq;
  s.stamp_ns = now_ns;
  s.state.assign(transport::to_string(r.state));
  s.planner_status.assign(core::to_string(r.last_output.status));
  s.planner_mode.assign(core::to_string(r.last_output.diag.mode));
  s.goal_active = r.goal.active;
  s.goal_distance_m =
      r.goal.active ? std::hypot(r.goal.x_m - r.pose.x_m, r.goal.y_m - r.pose.y_m) : 0.0;
  s.sonar_stale = r.sonar_stale;
  s.pose_stale = r.pose_stale;
  s.cycles = stats_.get(&LoopStats::cycles);
  s.overruns = stats_.get(&LoopStats::overruns);
  s.skipped_slots = stats_.get(&LoopStats::skipped_slots);
  s.invalid_samples = r.invalid_samples;
  s.stale_events = r.stale_events;
  s.deadline_missed = tc.deadline_missed[transport::index(transport::Topic::kSonar)] +
                      tc.deadline_missed[transport::index(transport::Topic::kPose)];
  s.liveliness_lost = tc.liveliness_lost + tc.liveliness_changed;
  s.commands = r.commands;
  s.records_dropped = r.records_dropped;
  s.compute = summary(compute_);
  s.lateness = summary(lateness_);
  s.latency = summary(r.latency);
  s.last_error = r.last_error;
  const transport::TransportOptions& t = active_->config.transport;
  s.service_name.assign(t.participant_name);
  s.ownership_strength = t.ownership_strength;
  s.goal_seq = r.goal_seq;
  s.goal_stamp_ns = r.goal_stamp_ns;
  s.goal_x_m = r.goal.x_m;
  s.goal_y_m = r.goal.y_m;
  (void)outbox_.publish(s);
}

void ControlLoop::publish_debug_due(std::size_t n, std::int64_t now_ns) noexcept {
  const config::DaemonConfig& cfg = active_->config;
  // The ROS 2 profile has no planner_debug topic: nothing is copied for it.
  if (cfg.loop.debug_period_ns <= 0 || n == 0 ||
      cfg.transport.profile != transport::Profile::kFuzzynav) {
    return;
  }
  std::uint32_t budget = cfg.loop.debug_per_cycle;
  const std::size_t start = debug_cursor_;
  for (std::size_t k = 0; k < n && budget > 0; ++k) {
    const std::size_t slot = (start + k) % n;
    RobotContext& r = robots_[slot];
    if (r.slot_state == 0 || !r.active || now_ns < r.next_debug_ns) {
      continue;
    }
    publish_debug(slot, r, now_ns);
    r.next_debug_ns = now_ns + cfg.loop.debug_period_ns;
    --budget;
    debug_cursor_ = slot + 1;  // the next cycle starts after the last one served
  }
}

void ControlLoop::publish_debug(std::size_t slot, RobotContext& r, std::int64_t now_ns) noexcept {
  transport::DebugSample& d = *debug_scratch_;
  const core::Diagnostics& diag = r.last_output.diag;
  d.robot_id = r.id;
  d.seq = ++r.debug_seq;
  d.stamp_ns = now_ns;
  d.cycle = stats_.get(&LoopStats::cycles);
  d.pose = r.pose;
  d.goal = r.goal;
  d.command = r.last_output.command;
  d.planner_status = r.last_output.status;
  d.planner_mode = diag.mode;
  d.state = r.state;
  d.goal_distance_m = diag.goal_distance_m;
  d.max_danger = diag.max_danger;
  d.goal_danger = diag.goal_danger;
  d.goal_attention = diag.goal_attention;
  d.has_subgoal = diag.has_subgoal;
  d.subgoal_x_m = diag.subgoal_x_m;
  d.subgoal_y_m = diag.subgoal_y_m;
  d.searches = diag.searches;
  d.trap_events = diag.trap_events;
  d.memory_points = diag.memory_points;
  d.lateness_us = static_cast<double>(last_lateness_ns_) / 1e3;
  d.compute_us = static_cast<double>(last_compute_ns_) / 1e3;
  // The readings the planner last stepped on, with what it made of each (0 where it judged
  // none: the output of a safe stop carries no diagnostics).
  const std::size_t points = std::min(r.reading_count, d.points.size());
  const std::size_t judged = std::min(diag.point_count, points);
  for (std::size_t i = 0; i < points; ++i) {
    const core::RangeReading& in = r.readings[i];
    transport::DebugPoint& p = d.points[i];
    p.bearing_rad = static_cast<float>(in.bearing_rad);
    p.range_m = static_cast<float>(in.range_m);
    p.mount_x_m = static_cast<float>(in.mount_x_m);
    p.mount_y_m = static_cast<float>(in.mount_y_m);
    p.max_range_m = static_cast<float>(in.max_range_m);
    p.cone_width_rad = static_cast<float>(in.cone_width_rad);
    p.valid = in.valid;
    p.danger = i < judged ? diag.point_danger[i] : 0.0F;
    p.steering = i < judged ? diag.point_steering[i] : 0.0F;
  }
  d.point_count = static_cast<std::uint32_t>(points);
  d.memory_count = static_cast<std::uint32_t>(
      planner().occupied_cells(planner_state(slot), d.memory, d.memory_resolution_m));
  (void)outbox_.publish(d);
}

void ControlLoop::cycle(std::int64_t now_ns) noexcept {
  cycle_robots(now_ns, true);
}

void ControlLoop::cycle_triggered(std::int64_t now_ns) noexcept {
  cycle_robots(now_ns, false);
}

void ControlLoop::cycle_robots(std::int64_t now_ns, bool every_robot) noexcept {
  adopt_offered_config();
  evict_for_newcomers(now_ns);
  const realtime::RobotDirectory& directory = inbox_.robots();
  const std::size_t n = std::min(directory.size(), robots_.size());
  const std::int64_t period_ns = active_->config.loop.period_ns;
  realtime::Doorbell& bell = inbox_.sonar_doorbell();
  std::uint64_t marks = 0;
  std::uint64_t active = 0;
  for (std::size_t slot = 0; slot < n; ++slot) {
    RobotContext& r = robots_[slot];
    if (!every_robot) {
      // Marks of slots claimed after `n` was read may be taken here and lost: such a robot
      // has never been stepped (last_step_ns < 0), so it is due in the next cycle anyway.
      if (slot % 64 == 0) {
        marks = bell.take(slot / 64);
      }
    }
    const std::uint32_t state = directory.state(slot);
    if (!realtime::RobotDirectory::is_live(state)) {
      continue;  // free: its context was reset when we released it
    }
    if (state != r.slot_state) {
      adopt_slot(slot, r, state, now_ns);  // a new robot in this slot
    }
    if (!every_robot) {
      const bool marked = ((marks >> (slot % 64)) & 1U) != 0;
      if (!marked && r.last_step_ns >= 0 && now_ns - r.last_step_ns < period_ns) {
        active += r.active ? 1 : 0;
        continue;
      }
    }
    r.last_step_ns = now_ns;
    step_robot(slot, r, now_ns);
    if (r.active) {
      ++active;
      if (now_ns >= r.next_status_ns) {
        publish_status(slot, r, now_ns);
        r.next_status_ns = now_ns + active_->config.loop.status_period_ns;
      }
    }
  }
  publish_debug_due(n, now_ns);
  stats_.set(&LoopStats::active_robots, active);
}

void ControlLoop::command_stop_all(std::int64_t now_ns, RobotState state) noexcept {
  const std::size_t n = inbox_.robots().size();
  for (std::size_t slot = 0; slot < n && slot < robots_.size(); ++slot) {
    RobotContext& r = robots_[slot];
    if (owns(slot, r) && r.last_input_ns >= 0) {
      planner().stopped(planner_state(slot));
      publish_command(slot, r, {}, state, true, now_ns);
    }
  }
}

CycleOutcome ControlLoop::complete_cycle(CycleClock& schedule, std::int64_t wake_ns,
                                         std::int64_t end_ns) noexcept {
  const CycleOutcome o = schedule.complete(wake_ns, end_ns);
  record_outcome(o, end_ns);
  return o;
}

CycleOutcome ControlLoop::complete_triggered_cycle(std::int64_t trigger_ns, std::int64_t wake_ns,
                                                   std::int64_t end_ns) noexcept {
  CycleOutcome o;
  o.lateness_ns = wake_ns > trigger_ns ? wake_ns - trigger_ns : 0;
  o.compute_ns = end_ns - wake_ns;
  o.slack_ns = trigger_ns + active_->config.loop.budget_ns - end_ns;
  o.overrun = o.slack_ns < 0;
  o.next_slot_ns = wake_ns + active_->config.loop.period_ns;
  record_outcome(o, end_ns);
  return o;
}

void ControlLoop::record_outcome(const CycleOutcome& o, std::int64_t end_ns) noexcept {
  if (const std::uint64_t wanted = mark_requests_.load(std::memory_order_acquire);
      wanted != marks_taken_.load(std::memory_order_relaxed)) {
    const bool open = wanted % 2 == 1;
    if (open && !window_.open) {
      window_ = TimingWindow{};  // a fresh window; fixed-size, no allocation
    }
    window_.open = open;
    marks_taken_.store(wanted, std::memory_order_release);
  }
  if (window_.open) {
    ++window_.cycles;
    window_.overruns += o.overrun ? 1 : 0;
    window_.lateness.record(o.lateness_ns);
    window_.compute.record(o.compute_ns);
  }
  lateness_.record(o.lateness_ns);
  compute_.record(o.compute_ns);
  last_lateness_ns_ = o.lateness_ns;
  last_compute_ns_ = o.compute_ns;
  if (o.slack_ns >= 0) {
    slack_.record(o.slack_ns);
  }
  if (o.overrun) {
    stats_.add(&LoopStats::overruns);
    ++consecutive_misses_;
    emit(robots_.size(), {.kind = LoopEventKind::kOverrun,
                          .stamp_ns = end_ns,
                          .compute_ns = o.compute_ns,
                          .lateness_ns = o.lateness_ns});
    if (consecutive_misses_ >= active_->config.loop.max_consecutive_misses && !overrun_stop_) {
      overrun_stop_ = true;
      stats_.add(&LoopStats::overrun_stops);
      emit(robots_.size(),
           {.kind = LoopEventKind::kOverrunStop, .stamp_ns = end_ns, .count = consecutive_misses_});
      command_stop_all(end_ns, RobotState::kOverrunStop);
    }
  } else {
    if (overrun_stop_) {
      emit(robots_.size(), {.kind = LoopEventKind::kOverrunRecovered, .stamp_ns = end_ns});
    }
    consecutive_misses_ = 0;
    overrun_stop_ = false;
  }
  if (o.skipped_slots > 0) {
    stats_.add(&LoopStats::skipped_slots, o.skipped_slots);
    emit(robots_.size(),
         {.kind = LoopEventKind::kSkippedSlots, .stamp_ns = end_ns, .count = o.skipped_slots});
  }
  stats_.add(&LoopStats::cycles);
}

void ControlLoop::run(const std::atomic<bool>& stop, MonotonicClock& clock) noexcept {
  if (active_->config.loop.trigger == config::LoopTrigger::kEvent) {
    run_event(stop, clock);
  } else {
    run_periodic(stop, clock);
  }
  const std::int64_t now_ns = clock.now_ns();
  command_stop_all(now_ns, RobotState::kShutdown);
  // A last status per robot says so (ROS 2 profile: level STALE on /diagnostics).
  const std::size_t n = inbox_.robots().size();
  for (std::size_t slot = 0; slot < n && slot < robots_.size(); ++slot) {
    RobotContext& r = robots_[slot];
    if (owns(slot, r) && r.last_input_ns >= 0) {
      r.state = RobotState::kShutdown;
      publish_status(slot, r, now_ns);
    }
  }
}

void ControlLoop::run_periodic(const std::atomic<bool>& stop, MonotonicClock& clock) noexcept {
  const std::int64_t start_ns = clock.now_ns();
  CycleClock schedule(start_ns, active_->config.loop.period_ns, active_->config.loop.budget_ns);
  while (!stop.load(std::memory_order_acquire)) {
    clock.sleep_until_ns(schedule.next_slot_ns());
    const std::int64_t wake_ns = clock.now_ns();
    if (wake_ns < schedule.next_slot_ns()) {
      continue;  // woken early by a signal: check the stop flag and sleep again
    }
    cycle(wake_ns);
    complete_cycle(schedule, wake_ns, clock.now_ns());
  }
}

void ControlLoop::run_event(const std::atomic<bool>& stop, MonotonicClock& clock) noexcept {
  const std::int64_t start_ns = clock.now_ns();
  realtime::Doorbell& bell = inbox_.sonar_doorbell();
  std::uint32_t served = bell.rings();
  std::int64_t deadline_ns = start_ns;  // the first cycle runs at once, as in periodic mode
  while (!stop.load(std::memory_order_acquire)) {
    const bool rung = bell.rings() != served || clock.wait_until_ns(bell, served, deadline_ns);
    const std::int64_t wake_ns = clock.now_ns();
    if (!rung && wake_ns < deadline_ns) {
      continue;
    }
    // Read before the marks are taken: every ring counted here has its mark set already.
    served = bell.rings();
    std::int64_t trigger_ns = deadline_ns;
    if (rung) {
      const std::int64_t ring_ns = bell.last_ring_ns();
      trigger_ns = ring_ns < wake_ns ? ring_ns : wake_ns;
      stats_.add(&LoopStats::event_cycles);
    }
    cycle_triggered(wake_ns);
    complete_triggered_cycle(trigger_ns, wake_ns, clock.now_ns());
    deadline_ns = wake_ns + active_->config.loop.period_ns;
  }
}

}  // namespace fuzzynav::server::control
