// The control loop on a fake clock, through the real inbox and outbox (no DDS): appearance,
// staleness, validation, expiry, overruns and safe stops, configuration swaps.
#include "server/control/control_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tests/server/control_test_support.hpp"
#include "tests/server/service_ports.hpp"

namespace fuzzynav::server::control {
namespace {

using server::testing::goal_sample;
using server::testing::pose_sample;
using server::testing::ServicePorts;
using server::testing::shipped_config;
using server::testing::sonar_ring;
using transport::RobotState;

constexpr std::int64_t kMs = 1'000'000;

// Counts steps and forwards to a real planner: proves what does (not) reach the math.
class CountingPlanner final : public core::Planner {
 public:
  explicit CountingPlanner(std::unique_ptr<const core::Planner> inner) : inner_(std::move(inner)) {}
  // The inner planner's states, and its hooks.
  std::unique_ptr<core::PlannerState> make_state() const override { return inner_->make_state(); }
  void new_goal(core::PlannerState& state, const core::Goal& goal,
                std::int64_t now_ns) const noexcept override {
    ++goals;
    inner_->new_goal(state, goal, now_ns);
  }
  void stopped(core::PlannerState& state) const noexcept override {
    ++stops;
    inner_->stopped(state);
  }
  void reset(core::PlannerState& state) const noexcept override {
    ++resets;
    inner_->reset(state);
  }
  core::PlannerOutput step(const core::PlannerInput& input, core::PlannerState& state,
                           std::int64_t now_ns) const noexcept override {
    ++steps;
    for (const auto& r : input.readings) {
      if (!std::isfinite(r.range_m) || r.range_m < 0.0) {
        ++bad_readings_seen;
      }
    }
    return inner_->step(input, state, now_ns);
  }
  std::string_view name() const noexcept override { return "counting"; }
  mutable int steps = 0;
  mutable int bad_readings_seen = 0;
  mutable int goals = 0;
  mutable int stops = 0;
  mutable int resets = 0;

 private:
  std::unique_ptr<const core::Planner> inner_;
};

// Stops every robot; its states record the thread that frees them.
class TracingPlanner final : public core::Planner {
 public:
  struct State final : core::PlannerState {
    explicit State(const TracingPlanner& maker) : core::PlannerState(maker), planner(maker) {}
    ~State() override {
      const std::lock_guard lock(planner.mutex);
      planner.freed_on.push_back(std::this_thread::get_id());
    }
    const TracingPlanner& planner;
  };
  std::unique_ptr<core::PlannerState> make_state() const override {
    const std::lock_guard lock(mutex);
    made_on.push_back(std::this_thread::get_id());
    return std::make_unique<State>(*this);
  }
  core::PlannerOutput step(const core::PlannerInput& /*input*/, core::PlannerState& /*state*/,
                           std::int64_t /*now_ns*/) const noexcept override {
    return {};
  }
  void new_goal(core::PlannerState& /*state*/, const core::Goal& /*goal*/,
                std::int64_t /*now_ns*/) const noexcept override {}
  void stopped(core::PlannerState& /*state*/) const noexcept override {}
  void reset(core::PlannerState& /*state*/) const noexcept override {}
  std::string_view name() const noexcept override { return "tracing"; }
  mutable std::mutex mutex;
  mutable std::vector<std::thread::id> made_on;
  mutable std::vector<std::thread::id> freed_on;
};

struct Fixture {
  Fixture() : loaded(shipped_config(core::PlannerKind::kApf)), ports(4) {
    auto counting = std::make_unique<CountingPlanner>(std::move(loaded.planner));
    planner = counting.get();
    loaded.planner = std::move(counting);
    loop = std::make_unique<ControlLoop>(loaded, ports.inbox, ports.outbox);
  }
  // Robot "r1" sends fresh sonar + pose at time t (and a goal once).
  void feed(std::int64_t t, std::uint64_t seq, double range_m = 2.0) {
    ports.send(sonar_ring("r1", seq, range_m), t);
    ports.send(pose_sample("r1", seq, 0.0, 0.0), t);
  }
  // feed() for seq first..last, one period apart from t, each followed by a cycle 1 ms later;
  // returns the next period's start.
  std::int64_t drive(std::int64_t t, std::uint64_t first, std::uint64_t last) {
    for (std::uint64_t seq = first; seq <= last; ++seq, t += loaded.config.loop.period_ns) {
      feed(t, seq);
      loop->cycle(t + 1 * kMs);
    }
    return t;
  }
  const transport::CommandSample& command() {
    ports.drain();
    return ports.writer.last_command[0];
  }
  config::LoadedConfig loaded;
  ServicePorts ports;
  CountingPlanner* planner = nullptr;
  std::unique_ptr<ControlLoop> loop;
};

TEST(ControlLoop, RobotAppearsWithFirstSampleAndIsPlannedWithAGoal) {
  Fixture f;
  f.loop->cycle(0);
  EXPECT_EQ(f.loop->stats().active_robots, 0U);
  f.feed(10 * kMs, 1);
  f.loop->cycle(20 * kMs);
  EXPECT_TRUE(f.loop->robot(0).active);
  EXPECT_EQ(f.command().state, RobotState::kNoGoal);  // no goal yet: safe stop
  EXPECT_TRUE(f.command().safe_stop);
  EXPECT_EQ(f.planner->steps, 0);
  EXPECT_EQ(f.planner->resets, 1);  // the slot's state, for the robot that took it
  EXPECT_EQ(f.planner->stops, 1);   // the safe stop: the first step will ramp up from rest
  EXPECT_EQ(f.planner->goals, 0);

  f.ports.send(goal_sample("r1", 5.0, 0.0), 30 * kMs);
  f.feed(40 * kMs, 2);
  f.loop->cycle(50 * kMs);
  const transport::CommandSample& c = f.command();
  EXPECT_EQ(c.state, RobotState::kActive);
  EXPECT_FALSE(c.safe_stop);
  EXPECT_EQ(c.sonar_seq, 2U);  // echoes the inputs it came from
  EXPECT_EQ(c.pose_seq, 2U);
  EXPECT_EQ(c.sonar_stamp_ns, 2000);
  EXPECT_GT(c.command.linear_mps, 0.0);  // goal straight ahead, free space
  EXPECT_EQ(f.planner->steps, 1);
  EXPECT_EQ(f.planner->goals, 1);
  EXPECT_EQ(f.ports.writer.status_count[0], 1U);  // the first status goes out when it appears
}

TEST(ControlLoop, StaleSonarStopsTheRobotWithinTheTimeoutAndFlagsIt) {
  Fixture f;
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);
  const std::int64_t period = f.loaded.config.loop.period_ns;
  const std::int64_t stale = f.loaded.config.inputs.sonar_stale_ns;
  std::int64_t t = f.drive(0, 1, 10);
  EXPECT_EQ(f.command().state, RobotState::kActive);
  const std::int64_t last_sonar = t - period;
  // Pose keeps coming, sonar does not.
  std::int64_t stopped_at = -1;
  for (std::uint64_t seq = 11; seq < 40; ++seq, t += period) {
    f.ports.send(pose_sample("r1", seq, 0.0, 0.0), t);
    f.loop->cycle(t + 1 * kMs);
    if (f.command().state == RobotState::kStale && stopped_at < 0) {
      stopped_at = t + 1 * kMs;
    }
  }
  ASSERT_GE(stopped_at, 0);
  EXPECT_LE(stopped_at - last_sonar, stale + 2 * period);
  EXPECT_TRUE(f.command().safe_stop);
  EXPECT_EQ(f.command().command.linear_mps, 0.0);
  EXPECT_TRUE(f.loop->robot(0).sonar_stale);
  EXPECT_FALSE(f.loop->robot(0).pose_stale);
  EXPECT_EQ(f.loop->robot(0).stale_events, 1U);
  EXPECT_TRUE(f.ports.writer.last_status[0].sonar_stale);
  EXPECT_EQ(f.ports.writer.last_status[0].state.view(), "stale");
}

TEST(ControlLoop, ASonarRepeatingItsSeqIsNotFreshInputAndGoesStale) {
  Fixture f;
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);
  const std::int64_t period = f.loaded.config.loop.period_ns;
  const std::int64_t stale = f.loaded.config.inputs.sonar_stale_ns;
  std::int64_t t = f.drive(0, 1, 10);
  ASSERT_EQ(f.command().state, RobotState::kActive);
  const int steps = f.planner->steps;
  const std::int64_t last_new_sonar = t - period;
  // A stuck sensor: new samples on the wire every period, all with seq 10 (and other ranges,
  // so a repeat is recognised by its seq alone); the pose keeps moving on.
  std::int64_t stopped_at = -1;
  for (std::uint64_t seq = 11; seq < 40; ++seq, t += period) {
    f.ports.send(sonar_ring("r1", 10, 1.0 + 0.01 * static_cast<double>(seq)), t);
    f.ports.send(pose_sample("r1", seq, 0.0, 0.0), t);
    f.loop->cycle(t + 1 * kMs);
    if (f.command().state == RobotState::kStale && stopped_at < 0) {
      stopped_at = t + 1 * kMs;
    }
  }
  ASSERT_GE(stopped_at, 0) << "a repeated seq kept the robot fresh";
  EXPECT_LE(stopped_at - last_new_sonar, stale + 2 * period);
  EXPECT_GE(stopped_at - last_new_sonar, stale);
  EXPECT_TRUE(f.command().safe_stop);
  // Repeats reached the planner for at most the cycles before the stale verdict, with the
  // last scan taken in (seq 10), never with a repeat's ranges.
  EXPECT_LE(f.planner->steps - steps, static_cast<int>(stale / period) + 2);
  EXPECT_EQ(f.command().sonar_seq, 10U);
  EXPECT_EQ(f.loop->stats().seq_repeats, 29U);
  EXPECT_EQ(f.loop->stats().seq_regressions, 0U);
  EXPECT_EQ(f.ports.writer.last_status[0].state.view(), "stale");
  f.loop->cycle(t + 2 * kMs);  // a status with the verdict's text
  f.ports.drain();
  EXPECT_NE(f.ports.writer.last_status[0].last_error.view().find("sonar seq stuck"),
            std::string_view::npos)
      << f.ports.writer.last_status[0].last_error.view();

  // The sensor moves on again: fresh at once.
  f.feed(t, 40);
  f.loop->cycle(t + 1 * kMs);
  EXPECT_EQ(f.command().state, RobotState::kActive);
}

TEST(ControlLoop, ASeqGoingBackwardsIsCountedAndTakenAsASensorRestart) {
  Fixture f;
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);
  const std::int64_t period = f.loaded.config.loop.period_ns;
  std::int64_t t = f.drive(0, 100, 105);
  ASSERT_EQ(f.command().sonar_seq, 105U);
  // The robot's driver restarts: both streams begin again at 1.
  for (std::uint64_t seq = 1; seq <= 3; ++seq, t += period) {
    f.feed(t, seq);
    f.loop->cycle(t + 1 * kMs);
    EXPECT_EQ(f.command().state, RobotState::kActive) << "seq " << seq;
    EXPECT_EQ(f.command().sonar_seq, seq);
  }
  EXPECT_EQ(f.loop->stats().seq_regressions, 2U);  // sonar and pose, once each
  EXPECT_EQ(f.loop->stats().seq_repeats, 0U);
  // Reported as an event naming the seqs.
  LoopEvent e;
  bool found = false;
  while (f.loop->events().pop(e)) {
    if (e.kind == LoopEventKind::kSeqRegressed && e.input == InputKind::kSonar) {
      found = true;
      EXPECT_EQ(e.count, 105U);
      EXPECT_EQ(e.seq, 1U);
    }
  }
  EXPECT_TRUE(found);
}

TEST(ControlLoop, InvalidSamplesAreCountedAndNeverReachThePlanner) {
  Fixture f;
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);
  f.feed(0, 1);
  f.loop->cycle(1 * kMs);
  ASSERT_EQ(f.planner->steps, 1);

  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double kInf = std::numeric_limits<double>::infinity();
  std::int64_t t = 10 * kMs;
  std::uint64_t seq = 2;
  struct Case {
    const char* what;
    double range_m;
    std::uint32_t count;
  };
  for (const Case& c :
       {Case{"nan", kNan, 16}, Case{"inf", kInf, 16}, Case{"negative", -1.0, 16},
        Case{"beyond bound", 1e6, 16}, Case{"oversized", 2.0, 300}, Case{"empty", 2.0, 0}}) {
    transport::SonarSample s = sonar_ring("r1", seq, 2.0);
    s.readings[3].range_m = c.range_m;
    s.received_count = c.count;
    s.reading_count = c.count > 256 ? 256 : c.count;
    f.ports.send(s, t);
    f.ports.send(pose_sample("r1", seq, 0.0, 0.0), t);
    f.loop->cycle(t + 1 * kMs);
    EXPECT_EQ(f.command().state, RobotState::kInvalidInput) << c.what;
    EXPECT_TRUE(f.command().safe_stop) << c.what;
    EXPECT_EQ(f.command().command.linear_mps, 0.0) << c.what;
    t += 10 * kMs;
    ++seq;
  }
  transport::PoseSample bad_pose = pose_sample("r1", seq, kNan, 0.0);
  f.ports.send(sonar_ring("r1", seq, 2.0), t);
  f.ports.send(bad_pose, t);
  f.loop->cycle(t + 1 * kMs);
  EXPECT_EQ(f.command().state, RobotState::kInvalidInput);

  EXPECT_EQ(f.loop->robot(0).invalid_samples, 7U);
  EXPECT_EQ(f.loop->stats().invalid_samples, 7U);
  EXPECT_EQ(f.planner->steps, 1);  // nothing invalid was planned on
  EXPECT_EQ(f.planner->bad_readings_seen, 0);

  // A valid sample again: back to planning.
  t += 10 * kMs;
  f.feed(t, ++seq);
  f.loop->cycle(t + 1 * kMs);
  EXPECT_EQ(f.command().state, RobotState::kActive);
  EXPECT_EQ(f.planner->steps, 2);
}

TEST(ControlLoop, RobotExpiresAndComesBackWithFreshState) {
  Fixture f;
  f.feed(0, 1);
  f.loop->cycle(1 * kMs);
  ASSERT_TRUE(f.loop->robot(0).active);
  const std::int64_t expire = f.loaded.config.robots.expire_ns;
  f.loop->cycle(expire + 2 * kMs);
  EXPECT_FALSE(f.loop->robot(0).active);
  EXPECT_EQ(f.loop->stats().active_robots, 0U);
  f.loop->cycle(expire + 3 * kMs);  // old samples do not bring it back
  EXPECT_FALSE(f.loop->robot(0).active);
  f.feed(expire + 4 * kMs, 2);
  f.loop->cycle(expire + 5 * kMs);
  EXPECT_TRUE(f.loop->robot(0).active);
}

TEST(ControlLoop, ManyRobotsEachWithTheirOwnState) {
  Fixture f;
  for (const char* id : {"a", "b", "c"}) {
    f.ports.send(sonar_ring(id, 1, 2.0), 0);
    f.ports.send(pose_sample(id, 1, 0.0, 0.0), 0);
  }
  f.ports.send(goal_sample("b", 3.0, 0.0), 0);
  f.loop->cycle(1 * kMs);
  f.ports.drain();
  EXPECT_EQ(f.loop->stats().active_robots, 3U);
  EXPECT_EQ(f.ports.writer.last_command[0].state, RobotState::kNoGoal);
  EXPECT_EQ(f.ports.writer.last_command[1].state, RobotState::kActive);
  EXPECT_EQ(f.ports.writer.last_command[2].state, RobotState::kNoGoal);
  EXPECT_EQ(f.ports.writer.last_command[1].robot_id.view(), "b");
}

TEST(ControlLoop, KConsecutiveOverrunsCommandASafeStopAndSkipSlots) {
  Fixture f;
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);
  const std::int64_t period = f.loaded.config.loop.period_ns;
  const std::int64_t budget = f.loaded.config.loop.budget_ns;
  const std::uint32_t k = f.loaded.config.loop.max_consecutive_misses;
  CycleClock schedule(0, period, budget);
  std::uint64_t seq = 1;
  auto run_slot = [&](std::int64_t compute_ns) {
    const std::int64_t wake = schedule.next_slot_ns() + 100'000;
    f.feed(wake - 1000, seq++);
    f.loop->cycle(wake);
    return f.loop->complete_cycle(schedule, wake, wake + compute_ns);
  };
  EXPECT_FALSE(run_slot(1 * kMs).overrun);
  EXPECT_EQ(f.command().state, RobotState::kActive);
  for (std::uint32_t i = 0; i < k; ++i) {
    const CycleOutcome o = run_slot(budget + 1 * kMs);  // over budget, within the period
    EXPECT_TRUE(o.overrun);
    EXPECT_EQ(o.skipped_slots, 0U);
  }
  EXPECT_EQ(f.loop->consecutive_misses(), k);
  EXPECT_EQ(f.command().state, RobotState::kOverrunStop);
  EXPECT_TRUE(f.command().safe_stop);
  EXPECT_EQ(f.loop->stats().overrun_stops, 1U);
  run_slot(1 * kMs);  // the stop persists until a cycle is on time again
  EXPECT_EQ(f.loop->consecutive_misses(), 0U);
  run_slot(1 * kMs);
  EXPECT_EQ(f.command().state, RobotState::kActive);

  const std::int64_t before = schedule.next_slot_ns();
  const CycleOutcome long_one = run_slot(2 * period + period / 2);
  EXPECT_EQ(long_one.skipped_slots, 2U);
  EXPECT_EQ(schedule.next_slot_ns(), before + 3 * period);  // no burst: the next free slot
  EXPECT_EQ(f.loop->stats().overruns, static_cast<std::uint64_t>(k) + 1);
  EXPECT_EQ(f.loop->stats().skipped_slots, 2U);
}

TEST(ControlLoop, OfferedConfigIsAdoptedAtTheNextCycleAndTheOldOneRetired) {
  Fixture f;
  config::LoadedConfig next = shipped_config(core::PlannerKind::kApf);
  next.config.inputs.sonar_stale_ns = 123 * kMs;
  EXPECT_EQ(f.loop->take_retired(), nullptr);
  ASSERT_TRUE(f.loop->offer_config(&next));
  EXPECT_FALSE(f.loop->offer_config(&next));  // one at a time
  EXPECT_TRUE(f.loop->offer_pending());
  f.loop->cycle(0);
  EXPECT_FALSE(f.loop->offer_pending());
  EXPECT_EQ(f.loop->take_retired(), &f.loaded);
  EXPECT_EQ(f.loop->stats().config_swaps, 1U);
}

TEST(ControlLoop, ASwappedInPlannerStepsWithStatesOfItsOwn) {
  Fixture f;  // APF
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);
  f.feed(0, 1, 5.0);  // nothing in sight
  f.loop->cycle(1 * kMs);
  ASSERT_EQ(f.command().planner_status, core::PlannerStatus::kOk);
  for (const core::PlannerKind kind : {core::PlannerKind::kFuzzy, core::PlannerKind::kVfh}) {
    config::LoadedConfig next = shipped_config(kind);
    ASSERT_TRUE(f.loop->offer_config(&next));  // its planner's states are made here
    f.feed(10 * kMs, 2, 5.0);
    f.loop->cycle(11 * kMs);
    const transport::CommandSample& c = f.command();
    EXPECT_EQ(c.state, RobotState::kActive);
    // Another planner's state would be refused (invalid_input): the swap brought fresh ones.
    EXPECT_EQ(c.planner_status, core::PlannerStatus::kOk) << core::to_string(kind);
    EXPECT_GT(c.command.linear_mps, 0.0);
    EXPECT_EQ(f.loop->take_retired(), &f.loaded);  // and frees the old states
    EXPECT_EQ(f.loop->take_retired(), nullptr);
    // Back to the first configuration, with states made anew.
    ASSERT_TRUE(f.loop->offer_config(&f.loaded));
    f.feed(20 * kMs, 3, 5.0);
    f.loop->cycle(21 * kMs);
    EXPECT_EQ(f.command().planner_status, core::PlannerStatus::kOk);
    EXPECT_EQ(f.loop->take_retired(), &next);
  }
  EXPECT_EQ(f.loop->stats().config_swaps, 4U);
}

TEST(ControlLoop, StatesAreMadeByTheOfferingThreadAndFreedByTheCollectingOne) {
  config::LoadedConfig first = shipped_config(core::PlannerKind::kApf);
  config::LoadedConfig second = shipped_config(core::PlannerKind::kApf);
  auto* first_planner = new TracingPlanner;
  auto* second_planner = new TracingPlanner;
  first.planner.reset(first_planner);
  second.planner.reset(second_planner);
  ServicePorts ports(4);
  const auto me = std::this_thread::get_id();
  {
    ControlLoop loop(first, ports.inbox, ports.outbox);
    const std::size_t slots = first_planner->made_on.size();
    EXPECT_GE(slots, 4U);  // one per slot, made by the constructor
    ASSERT_TRUE(loop.offer_config(&second));
    EXPECT_EQ(second_planner->made_on, std::vector<std::thread::id>(slots, me));
    std::thread control([&loop] { loop.cycle(0); });  // adopts the offer
    control.join();
    EXPECT_EQ(loop.stats().config_swaps, 1U);
    EXPECT_TRUE(first_planner->freed_on.empty()) << "the control thread freed a state";
    EXPECT_EQ(loop.take_retired(), &first);
    EXPECT_EQ(first_planner->freed_on, std::vector<std::thread::id>(slots, me));
    EXPECT_TRUE(second_planner->freed_on.empty());
  }
  EXPECT_EQ(second_planner->freed_on.size(), second_planner->made_on.size()) << "the active ones";
}

TEST(ControlLoop, RunStopsEveryRobotOnExit) {
  Fixture f;
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);
  f.feed(0, 1);

  class FakeClock final : public MonotonicClock {
   public:
    explicit FakeClock(std::atomic<bool>& stop) : stop_(stop) {}
    std::int64_t now_ns() noexcept override { return now_; }
    void sleep_until_ns(std::int64_t t) noexcept override {
      now_ = t > now_ ? t : now_;
      if (++sleeps_ == 5) {
        stop_.store(true);
      }
    }

   private:
    std::atomic<bool>& stop_;
    std::int64_t now_ = 0;
    int sleeps_ = 0;
  };
  std::atomic<bool> stop{false};
  FakeClock clock(stop);
  f.loop->run(stop, clock);
  EXPECT_EQ(f.command().state, RobotState::kShutdown);
  EXPECT_EQ(f.command().command.linear_mps, 0.0);
  EXPECT_GE(f.loop->progress(), 4U);
}

TEST(ControlLoop, EventModeStepsRobotsWhoseScanArrivedAndTheRestOncePerPeriod) {
  Fixture f;
  f.loaded.config.loop.trigger = config::LoopTrigger::kEvent;
  const std::int64_t period = f.loaded.config.loop.period_ns;
  auto scan = [&](const char* id, std::uint64_t seq, std::int64_t t) {
    f.ports.send(sonar_ring(id, seq, 2.0), t);
    f.ports.send(pose_sample(id, seq, 0.0, 0.0), t);
  };
  scan("a", 1, 0);
  scan("b", 1, 0);
  f.loop->cycle_triggered(1 * kMs);
  f.ports.drain();
  EXPECT_EQ(f.ports.writer.command_count[0], 1U);
  EXPECT_EQ(f.ports.writer.command_count[1], 1U);

  scan("a", 2, 5 * kMs);  // only a's scan rings
  f.loop->cycle_triggered(6 * kMs);
  f.ports.drain();
  EXPECT_EQ(f.ports.writer.command_count[0], 2U);
  EXPECT_EQ(f.ports.writer.last_command[0].sonar_seq, 2U);
  EXPECT_EQ(f.ports.writer.command_count[1], 1U);
  f.loop->cycle_triggered(7 * kMs);  // nothing rang, nobody due
  f.ports.drain();
  EXPECT_EQ(f.ports.writer.command_count[0], 2U);
  EXPECT_EQ(f.ports.writer.command_count[1], 1U);

  f.loop->cycle_triggered(1 * kMs + period);  // b is due (a was stepped 5 ms later)
  f.ports.drain();
  EXPECT_EQ(f.ports.writer.command_count[0], 2U);
  EXPECT_EQ(f.ports.writer.command_count[1], 2U);
  f.loop->cycle_triggered(6 * kMs + period);
  f.ports.drain();
  EXPECT_EQ(f.ports.writer.command_count[0], 3U);
  EXPECT_EQ(f.loop->stats().active_robots, 2U);
}

// Feeds r1 a scan every kGapNs until kScans, then lets the watchdog fire kWatchdogs times.
class ScanClock final : public MonotonicClock {
 public:
  ScanClock(ServicePorts& t, std::atomic<bool>& stop) : ports_(t), stop_(stop) {}
  std::int64_t now_ns() noexcept override { return now_; }
  void sleep_until_ns(std::int64_t t) noexcept override { now_ = t > now_ ? t : now_; }
  bool wait_until_ns(realtime::Doorbell& bell, std::uint32_t seen,
                     std::int64_t deadline_ns) noexcept override {
    ports_.drain();
    const transport::CommandSample& c = ports_.writer.last_command[0];
    if (sent_ > 0 && last_was_scan_ && c.sonar_seq == sent_ && c.stamp_ns == now_) {
      ++echoed_;  // the cycle right after scan k answered scan k
    }
    if (c.state == transport::RobotState::kStale && stale_at_ns < 0) {
      stale_at_ns = c.stamp_ns;
    }
    if (bell.rings() != seen) {
      return true;
    }
    if (sent_ < kScans && now_ + kGapNs < deadline_ns) {
      now_ += kGapNs;
      ++sent_;
      last_scan_ns = now_;
      ports_.send(sonar_ring("r1", sent_, 2.0), now_);
      ports_.send(pose_sample("r1", sent_, 0.0, 0.0), now_);
      last_was_scan_ = true;
      return true;
    }
    last_was_scan_ = false;
    now_ = deadline_ns;
    if (++watchdogs == kWatchdogs) {
      stop_.store(true);
    }
    return false;
  }
  static constexpr std::uint64_t kScans = 20;
  static constexpr int kWatchdogs = 30;
  static constexpr std::int64_t kGapNs = 10 * kMs;
  int watchdogs = 0;
  std::int64_t last_scan_ns = -1;
  std::int64_t stale_at_ns = -1;
  std::uint64_t echoed_ = 0;

 private:
  ServicePorts& ports_;
  std::atomic<bool>& stop_;
  std::int64_t now_ = 0;
  std::uint64_t sent_ = 0;
  bool last_was_scan_ = false;
};

// Event mode on a fake clock: a scan every 10 ms for 200 ms, then silence. Each scan starts a
// cycle whose command echoes it; afterwards the period's watchdog keeps cycling and stops the
// robot as stale within the stale timeout.
TEST(ControlLoop, EventModeRunCyclesOnEachScanAndFallsBackToThePeriodAsWatchdog) {
  Fixture f;
  f.loaded.config.loop.trigger = config::LoopTrigger::kEvent;
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);

  std::atomic<bool> stop{false};
  ScanClock clock(f.ports, stop);
  f.loop->run(stop, clock);

  const LoopStats s = f.loop->stats();
  EXPECT_EQ(s.event_cycles, ScanClock::kScans);
  EXPECT_EQ(s.cycles, ScanClock::kScans + ScanClock::kWatchdogs);
  EXPECT_EQ(clock.echoed_, ScanClock::kScans);
  EXPECT_GE(f.planner->steps, static_cast<int>(ScanClock::kScans));
  ASSERT_GE(clock.stale_at_ns, 0);
  EXPECT_LE(clock.stale_at_ns - clock.last_scan_ns,
            f.loaded.config.inputs.sonar_stale_ns + f.loaded.config.loop.period_ns);
  EXPECT_EQ(s.overruns, 0U);
  EXPECT_EQ(f.loop->lateness_histogram().max_ns(), 0);  // a fake clock: wake = trigger
  EXPECT_EQ(f.command().state, RobotState::kShutdown);
}

TEST(ControlLoop, SilentRobotExpiresAndItsSlotGoesToTheNextNewRobot) {
  Fixture f;  // 4 slots
  const std::int64_t period = f.loaded.config.loop.period_ns;
  const std::int64_t expire = f.loaded.config.robots.expire_ns;
  const char* ids[] = {"a", "b", "c", "d"};
  for (const char* id : ids) {
    f.ports.send(sonar_ring(id, 1, 2.0), 0);
    f.ports.send(pose_sample(id, 1, 0.0, 0.0), 0);
  }
  f.loop->cycle(1 * kMs);
  EXPECT_EQ(f.loop->stats().active_robots, 4U);
  // "d" falls silent; the others keep talking past d's expiry.
  std::uint64_t seq = 2;
  std::int64_t t = period;
  for (; t <= expire + 2 * period; t += period, ++seq) {
    for (const char* id : {"a", "b", "c"}) {
      f.ports.send(sonar_ring(id, seq, 2.0), t);
      f.ports.send(pose_sample(id, seq, 0.0, 0.0), t);
    }
    f.loop->cycle(t + 1 * kMs);
    f.ports.drain();
  }
  EXPECT_EQ(f.loop->stats().robots_expired, 1U);
  EXPECT_EQ(f.loop->stats().robots_evicted, 0U);
  EXPECT_FALSE(f.ports.inbox.robots().live(3));
  EXPECT_FALSE(f.ports.inbox.robots().find("d").has_value());
  EXPECT_EQ(f.ports.writer.last_command[7].robot_id.view(), "d");  // its stop, sent as it expired
  EXPECT_EQ(f.ports.writer.last_command[7].state, RobotState::kStale);
  EXPECT_TRUE(f.ports.writer.last_command[7].safe_stop);

  f.ports.send(sonar_ring("e", 1, 2.0), t);  // a newcomer takes the freed slot
  f.ports.send(pose_sample("e", 1, 0.0, 0.0), t);
  f.loop->cycle(t + 1 * kMs);
  EXPECT_EQ(f.ports.inbox.robots().find("e"), 3U);
  EXPECT_EQ(f.loop->robot(3).id.view(), "e");
  EXPECT_TRUE(f.loop->robot(3).active);
  EXPECT_EQ(f.loop->robot(3).invalid_samples, 0U);
  f.ports.drain();
  EXPECT_EQ(f.ports.writer.last_command[3].robot_id.view(), "e");
}

// 10,000 distinct ids, 50 new ones per cycle, through a 4-slot table while robots "a" and "b"
// keep talking: the table never grows, stale newcomers are evicted oldest first, and "a" and
// "b" are planned in every single cycle.
TEST(ControlLoop, TenThousandIdsEvictOnlyStaleRobotsAndTheLiveOnesAreServedThroughout) {
  Fixture f;
  f.ports.send(goal_sample("a", 5.0, 0.0), 0);
  f.ports.send(goal_sample("b", 5.0, 0.0), 0);
  const std::int64_t period = f.loaded.config.loop.period_ns;
  std::int64_t t = 0;
  int next_id = 0;
  std::uint64_t planned_a = 0;
  std::uint64_t planned_b = 0;
  std::uint64_t cycles = 0;
  for (std::uint64_t seq = 1; next_id < 10'000; ++seq, t += period, ++cycles) {
    for (const char* id : {"a", "b"}) {
      f.ports.send(sonar_ring(id, seq, 2.0), t);
      f.ports.send(pose_sample(id, seq, 0.0, 0.0), t);
    }
    for (int k = 0; k < 50; ++k, ++next_id) {
      const std::string id = "flood" + std::to_string(next_id);
      f.ports.send(sonar_ring(id.c_str(), 1, 2.0), t);
    }
    f.loop->cycle(t + 1 * kMs);
    f.ports.drain();
    planned_a += f.ports.writer.last_command[0].state == RobotState::kActive &&
                         f.ports.writer.last_command[0].sonar_seq == seq
                     ? 1
                     : 0;
    planned_b += f.ports.writer.last_command[1].state == RobotState::kActive &&
                         f.ports.writer.last_command[1].sonar_seq == seq
                     ? 1
                     : 0;
    LoopEvent e;
    while (f.loop->events().pop(e)) {
      EXPECT_FALSE(e.kind == LoopEventKind::kRobotEvicted &&
                   (e.robot_id.view() == "a" || e.robot_id.view() == "b"));
    }
  }
  EXPECT_EQ(planned_a, cycles);
  EXPECT_EQ(planned_b, cycles);
  EXPECT_EQ(f.loop->robot(0).id.view(), "a");
  EXPECT_EQ(f.loop->robot(1).id.view(), "b");
  EXPECT_LE(f.ports.inbox.robots().size(), 4U);
  const LoopStats s = f.loop->stats();
  // Two flood slots, each freed once its holder is stale (0.5 s = 10 cycles): ~2 per 10 cycles.
  EXPECT_GE(s.robots_evicted, cycles / 10);
  EXPECT_GT(s.robots_refused, 0U);
  EXPECT_GT(f.ports.counters.snapshot().robots_rejected, 9'000U);
}

// The loop on a fake clock: a robot's own stamps jumping an hour either way change nothing
// (freshness is the service's receive clock), and stamps far in the future do not keep a
// silent robot fresh.
TEST(ControlLoop, SenderStampsJumpingAnHourDoNotChangeFreshness) {
  Fixture f;
  f.ports.send(goal_sample("r1", 5.0, 0.0), 0);
  const std::int64_t period = f.loaded.config.loop.period_ns;
  constexpr std::int64_t kHourNs = 3'600'000'000'000;
  std::int64_t t = 0;
  for (std::uint64_t seq = 1; seq <= 40; ++seq, t += period) {
    transport::SonarSample s = sonar_ring("r1", seq, 2.0);
    transport::PoseSample p = pose_sample("r1", seq, 0.0, 0.0);
    s.stamp_ns = p.stamp_ns = (seq % 2 == 0 ? kHourNs : -kHourNs) + t;
    f.ports.send(s, t);
    f.ports.send(p, t);
    f.loop->cycle(t + 1 * kMs);
    EXPECT_EQ(f.command().state, RobotState::kActive) << "seq " << seq;
    EXPECT_EQ(f.command().sonar_stamp_ns, s.stamp_ns);  // echoed, never judged
  }
  EXPECT_EQ(f.loop->robot(0).stale_events, 0U);
  const std::int64_t last = t - period;
  std::int64_t stale_at = -1;
  for (; t < last + 2'000'000'000; t += period) {
    f.loop->cycle(t + 1 * kMs);
    if (stale_at < 0 && f.command().state == RobotState::kStale) {
      stale_at = t + 1 * kMs;
    }
  }
  ASSERT_GE(stale_at, 0);
  EXPECT_LE(stale_at - last, f.loaded.config.inputs.sonar_stale_ns + 2 * period);
}

// fuzzynav/planner_debug (the live view's planner internals): each robot at loop.debug_rate_hz,
// no more than loop.debug_per_cycle robots a cycle and none starved, carrying the readings the
// planner stepped on with its per-point verdicts, and the navigator's obstacle memory.
TEST(ControlLoop, PlannerDebugAtItsRateWithinABudgetPerCycleCarryingPointsAndMemory) {
  config::LoadedConfig loaded = shipped_config(core::PlannerKind::kFuzzy);
  ASSERT_EQ(loaded.config.planner.mode, core::TrapMode::kNavigator) << "the shipped mode";
  loaded.config.loop.debug_period_ns = 200 * kMs;
  loaded.config.loop.debug_per_cycle = 2;
  ServicePorts ports(4);
  ControlLoop loop(loaded, ports.inbox, ports.outbox);
  const char* ids[] = {"r1", "r2", "r3"};
  const std::int64_t period = loaded.config.loop.period_ns;
  std::size_t per_cycle_max = 0;
  // Nothing around but an obstacle 0.9 m ahead (the three front sonars), the goal behind it.
  const auto scan = [](const char* id, std::uint64_t seq) {
    transport::SonarSample s = sonar_ring(id, seq, 5.0);
    for (std::size_t i = 7; i <= 9; ++i) s.readings[i].range_m = 0.9;
    return s;
  };
  std::int64_t t = 0;
  for (std::uint64_t seq = 1; seq <= 40; ++seq, t += period) {  // 2 s
    for (const char* id : ids) {
      ports.send(scan(id, seq), t);
      ports.send(pose_sample(id, seq, 0.0, 0.0), t);
      if (seq == 1) ports.send(goal_sample(id, 6.0, 0.0), t);
    }
    const std::size_t before = ports.writer.debug_total;
    loop.cycle(t + 1 * kMs);
    ports.drain();
    per_cycle_max = std::max(per_cycle_max, ports.writer.debug_total - before);
  }
  EXPECT_LE(per_cycle_max, 2U) << "loop.debug_per_cycle";
  for (std::size_t slot = 0; slot < 3; ++slot) {
    // 2 s at 5 Hz: 10, give or take the budget's delay.
    EXPECT_GE(ports.writer.debug_count[slot], 9U) << ids[slot];
    EXPECT_LE(ports.writer.debug_count[slot], 11U) << ids[slot];
  }
  const transport::DebugSample& d = (*ports.writer.last_debug)[0];
  EXPECT_EQ(d.robot_id.view(), "r1");
  EXPECT_EQ(d.seq, ports.writer.debug_count[0]);
  EXPECT_EQ(d.state, RobotState::kActive);
  EXPECT_TRUE(d.goal.active);
  EXPECT_DOUBLE_EQ(d.goal.x_m, 6.0);
  ASSERT_EQ(d.point_count, 16U);
  const transport::SonarSample ring = scan("r1", 1);
  bool any_danger = false;
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_FLOAT_EQ(d.points[i].bearing_rad, static_cast<float>(ring.readings[i].bearing_rad));
    EXPECT_FLOAT_EQ(d.points[i].range_m, static_cast<float>(ring.readings[i].range_m));
    EXPECT_TRUE(d.points[i].valid);
    EXPECT_GE(d.points[i].danger, 0.0F);
    EXPECT_LE(d.points[i].danger, 1.0F);
    EXPECT_GE(d.points[i].steering, -1.0F);
    EXPECT_LE(d.points[i].steering, 1.0F);
    any_danger = any_danger || d.points[i].danger > 0.0F;
  }
  EXPECT_TRUE(any_danger) << "an obstacle 0.9 m ahead";
  EXPECT_EQ(d.planner_status, loop.robot(0).last_output.status);
  EXPECT_GE(d.goal_attention, 0.0);
  EXPECT_LE(d.goal_attention, 1.0);
  EXPECT_GT(d.memory_resolution_m, 0.0F) << "mode navigator keeps an obstacle memory";
  EXPECT_GT(d.memory_count, 0U);
  for (std::size_t i = 0; i < d.memory_count; ++i) {
    // The obstacle 0.9 m ahead (the cones' arcs): within 2 m of the robot.
    EXPECT_LT(std::hypot(d.memory[i].x_m, d.memory[i].y_m), 2.0F) << i;
  }

  // Due every cycle: a budget as large as the fleet serves every robot every cycle; a smaller
  // one takes turns, so over 3 cycles of 2 each of the 3 robots gets exactly 2.
  for (const std::uint32_t budget : {3U, 2U}) {
    config::LoadedConfig every = shipped_config(core::PlannerKind::kFuzzy);
    every.config.loop.debug_period_ns = 1;
    every.config.loop.debug_per_cycle = budget;
    ServicePorts p(4);
    ControlLoop l(every, p.inbox, p.outbox);
    for (std::uint64_t seq = 1; seq <= 3; ++seq) {
      for (const char* id : ids) {
        p.send(scan(id, seq), static_cast<std::int64_t>(seq) * period);
        p.send(pose_sample(id, seq, 0.0, 0.0), static_cast<std::int64_t>(seq) * period);
      }
      const std::size_t before = p.writer.debug_total;
      l.cycle(static_cast<std::int64_t>(seq) * period + kMs);
      p.drain();
      EXPECT_EQ(p.writer.debug_total - before, budget) << "cycle " << seq;
    }
    for (std::size_t slot = 0; slot < 3; ++slot) {
      EXPECT_EQ(p.writer.debug_count[slot], budget == 3 ? 3U : 2U) << "budget " << budget;
    }
  }

  // debug_rate_hz 0: none; the ROS 2 profile (no planner_debug topic): none either.
  for (const bool ros2 : {false, true}) {
    config::LoadedConfig off = shipped_config(core::PlannerKind::kFuzzy);
    if (ros2) {
      off.config.transport.profile = transport::Profile::kRos2;
    } else {
      off.config.loop.debug_period_ns = 0;
    }
    ServicePorts p(4);
    ControlLoop l(off, p.inbox, p.outbox);
    for (std::uint64_t seq = 1; seq <= 10; ++seq) {
      p.send(sonar_ring("r1", seq, 1.2), static_cast<std::int64_t>(seq) * period);
      p.send(pose_sample("r1", seq, 0.0, 0.0), static_cast<std::int64_t>(seq) * period);
      l.cycle(static_cast<std::int64_t>(seq) * period + kMs);
      p.drain();
    }
    EXPECT_EQ(p.writer.debug_total, 0U) << (ros2 ? "ros2 profile" : "debug_rate_hz 0");
    EXPECT_GT(p.writer.command_count[0], 0U);
  }
}

}  // namespace
}  // namespace fuzzynav::server::control
