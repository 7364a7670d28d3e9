#pragma once
// fuzzynav-sim's DDS link (robot role): the simulated robot talks to fuzzynavd exactly as a
// real one would. Per exchange it publishes one sonar scan and one pose (the episode loop runs
// in real time at its control period, so these are the configured rates), then applies the
// newest command that has arrived: it waits briefly for the command echoing this scan, and
// otherwise uses the latest one (commands are applied as they arrive, never queued).
#include <cstdint>
#include <memory>

#include "server/transport/transport.hpp"
#include "sim_client/link/link.hpp"

namespace fuzzynav::sim {

class DdsLink final : public PlannerLink {
 public:
  explicit DdsLink(DdsLinkOptions options);
  ~DdsLink() override;
  DdsLink(const DdsLink&) = delete;
  DdsLink& operator=(const DdsLink&) = delete;

  // Starts the transport (first episode), waits for the daemon's endpoints, publishes the goal
  // unless --no-goal. Throws std::runtime_error when no daemon is discovered in time.
  void start(const EpisodeSetup& setup) override;
  LinkCommand exchange(const SensorFrame& frame, const RobotSnapshot& robot, const core::Goal& goal,
                       std::int64_t sim_time_ns) override;
  // Cancels the goal it published (the daemon then commands a stop).
  void finish() noexcept override;
  [[nodiscard]] std::optional<CommandStream> command_stream() const noexcept override;
  [[nodiscard]] bool real_time() const noexcept override { return true; }
  [[nodiscard]] std::string_view name() const noexcept override { return "dds"; }

 private:
  void publish_goal(const core::Goal& goal, bool active);
  [[nodiscard]] LinkCommand newest_command(std::int64_t now_ns);
  [[nodiscard]] LinkCommand newest_received(std::int64_t now_ns);

  DdsLinkOptions options_;
  std::unique_ptr<server::transport::Transport> transport_;
  server::transport::SonarSample scan_;  // reused: 16 kB
  std::uint64_t seq_ = 0;
  std::uint64_t goal_seq_ = 0;
  core::Goal goal_;
  bool goal_published_ = false;
  // ROS 2 profile: goal_pose is volatile, so a goal written while the daemon's reader is still
  // matching can be lost; it is sent again every kGoalRepeat until the robot is commanded to
  // move (the daemon commands zero without a goal).
  bool goal_acted_on_ = false;
  std::int64_t goal_sent_ns_ = 0;
};

}  // namespace fuzzynav::sim
