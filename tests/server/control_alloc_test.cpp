// The cycle path allocates nothing: 10,000 cycles on real inputs (sonar sweeps of a robot
// driving through a BARN world, pose, goal), statuses included, counted on the control thread.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <vector>

#include "core/planner/planner_factory.hpp"
#include "core/util/temp_folder.hpp"
#include "server/control/control_loop.hpp"
#include "server/record/planner_cycle.hpp"
#include "server/record/recorded_config.hpp"
#include "server/record/recorder.hpp"
#include "sim_client/replay/replay.hpp"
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

// --- recording (issue 20) ----------------------------------------------------------------

using TempFolder = util::TempFolder;

// Every recording of the folder, in name (= time) order, read back.
std::vector<record::RecordedCycles> read_folder(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".mcap") {
      names.push_back(e.path().string());
    }
  }
  std::sort(names.begin(), names.end());
  std::vector<record::RecordedCycles> files;
  for (const std::string& n : names) {
    files.push_back(record::read_planner_cycles(n));
  }
  return files;
}

// What fuzzynav-replay does with the files of a rotation: a planner per configuration, rebuilt
// from the file's metadata, every state carried across files.
struct Replayed {
  replay::ReplayResult result;
  std::size_t cycles_in_files = 0;
  std::size_t new_goals = 0;
  std::size_t fresh_states = 0;
};
Replayed replay_folder(const std::string& dir, const std::string& work) {
  Replayed out;
  const std::vector<record::RecordedCycles> files = read_folder(dir);
  std::vector<std::unique_ptr<core::Planner>> planners;
  std::vector<replay::ReplayPart> parts;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (k == 0 || files[k].config != files[k - 1].config) {
      record::RebuildOptions opts;
      opts.work_dir = work;
      planners.push_back(core::make_planner(record::rebuild_planner_config(files[k].config, opts)));
    }
    parts.push_back({&files[k].cycles, planners.back().get()});
    out.cycles_in_files += files[k].cycles.size();
    for (const record::PlannerCycle& c : files[k].cycles) {
      out.new_goals += (c.planner_calls & record::kCallNewGoal) != 0 ? 1 : 0;
      out.fresh_states += (c.planner_calls & record::kCallFreshState) != 0 ? 1 : 0;
    }
  }
  out.result = replay::replay(parts);
  return out;
}

// 10,000 cycles with every cycle recorded: a stand-still with a new goal, a 1 s sensor gap
// (stale: safe stops, planner.stopped) and three reloads (APF -> fuzzy -> VFH+ -> APF) on the way.
// The control thread allocates nothing, no cycle is dropped, and the files replay bit for bit
// through planners rebuilt from the recorded configurations.
TEST(ControlLoopRecording, EveryCycleRecordedAllocatesNothingAndReplaysBitForBit) {
  const BarnDrive drive;
  const TempFolder dir;
  const TempFolder work;
  const config::LoadedConfig apf = server::testing::shipped_config(core::PlannerKind::kApf);
  // The fuzzy planner in mode escape: its stall timer (trap.stall_time_s) is what new_goal
  // restarts, so a replay that skipped the call would diverge.
  config::LoadedConfig fuzzy = server::testing::shipped_config(core::PlannerKind::kFuzzy);
  fuzzy.config.planner.mode = core::TrapMode::kEscape;
  fuzzy.planner = core::make_planner(fuzzy.config.planner);
  const config::LoadedConfig vfh = server::testing::shipped_config(core::PlannerKind::kVfh);
  const config::LoadedConfig* order[] = {&fuzzy, &vfh, &apf};
  // The robot stands where its scan sees the nearest boundary (> 0.5 m away): a stall there
  // makes the escape mode follow it.
  std::size_t wall = 0;
  double nearest = 1e9;
  for (std::size_t k = 0; k < kSweeps; ++k) {
    double m = 1e9;
    for (std::size_t j = 0; j < drive.scans[k].reading_count; ++j) {
      m = std::min(m, drive.scans[k].readings[j].range_m);
    }
    if (m > 0.5 && m < nearest) {
      nearest = m;
      wall = k;
    }
  }
  record::RecorderOptions o;
  o.directory = dir.path();
  o.queue_bytes = std::size_t{64} << 20;  // the writer may lag this single-threaded drive
  record::Recorder recorder(o, record::planner_config_metadata(apf.config.planner));
  server::testing::ServicePorts ports(4);
  ControlLoop loop(apf, ports.inbox, ports.outbox);
  loop.set_recorder(&recorder);
  ports.send(drive.goal(), 0);

  const config::LoopConfig& timing = apf.config.loop;
  CycleClock schedule(0, timing.period_ns, timing.budget_ns);
  std::uint64_t allocations = 0;
  std::size_t next = 0;
  std::uint32_t generation = 0;
  for (int i = 0; i < kCycles; ++i) {
    if (i % 3000 == 2999 && next < std::size(order)) {  // the reload thread, off the count
      (void)loop.take_retired();
      recorder.set_config(++generation,
                          record::planner_config_metadata(order[next]->config.planner));
      ASSERT_TRUE(loop.offer_config(order[next++]));
    }
    // The robot stands still for 30 s from cycle 4,000 (the planner's 15 s stall timer runs:
    // a trap escape), and gets a new goal after 10 s, which restarts that timer.
    const bool standing = i >= 4000 && i < 4600;
    const std::size_t k = standing ? wall : static_cast<std::size_t>(i) % kSweeps;
    const std::int64_t wake = schedule.next_slot_ns() + 20'000;
    if (i == 4200) {
      transport::GoalSample g = drive.goal();
      g.goal.x_m -= 1.0;
      ports.send(g, wake - 1'000'000);
    }
    if (i < 6000 || i >= 6020) {  // 20 periods (1 s) without input: stale, safe stops
      transport::SonarSample scan = drive.scans[k];
      transport::PoseSample pose = drive.poses[k];
      scan.seq = pose.seq = static_cast<std::uint64_t>(i) + 1;  // fresh samples
      ports.send(scan, wake - 1'000'000);
      ports.send(pose, wake - 1'000'000);
    }
    {
      const fuzzynav::testing::AllocationScope scope;
      loop.cycle(wake);
      (void)loop.complete_cycle(schedule, wake, wake + 200'000);
      allocations += scope.allocations();
    }
    ports.drain();
    LoopEvent event;
    while (loop.events().pop(event)) {
    }
  }
  recorder.stop();
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(loop.stats().config_swaps, 3U);
  EXPECT_EQ(loop.stats().records_dropped, 0U);
  EXPECT_EQ(loop.robot(0).records_dropped, 0U);
  const record::RecorderStats rs = recorder.stats();
  EXPECT_EQ(rs.cycles_written, static_cast<std::uint64_t>(kCycles));
  EXPECT_EQ(rs.cycles_lost, 0U);
  EXPECT_EQ(rs.files_opened, 4U);  // one per configuration

  const Replayed r = replay_folder(dir.path(), work.path());
  EXPECT_EQ(r.cycles_in_files, static_cast<std::size_t>(kCycles));
  EXPECT_EQ(r.new_goals, 2U);     // the first goal and the one at cycle 4,200
  EXPECT_EQ(r.fresh_states, 3U);  // one per swap
  EXPECT_GE(r.result.stops, 9U);  // the gap: stale after 0.5 s, until the inputs come back
  EXPECT_EQ(r.result.cycles.size() + r.result.stops, static_cast<std::size_t>(kCycles));
  EXPECT_TRUE(r.result.mid_run_robots.empty());
  EXPECT_EQ(r.result.differing, 0U);
  if (r.result.first_divergence) {
    ADD_FAILURE() << replay::describe_divergence(r.result.cycles[*r.result.first_divergence]);
  }
}

// A recorder that cannot keep up (a queue of 16 kB: three frames) drops cycles, never waits: the
// drops are counted in the robot's status and the loop's counters, and a replay sets the robot
// apart from the first drop on (its state is unknown from there).
TEST(ControlLoopRecording, AFullQueueDropsCyclesAndTheStatusCountsThem) {
  const BarnDrive drive;
  const TempFolder dir;
  const TempFolder work;
  const config::LoadedConfig loaded = server::testing::shipped_config(core::PlannerKind::kFuzzy);
  record::RecorderOptions o;
  o.directory = dir.path();
  o.queue_bytes = 16384;
  record::Recorder recorder(o, record::planner_config_metadata(loaded.config.planner));
  server::testing::ServicePorts ports(4);
  ControlLoop loop(loaded, ports.inbox, ports.outbox);
  loop.set_recorder(&recorder);
  ports.send(drive.goal(), 0);
  const std::uint64_t allocations =
      counted_cycles(loop, ports, drive, loaded.config.loop, 2000, [](int) {});
  recorder.stop();
  EXPECT_EQ(allocations, 0U);
  const std::uint64_t dropped = loop.stats().records_dropped;
  EXPECT_GT(dropped, 0U);
  EXPECT_EQ(loop.robot(0).records_dropped, dropped);
  EXPECT_EQ(recorder.stats().cycles_written + dropped, 2000U);
  // The last status, at most a status period old, counts the drops up to its cycle.
  EXPECT_GT(ports.writer.last_status[0].records_dropped, 0U);
  EXPECT_LE(ports.writer.last_status[0].records_dropped, dropped);
  const Replayed r = replay_folder(dir.path(), work.path());
  EXPECT_EQ(r.cycles_in_files, 2000U - dropped);
  ASSERT_EQ(r.result.mid_run_robots.size(), 1U);
  EXPECT_EQ(r.result.mid_run_robots[0], "barn");
}

}  // namespace
}  // namespace fuzzynav::server::control
