// In-process link: the planner is called directly, in lockstep with the simulation clock.
#include <memory>

#include "sim_client/link/link.hpp"

namespace fuzzynav::sim {
namespace {

class InprocLink final : public PlannerLink {
 public:
  explicit InprocLink(const core::Planner& planner)
      : planner_(planner), state_(planner.make_state()) {}

  void start(const EpisodeSetup& setup) override {
    planner_.reset(*state_);
    limits_ = setup.limits;
  }

  LinkCommand exchange(const SensorFrame& frame, const RobotSnapshot& robot, const core::Goal& goal,
                       std::int64_t sim_time_ns) override {
    core::PlannerInput input;
    input.readings = frame.readings;
    input.pose = robot.pose;
    input.linear_mps = robot.linear_mps;
    input.angular_radps = robot.angular_radps;
    input.goal = goal;
    input.limits = limits_;
    const core::PlannerOutput out = planner_.step(input, *state_, sim_time_ns);
    LinkCommand cmd;
    cmd.command = out.command;
    cmd.status = out.status;
    cmd.mode = out.diag.mode;
    cmd.max_danger = out.diag.max_danger;
    cmd.goal_attention = out.diag.goal_attention;
    cmd.trap_events = out.diag.trap_events;
    cmd.received = true;
    return cmd;
  }

  [[nodiscard]] std::string_view name() const noexcept override { return "inproc"; }

 private:
  const core::Planner& planner_;
  std::unique_ptr<core::PlannerState> state_;  // one robot's, made by planner_
  core::RobotLimits limits_;
};

}  // namespace

std::unique_ptr<PlannerLink> make_inproc_link(const core::Planner& planner) {
  return std::make_unique<InprocLink>(planner);
}

}  // namespace fuzzynav::sim
