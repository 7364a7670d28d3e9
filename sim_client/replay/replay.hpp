#pragma once
// fuzzynav-replay's core (issue 20): steps a planner through a recording's inputs with the
// recorded now_ns values, one planner state per robot, making the planner calls each cycle
// records (planner_calls: fresh state, reset, new goal, stopped, step), and compares the
// commands of the steps with the recorded ones.
//
// A robot whose first recorded cycle has neither a fresh state nor a reset started before the
// recording did (a file after a size or age rotation replayed alone): its planner state at
// the start is unknown, so it is replayed from a fresh state and its differences are counted
// apart (mid_run), not in `differing`. Replaying the files of a rotation in order continues
// every state from one file to the next. A robot some of whose cycles were dropped (the
// recorder's queue was full: dropped_before) is mid_run from there on.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/planner/planner.hpp"
#include "server/record/planner_cycle.hpp"

namespace fuzzynav::replay {

struct ReplayedCycle {
  std::size_t index = 0;  // in the recording (every robot's cycles in file order)
  std::string robot_id;
  std::int64_t now_ns = 0;
  core::Pose2D pose;
  core::Command recorded, replayed;
  core::PlannerStatus recorded_status = core::PlannerStatus::kNoGoal;
  core::PlannerStatus replayed_status = core::PlannerStatus::kNoGoal;
  bool mid_run = false;  // the robot's recording started mid-run (see above)
  // The command differs in any bit, or the status differs.
  [[nodiscard]] bool differs() const;
};

struct ReplayResult {
  std::vector<ReplayedCycle> cycles;            // the steps (cycles with kCallStep), compared
  std::size_t differing = 0;                    // of robots recorded from their start
  std::optional<std::size_t> first_divergence;  // index into cycles, among those
  std::size_t stops = 0;                        // cycles of a safe stop (planner.stopped)
  std::vector<std::string> mid_run_robots;
  std::size_t differing_mid_run = 0;
  double max_abs_delta_linear = 0.0;   // over every cycle, m/s
  double max_abs_delta_angular = 0.0;  // rad/s
  std::size_t robots = 0;
};

// One file's cycles and the planner of its configuration.
struct ReplayPart {
  const std::vector<record::PlannerCycle>* cycles = nullptr;
  const core::Planner* planner = nullptr;
};
// The parts in order, every robot's planner state carried from one part to the next (a
// configuration swap records kCallFreshState, so a state never outlives its planner).
ReplayResult replay(const std::vector<ReplayPart>& parts);
ReplayResult replay(const std::vector<record::PlannerCycle>& recording,
                    const core::Planner& planner);

// "cycle 12 (robot1, now_ns 1200000000): recorded linear ... replayed ..." with every value in
// decimal (17 digits) and C hex float.
std::string describe_divergence(const ReplayedCycle& c);

// A Markdown summary of how the replayed commands differ from the recorded ones.
void write_markdown(std::ostream& out, const std::string& file, const std::string& config_label,
                    const ReplayResult& r);
// Both command traces over time (linear and angular, recorded and replayed) and the robot's
// recorded path.
void write_svg(std::ostream& out, const std::string& file, const ReplayResult& r);

}  // namespace fuzzynav::replay
