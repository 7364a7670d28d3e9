#pragma once
// fuzzynav-replay's core (issue 20): steps a planner through a recording's inputs with the
// recorded now_ns values, one planner state per robot (fresh, as fuzzynav-sim's in-process link
// starts an episode), and compares the commands with the recorded ones.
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
  // The command differs in any bit, or the status differs.
  [[nodiscard]] bool differs() const;
};

struct ReplayResult {
  std::vector<ReplayedCycle> cycles;
  std::size_t differing = 0;
  std::optional<std::size_t> first_divergence;  // index into cycles
  double max_abs_delta_linear = 0.0;            // over every cycle, m/s
  double max_abs_delta_angular = 0.0;           // rad/s
  std::size_t robots = 0;
};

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
