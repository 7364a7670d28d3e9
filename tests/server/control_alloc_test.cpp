// The cycle path allocates nothing: 10,000 cycles on real inputs (sonar sweeps of a robot
// driving through a BARN world, pose, goal), statuses included, counted on the control thread.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "server/control/control_loop.hpp"
#include "sim_client/sensor/range_sensor.hpp"
#include "sim_client/world/obstacle_map.hpp"
#include "sim_client/world/world.hpp"
#include "tests/server/control_test_support.hpp"
#include "tests/server/service_ports.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::control {
namespace {

constexpr int kCycles = 10'000;
constexpr std::size_t kSweeps = 200;

// Sweeps along the straight line from start to goal of BARN world 1, prepared before counting.
struct BarnDrive {
  BarnDrive()
      : world(sim::load_world(FUZZYNAV_BARN_DIR "/world_001.txt")), scans(kSweeps), poses(kSweeps) {
    const sim::ObstacleMap map(world);
    sim::RangeSensor sensor(sim::make_beam_ring("ring32", 32, 2.0 * M_PI), 3);
    for (std::size_t i = 0; i < kSweeps; ++i) {
      const double f = static_cast<double>(i) / kSweeps;
      core::Pose2D p{world.start.x_m + f * (world.goal_m.x() - world.start.x_m),
                     world.start.y_m + f * (world.goal_m.y() - world.start.y_m),
                     world.start.theta_rad};
      scans[i] = server::testing::sonar_ring("barn", i + 1, 1.0);
      scans[i].reading_count = 32;
      scans[i].received_count = 32;
      sensor.sense(map, p, std::span<core::RangeReading>(scans[i].readings.data(), 32));
      poses[i] = server::testing::pose_sample("barn", i + 1, p.x_m, p.y_m);
      poses[i].pose.theta_rad = p.theta_rad;
    }
  }
  [[nodiscard]] transport::GoalSample goal() const {
    return server::testing::goal_sample("barn", world.goal_m.x(), world.goal_m.y());
  }
  sim::World world;
  std::vector<transport::SonarSample> scans;
  std::vector<transport::PoseSample> poses;
};

// Runs `cycles` periodic cycles of `loop` on the drive's sweeps and returns the allocations
// made on this thread inside them; `before_cycle(i)` runs off the count (other threads' work,
// e.g. a reload's offer).
template <typename BeforeCycle>
std::uint64_t counted_cycles(ControlLoop& loop, server::testing::ServicePorts& ports,
                             const BarnDrive& drive, const config::LoopConfig& timing, int cycles,
                             BeforeCycle before_cycle) {
  CycleClock schedule(0, timing.period_ns, timing.budget_ns);
  std::uint64_t allocations = 0;
  for (int i = 0; i < cycles; ++i) {
    before_cycle(i);
    const std::size_t k = static_cast<std::size_t>(i) % kSweeps;
    const std::int64_t wake = schedule.next_slot_ns() + 20'000;
    ports.send(drive.scans[k], wake - 1'000'000);  // as the DDS listener would, off the count
    ports.send(drive.poses[k], wake - 1'000'000);
    {
      const fuzzynav::testing::AllocationScope scope;
      loop.cycle(wake);
      (void)loop.complete_cycle(schedule, wake, wake + 200'000);
      allocations += scope.allocations();
    }
    ports.drain();  // the publisher thread's work, off the count
    LoopEvent event;
    while (loop.events().pop(event)) {  // the logger thread's work, off the count
    }
  }
  return allocations;
}

void expect_allocation_free_cycles(core::PlannerKind kind) {
  const BarnDrive drive;
  const config::LoadedConfig loaded = server::testing::shipped_config(kind);
  server::testing::ServicePorts ports(4);
  ControlLoop loop(loaded, ports.inbox, ports.outbox);
  ports.send(drive.goal(), 0);
  const std::uint64_t allocations =
      counted_cycles(loop, ports, drive, loaded.config.loop, kCycles, [](int) {});
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(loop.stats().cycles, static_cast<std::uint64_t>(kCycles));
  EXPECT_GE(ports.writer.command_count[0], static_cast<std::size_t>(kCycles));
  EXPECT_GT(ports.writer.status_count[0], 100U);
  EXPECT_EQ(loop.robot(0).invalid_samples, 0U);
  // Planned, not stopped: the inputs were real and fresh.
  EXPECT_NE(ports.writer.last_command[0].state, transport::RobotState::kInvalidInput);
  EXPECT_NE(ports.writer.last_command[0].state, transport::RobotState::kStale);
}

// Event mode, the whole run() counted: a fake clock delivers a scan on every second wait (as
// the DDS listener would) and lets the watchdog fire on the others, draining the outbox and the
// event queue as the publisher and logger threads would: none of it may allocate either.
class EventClock final : public MonotonicClock {
 public:
  EventClock(const BarnDrive& drive, server::testing::ServicePorts& ports, ControlLoop& loop,
             std::atomic<bool>& stop)
      : drive_(drive), ports_(ports), loop_(loop), stop_(stop) {}
  std::int64_t now_ns() noexcept override { return now_; }
  void sleep_until_ns(std::int64_t t) noexcept override { now_ = t > now_ ? t : now_; }
  bool wait_until_ns(realtime::Doorbell& bell, std::uint32_t seen,
                     std::int64_t deadline_ns) noexcept override {
    ports_.drain();
    LoopEvent event;
    while (loop_.events().pop(event)) {
    }
    if (++waits_ >= kCycles) {
      stop_.store(true);
    }
    if (waits_ % 2 == 0) {
      const std::size_t k = (waits_ / 2) % kSweeps;
      now_ += 1'000'000;
      ports_.send(drive_.scans[k], now_);
      ports_.send(drive_.poses[k], now_);
      return bell.rings() != seen;
    }
    now_ = deadline_ns;
    return false;
  }

 private:
  const BarnDrive& drive_;
  server::testing::ServicePorts& ports_;
  ControlLoop& loop_;
  std::atomic<bool>& stop_;
  std::int64_t now_ = 0;
  std::uint64_t waits_ = 0;
};

TEST(ControlLoopAllocation, TenThousandEventTriggeredCyclesAllocateNothing) {
  const BarnDrive drive;
  config::LoadedConfig loaded = server::testing::shipped_config(core::PlannerKind::kFuzzy);
  loaded.config.loop.trigger = config::LoopTrigger::kEvent;
  server::testing::ServicePorts ports(4);
  ControlLoop loop(loaded, ports.inbox, ports.outbox);
  ports.send(drive.goal(), 0);
  std::atomic<bool> stop{false};
  EventClock clock(drive, ports, loop, stop);
  std::uint64_t allocations = 0;
  {
    const fuzzynav::testing::AllocationScope scope;
    loop.run(stop, clock);
    allocations = scope.allocations();
  }
  ports.drain();
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(loop.stats().cycles, static_cast<std::uint64_t>(kCycles));
  EXPECT_EQ(loop.stats().event_cycles, static_cast<std::uint64_t>(kCycles / 2));
  EXPECT_GE(ports.writer.command_count[0], static_cast<std::size_t>(kCycles / 2));
  EXPECT_GT(ports.writer.status_count[0], 10U);
  EXPECT_EQ(loop.robot(0).invalid_samples, 0U);
  EXPECT_GT(loop.reaction_histogram().count(), static_cast<std::uint64_t>(kCycles / 4));
}

TEST(ControlLoopAllocation, TenThousandCyclesWithTheFuzzyPlannerAllocateNothing) {
  expect_allocation_free_cycles(core::PlannerKind::kFuzzy);
}

TEST(ControlLoopAllocation, TenThousandCyclesWithApfAllocateNothing) {
  expect_allocation_free_cycles(core::PlannerKind::kApf);
}

TEST(ControlLoopAllocation, TenThousandCyclesWithVfhAllocateNothing) {
  expect_allocation_free_cycles(core::PlannerKind::kVfh);
}

// Reloads while a robot drives: the states of the new planner come with its offer (made on
// the offering thread, off the count), and the control thread adopts them, and lets the old
// ones go, without an allocation: APF -> fuzzy (mode navigator, as shipped) -> VFH+ -> APF.
TEST(ControlLoopAllocation, ConfigurationSwapsAllocateNothingOnTheControlThread) {
  const BarnDrive drive;
  const config::LoadedConfig apf = server::testing::shipped_config(core::PlannerKind::kApf);
  const config::LoadedConfig fuzzy = server::testing::shipped_config(core::PlannerKind::kFuzzy);
  const config::LoadedConfig vfh = server::testing::shipped_config(core::PlannerKind::kVfh);
  const config::LoadedConfig* order[] = {&fuzzy, &vfh, &apf};
  server::testing::ServicePorts ports(4);
  ControlLoop loop(apf, ports.inbox, ports.outbox);
  ports.send(drive.goal(), 0);
  std::size_t next = 0;
  const std::uint64_t allocations =
      counted_cycles(loop, ports, drive, apf.config.loop, 1100, [&](int i) {
        if (i % 300 == 299 && next < std::size(order)) {  // the reload and collector threads
          (void)loop.take_retired();
          ASSERT_TRUE(loop.offer_config(order[next++]));
        }
      });
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(loop.stats().config_swaps, 3U);
  // Mid-way along the drive, planned by the last planner with the states made for it.
  EXPECT_EQ(ports.writer.last_command[0].planner_status, core::PlannerStatus::kOk);
  EXPECT_EQ(ports.writer.last_command[0].state, transport::RobotState::kActive);
}

}  // namespace
}  // namespace fuzzynav::server::control
