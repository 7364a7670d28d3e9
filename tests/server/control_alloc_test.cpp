// The cycle path allocates nothing: 10,000 cycles on real inputs (sonar sweeps of a robot
// driving through a BARN world, pose, goal), statuses included, counted on the control thread.
#include <gtest/gtest.h>

#include <vector>

#include "server/control/control_loop.hpp"
#include "sim_client/sensor/range_sensor.hpp"
#include "sim_client/world/obstacle_map.hpp"
#include "sim_client/world/world.hpp"
#include "tests/server/control_test_support.hpp"
#include "tests/server/fake_transport.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::control {
namespace {

constexpr int kCycles = 10'000;
constexpr std::size_t kSweeps = 200;

void expect_allocation_free_cycles(core::PlannerKind kind) {
  const sim::World world = sim::load_world(FUZZYNAV_BARN_DIR "/world_001.txt");
  const sim::ObstacleMap map(world);
  sim::RangeSensor sensor(sim::make_beam_ring("ring32", 32, 2.0 * M_PI), 3);
  // Sweeps along the straight line from start to goal, prepared before counting.
  std::vector<transport::SonarSample> scans(kSweeps);
  std::vector<transport::PoseSample> poses(kSweeps);
  for (std::size_t i = 0; i < kSweeps; ++i) {
    const double f = static_cast<double>(i) / kSweeps;
    core::Pose2D p{world.start.x_m + f * (world.goal_m.x() - world.start.x_m),
                   world.start.y_m + f * (world.goal_m.y() - world.start.y_m),
                   world.start.theta_rad};
    scans[i] = server::testing::ring_sample("barn", i + 1, 1.0);
    scans[i].reading_count = 32;
    scans[i].received_count = 32;
    sensor.sense(map, p, std::span<core::RangeReading>(scans[i].readings.data(), 32));
    poses[i] = server::testing::pose_sample("barn", i + 1, p.x_m, p.y_m);
    poses[i].pose.theta_rad = p.theta_rad;
  }
  const config::LoadedConfig loaded = server::testing::shipped_config(kind);
  server::testing::FakeTransport transport(4);
  ControlLoop loop(loaded, transport);
  transport.send(server::testing::goal_sample("barn", world.goal_m.x(), world.goal_m.y()), 0);
  const std::int64_t period = loaded.config.loop.period_ns;
  CycleClock schedule(0, period, loaded.config.loop.budget_ns);

  std::uint64_t allocations = 0;
  for (int i = 0; i < kCycles; ++i) {
    const std::size_t k = static_cast<std::size_t>(i) % kSweeps;
    const std::int64_t wake = schedule.next_slot_ns() + 20'000;
    transport.send(scans[k], wake - 1'000'000);  // as the DDS listener would, off the count
    transport.send(poses[k], wake - 1'000'000);
    {
      const fuzzynav::testing::AllocationScope scope;
      loop.cycle(wake);
      (void)loop.complete_cycle(schedule, wake, wake + 200'000);
      allocations += scope.allocations();
    }
    transport.drain();  // the publisher thread's work, off the count
    LoopEvent event;
    while (loop.events().pop(event)) {  // the logger thread's work, off the count
    }
  }
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(loop.stats().cycles, static_cast<std::uint64_t>(kCycles));
  EXPECT_GE(transport.command_count[0], static_cast<std::size_t>(kCycles));
  EXPECT_GT(transport.status_count[0], 100U);
  EXPECT_EQ(loop.robot(0).invalid_samples, 0U);
  // Planned, not stopped: the inputs were real and fresh.
  EXPECT_NE(transport.last_command[0].state, transport::RobotState::kInvalidInput);
  EXPECT_NE(transport.last_command[0].state, transport::RobotState::kStale);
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

}  // namespace
}  // namespace fuzzynav::server::control
