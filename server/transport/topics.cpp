#include "server/transport/topics.hpp"

#include "server/transport/samples.hpp"

namespace fuzzynav::server::transport {

std::string_view to_string(RobotState s) noexcept {
  switch (s) {
    case RobotState::kWaiting:
      return "waiting";
    case RobotState::kActive:
      return "active";
    case RobotState::kGoalReached:
      return "goal_reached";
    case RobotState::kNoGoal:
      return "no_goal";
    case RobotState::kStale:
      return "stale";
    case RobotState::kInvalidInput:
      return "invalid_input";
    case RobotState::kOverrunStop:
      return "overrun_stop";
    case RobotState::kShutdown:
      return "shutdown";
  }
  return "unknown";
}

std::string_view to_string(Role r) noexcept {
  switch (r) {
    case Role::kService:
      return "service";
    case Role::kRobot:
      return "robot";
    case Role::kOperator:
      return "operator";
    case Role::kViewer:
      return "viewer";
  }
  return "unknown";
}

std::string_view to_string(Topic t) noexcept {
  switch (t) {
    case Topic::kSonar:
      return "sonar";
    case Topic::kPose:
      return "pose";
    case Topic::kGoal:
      return "goal";
    case Topic::kCommand:
      return "cmd";
    case Topic::kStatus:
      return "status";
    case Topic::kDebug:
      return "planner_debug";
  }
  return "unknown";
}

bool publishes(Role role, Topic topic) noexcept {
  switch (role) {
    case Role::kService:
      return topic == Topic::kCommand || topic == Topic::kStatus || topic == Topic::kDebug;
    case Role::kRobot:
      return topic == Topic::kSonar || topic == Topic::kPose || topic == Topic::kGoal;
    case Role::kOperator:
      return topic == Topic::kGoal;
    case Role::kViewer:
      return false;
  }
  return false;
}

bool subscribes(Role role, Topic topic) noexcept {
  switch (role) {
    case Role::kService:
      return topic == Topic::kSonar || topic == Topic::kPose || topic == Topic::kGoal;
    case Role::kRobot:
      return topic == Topic::kCommand;
    case Role::kOperator:
      return topic == Topic::kStatus;
    case Role::kViewer:
      return true;
  }
  return false;
}

bool debug_enums_from_wire(std::uint8_t planner_status, std::uint8_t planner_mode,
                           std::uint8_t robot_state, DebugSample& s) noexcept {
  if (planner_status > static_cast<std::uint8_t>(core::PlannerStatus::kNoPath) ||
      planner_mode > static_cast<std::uint8_t>(core::PlannerMode::kStopped) ||
      robot_state > static_cast<std::uint8_t>(RobotState::kShutdown)) {
    return false;
  }
  s.planner_status = static_cast<core::PlannerStatus>(planner_status);
  s.planner_mode = static_cast<core::PlannerMode>(planner_mode);
  s.state = static_cast<RobotState>(robot_state);
  return true;
}

}  // namespace fuzzynav::server::transport
