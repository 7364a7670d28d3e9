// The control loop on a fake clock and a fake transport: appearance, staleness, validation,
// expiry, overruns and safe stops, configuration swaps.
#include "server/control/control_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/server/control_test_support.hpp"
#include "tests/server/fake_transport.hpp"

namespace fuzzynav::server::control {
namespace {

using server::testing::FakeTransport;
using server::testing::goal_sample;
using server::testing::pose_sample;
using server::testing::ring_sample;
using server::testing::shipped_config;
using transport::RobotState;

constexpr std::int64_t kMs = 1'000'000;

// Counts steps and forwards to a real planner: proves what does (not) reach the math.
class CountingPlanner final : public core::Planner {
 public:
  explicit CountingPlanner(std::unique_ptr<const core::Planner> inner) : inner_(std::move(inner)) {}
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

 private:
  std::unique_ptr<const core::Planner> inner_;
};

struct Fixture {
  Fixture() : loaded(shipped_config(core::PlannerKind::kApf)), transport(4) {
    auto counting = std::make_unique<CountingPlanner>(std::move(loaded.planner));
    planner = counting.get();
    loaded.planner = std::move(counting);
    loop = std::make_unique<ControlLoop>(loaded, transport);
  }
  // Robot "r1" sends fresh sonar + pose at time t (and a goal once).
  void feed(std::int64_t t, std::uint64_t seq, double range_m = 2.0) {
    transport.send(ring_sample("r1", seq, range_m), t);
    transport.send(pose_sample("r1", seq, 0.0, 0.0), t);
  }
  const transport::CommandSample& command() {
    transport.drain();
    return transport.last_command[0];
  }
  config::LoadedConfig loaded;
  FakeTransport transport;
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

  f.transport.send(goal_sample("r1", 5.0, 0.0), 30 * kMs);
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
  EXPECT_EQ(f.transport.status_count[0], 1U);  // the first status goes out when it appears
}

TEST(ControlLoop, StaleSonarStopsTheRobotWithinTheTimeoutAndFlagsIt) {
  Fixture f;
  f.transport.send(goal_sample("r1", 5.0, 0.0), 0);
  const std::int64_t period = f.loaded.config.loop.period_ns;
  const std::int64_t stale = f.loaded.config.inputs.sonar_stale_ns;
  std::int64_t t = 0;
  for (std::uint64_t seq = 1; seq <= 10; ++seq, t += period) {
    f.feed(t, seq);
    f.loop->cycle(t + 1 * kMs);
  }
  EXPECT_EQ(f.command().state, RobotState::kActive);
  const std::int64_t last_sonar = t - period;
  // Pose keeps coming, sonar does not.
  std::int64_t stopped_at = -1;
  for (std::uint64_t seq = 11; seq < 40; ++seq, t += period) {
    f.transport.send(pose_sample("r1", seq, 0.0, 0.0), t);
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
  EXPECT_TRUE(f.transport.last_status[0].sonar_stale);
  EXPECT_EQ(f.transport.last_status[0].state.view(), "stale");
}

TEST(ControlLoop, InvalidSamplesAreCountedAndNeverReachThePlanner) {
  Fixture f;
  f.transport.send(goal_sample("r1", 5.0, 0.0), 0);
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
    transport::SonarSample s = ring_sample("r1", seq, 2.0);
    s.readings[3].range_m = c.range_m;
    s.received_count = c.count;
    s.reading_count = c.count > 256 ? 256 : c.count;
    f.transport.send(s, t);
    f.transport.send(pose_sample("r1", seq, 0.0, 0.0), t);
    f.loop->cycle(t + 1 * kMs);
    EXPECT_EQ(f.command().state, RobotState::kInvalidInput) << c.what;
    EXPECT_TRUE(f.command().safe_stop) << c.what;
    EXPECT_EQ(f.command().command.linear_mps, 0.0) << c.what;
    t += 10 * kMs;
    ++seq;
  }
  transport::PoseSample bad_pose = pose_sample("r1", seq, kNan, 0.0);
  f.transport.send(ring_sample("r1", seq, 2.0), t);
  f.transport.send(bad_pose, t);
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
    f.transport.send(ring_sample(id, 1, 2.0), 0);
    f.transport.send(pose_sample(id, 1, 0.0, 0.0), 0);
  }
  f.transport.send(goal_sample("b", 3.0, 0.0), 0);
  f.loop->cycle(1 * kMs);
  f.transport.drain();
  EXPECT_EQ(f.loop->stats().active_robots, 3U);
  EXPECT_EQ(f.transport.last_command[0].state, RobotState::kNoGoal);
  EXPECT_EQ(f.transport.last_command[1].state, RobotState::kActive);
  EXPECT_EQ(f.transport.last_command[2].state, RobotState::kNoGoal);
  EXPECT_EQ(f.transport.last_command[1].robot_id.view(), "b");
}

TEST(ControlLoop, KConsecutiveOverrunsCommandASafeStopAndSkipSlots) {
  Fixture f;
  f.transport.send(goal_sample("r1", 5.0, 0.0), 0);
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

TEST(ControlLoop, RunStopsEveryRobotOnExit) {
  Fixture f;
  f.transport.send(goal_sample("r1", 5.0, 0.0), 0);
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

}  // namespace
}  // namespace fuzzynav::server::control
