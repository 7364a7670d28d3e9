#include "core/planner/local_planner.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/angle.hpp"
#include "core/planner/navigator.hpp"
#include "core/planner/trap_escape.hpp"

namespace fuzzynav::core {

std::string_view to_string(PlannerStatus s) noexcept {
  switch (s) {
    case PlannerStatus::kOk:
      return "ok";
    case PlannerStatus::kGoalReached:
      return "goal_reached";
    case PlannerStatus::kNoGoal:
      return "no_goal";
    case PlannerStatus::kInvalidInput:
      return "invalid_input";
    case PlannerStatus::kStaleInput:
      return "stale_input";
    case PlannerStatus::kNoRuleFired:
      return "no_rule_fired";
    case PlannerStatus::kTrapped:
      return "trapped";
    case PlannerStatus::kNoPath:
      return "no_path";
  }
  return "unknown";
}

std::string_view to_string(PlannerMode m) noexcept {
  switch (m) {
    case PlannerMode::kGoalSeeking:
      return "goal_seeking";
    case PlannerMode::kAvoiding:
      return "avoiding";
    case PlannerMode::kEscaping:
      return "escaping";
    case PlannerMode::kStopped:
      return "stopped";
  }
  return "unknown";
}

namespace {

bool pose_valid(const Pose2D& p) noexcept {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad);
}

// Below this braking speed fraction the way ahead counts as blocked.
constexpr double kBlockedSpeedFraction = 0.05;
constexpr double kBlockedMinSteering = 0.6;
// mode navigator: a blocked spell ends when the governor allows this much again.
constexpr double kUnblockedSpeedFraction = 0.5;

// Blocked ahead, a balanced steering would leave the robot standing still (a deadlock the
// planners' own rules cannot see): turn decisively, keeping the current turn direction,
// else the requested one, else towards the side with more room.
double blocked_turn(double steering, const Perception& perception,
                    const LocalState& state) noexcept {
  double sign = 0.0;
  if (std::abs(state.last_command.angular_radps) > 1e-3) {
    sign = state.last_command.angular_radps > 0.0 ? 1.0 : -1.0;
  } else if (std::abs(steering) > 0.1) {
    sign = steering > 0.0 ? 1.0 : -1.0;
  } else {
    double left = 0.0;
    double right = 0.0;
    for (const ObstaclePoint& o : perception.obstacles()) {
      (o.angle_rad >= 0.0 ? left : right) += 1.0 / std::max(o.clearance_m, 0.05);
    }
    sign = left <= right ? 1.0 : -1.0;  // fewer / farther points on the left: turn left
  }
  return sign * std::max(std::abs(steering), kBlockedMinSteering);
}

// mode navigator, blocked: towards the subgoal first (a gap is entered straight), for up to
// blocked_turn_to_way_s of the spell, unless the robot already faces it within
// blocked_aligned_rad; then away, as blocked_turn does in the other modes (it keeps turning
// the way the robot turns, so a turn towards the subgoal that did not free the way goes on
// past it).
double navigator_blocked_turn(double steering, const Perception& perception, LocalState& state,
                              const NavigatorParams& params, std::int64_t now_ns) noexcept {
  if (state.blocked_since_ns < 0) state.blocked_since_ns = now_ns;
  const double blocked_s =
      (static_cast<double>(now_ns) - static_cast<double>(state.blocked_since_ns)) * 1e-9;
  if (blocked_s >= 0.0 && blocked_s < params.blocked_turn_to_way_s &&
      std::abs(perception.goal_angle_rad) > params.blocked_aligned_rad) {
    return (perception.goal_angle_rad > 0.0 ? 1.0 : -1.0) *
           std::max(std::abs(steering), params.blocked_turn_steering);
  }
  return blocked_turn(steering, perception, state);
}

// A stop is immediate (the robot's own controller ramps it): no acceleration limit applies.
PlannerOutput stop(PlannerOutput out, PlannerStatus status, LocalState& state,
                   std::int64_t now_ns) noexcept {
  out.command = Command{};
  out.status = status;
  out.diag.mode = PlannerMode::kStopped;
  out.diag.trap_events = state.trap_events;
  state.last_command = out.command;
  state.last_step_ns = now_ns;
  return out;
}

}  // namespace

LocalState::LocalState(const LocalPlanner& maker) noexcept : PlannerState(maker) {}

LocalState::~LocalState() = default;

std::unique_ptr<LocalState> LocalPlanner::make_local_state() const {
  return std::unique_ptr<LocalState>(new LocalState(*this));
}

std::unique_ptr<PlannerState> LocalPlanner::make_state() const {
  std::unique_ptr<LocalState> state = make_local_state();
  if (config_.mode == TrapMode::kNavigator) {
    state->navigation = std::make_unique<NavigationState>();
  }
  return state;
}

void LocalPlanner::new_goal(PlannerState& state, const Goal& /*goal*/,
                            std::int64_t now_ns) const noexcept {
  if (auto* s = own<LocalState>(state)) {
    s->best_goal_distance_m = 1e300;
    s->best_progress_ns = now_ns;
  }
}

void LocalPlanner::stopped(PlannerState& state) const noexcept {
  if (auto* s = own<LocalState>(state)) s->last_command = {};
}

void LocalPlanner::reset(PlannerState& state) const noexcept {
  auto* s = own<LocalState>(state);
  if (s == nullptr) return;
  static_cast<LocalMemory&>(*s) = LocalMemory{};
  if (s->navigation != nullptr) s->navigation->reset();
  reset_local(*s);
}

std::size_t LocalPlanner::occupied_cells(const PlannerState& state, std::span<MapCell> out,
                                         float& resolution_m) const noexcept {
  resolution_m = 0.0F;
  const auto* s = own<LocalState>(state);
  if (s == nullptr || s->navigation == nullptr || !s->navigation->memory.initialised()) return 0;
  resolution_m = static_cast<float>(s->navigation->memory.resolution_m());
  return s->navigation->memory.occupied_cells(out);
}

MotionRequest LocalPlanner::escape_request(Perception& perception, const PlannerInput& input,
                                           LocalState& state) const noexcept {
  if (config_.trap.behaviour == EscapeBehaviour::kSideGoal) {
    // The planner's own avoidance, towards the goal turned away to the escape side (+1 keeps
    // the obstacle on the left: turn the goal right). Its diagnostics stay the real goal's.
    const double s = state.escape_side >= 0 ? 1.0 : -1.0;
    const double a =
        geometry::normalize_angle(perception.goal_angle_rad - s * config_.trap.side_goal_angle_rad);
    perception.goal_angle_rad = a;
    perception.goal_m = {perception.goal_distance_m * std::cos(a),
                         perception.goal_distance_m * std::sin(a)};
    Diagnostics scratch;
    const PlanResult side = plan(perception, input, state, scratch);
    if (side.fired) return side.request;
  }
  return follow_boundary(perception, state, config_.trap, config_.command);
}

PlannerOutput LocalPlanner::step(const PlannerInput& input, PlannerState& any_state,
                                 std::int64_t now_ns) const noexcept {
  PlannerOutput out;
  auto* own_state = own<LocalState>(any_state);
  if (own_state == nullptr) {  // another planner's memory: refused, and left as it is
    out.command = Command{};
    out.status = PlannerStatus::kInvalidInput;
    out.diag.mode = PlannerMode::kStopped;
    return out;
  }
  LocalState& state = *own_state;
  if (input.inputs_stale) return stop(out, PlannerStatus::kStaleInput, state, now_ns);
  if (!pose_valid(input.pose) || !limits_valid(input.limits)) {
    return stop(out, PlannerStatus::kInvalidInput, state, now_ns);
  }
  if (!input.goal.active) {
    reset_trap(state, now_ns);
    return stop(out, PlannerStatus::kNoGoal, state, now_ns);
  }
  if (!std::isfinite(input.goal.x_m) || !std::isfinite(input.goal.y_m) ||
      !std::isfinite(input.goal.tolerance_m)) {
    return stop(out, PlannerStatus::kInvalidInput, state, now_ns);
  }

  Perception perception;
  perceive(input, state.bearings, perception);
  out.diag.point_count = perception.reading_count;
  out.diag.invalid_readings = perception.invalid_readings;
  out.diag.goal_distance_m = perception.goal_distance_m;
  if (perception.goal_distance_m <= input.goal.tolerance_m) {
    reset_trap(state, now_ns);
    return stop(out, PlannerStatus::kGoalReached, state, now_ns);
  }
  if (perception.usable_readings == 0) {
    return stop(out, PlannerStatus::kInvalidInput, state, now_ns);
  }

  const double dt_s = step_dt_s(state, now_ns, config_.command);
  const double goal_distance_m = perception.goal_distance_m;  // the real goal's, for slow-down
  NavigationResult navigation;
  if (config_.mode == TrapMode::kNavigator) {
    if (state.navigation == nullptr) return stop(out, PlannerStatus::kInvalidInput, state, now_ns);
    const std::size_t scan_points = perception.point_count;
    navigation = navigate(config_.navigator, input, perception, *state.navigation, now_ns,
                          state.last_step_ns < 0 ? 0.0 : dt_s);
    out.diag.memory_points = static_cast<std::uint16_t>(perception.point_count - scan_points);
    out.diag.searches = state.navigation->searches;
    if (navigation.no_path) {
      if (!navigation.look_around) return stop(out, PlannerStatus::kNoPath, state, now_ns);
      out.status = PlannerStatus::kNoPath;
      // Turning in place; the stop of the forward motion is immediate, as for any stop.
      out.command = map_command(MotionRequest{0.5, 0.0}, input, state, config_.command,
                                goal_distance_m, dt_s);
      out.command.linear_mps = 0.0;
      out.diag.mode = PlannerMode::kStopped;
      state.last_command = out.command;
      state.last_step_ns = now_ns;
      return out;
    }
    if (navigation.have_subgoal) {  // the goal unit seeks the subgoal
      const geometry::Pose pose{{input.pose.x_m, input.pose.y_m}, input.pose.theta_rad};
      perception.goal_m = geometry::world_to_robot(pose, navigation.subgoal_m);
      perception.goal_distance_m = perception.goal_m.norm();
      perception.goal_angle_rad = geometry::bearing_of(perception.goal_m);
      out.diag.has_subgoal = true;
      out.diag.subgoal_x_m = navigation.subgoal_m.x();
      out.diag.subgoal_y_m = navigation.subgoal_m.y();
    }
  }
  PlanResult plan_result = plan(perception, input, state, out.diag);
  if (!plan_result.fired) return stop(out, PlannerStatus::kNoRuleFired, state, now_ns);
  if (config_.mode == TrapMode::kNavigator && navigation.have_subgoal) {
    // Speed from the clearance along the way to the subgoal (the memory sees to the sides and
    // behind, where the scan's danger alone does not): full speed with speed_clearance_m to
    // spare, never below the fuzzy rule's own speed.
    const double way =
        std::clamp(navigation.way_clearance_m / config_.navigator.speed_clearance_m, 0.0, 1.0);
    plan_result.request.speed_fraction = std::max(plan_result.request.speed_fraction, way);
  }

  out.status = PlannerStatus::kOk;
  if (config_.mode == TrapMode::kEscape &&
      update_trap(perception, input, state, config_.trap, config_.fuzzy.barrier_margin_m, now_ns,
                  dt_s)) {
    plan_result.request = escape_request(perception, input, state);
    plan_result.mode = PlannerMode::kEscaping;
    out.status = PlannerStatus::kTrapped;
  }
  CommandParams braking_params = config_.command;
  if (config_.mode == TrapMode::kNavigator) {
    braking_params.side_margin_m = config_.navigator.side_margin_m;
    braking_params.beam_side_margin_m = config_.navigator.beam_side_margin_m;
    braking_params.memory_side_margin_m = config_.navigator.memory_side_margin_m;
  }
  const double braking = braking_speed_fraction(perception, input.limits, braking_params);
  plan_result.request.speed_fraction = std::min(plan_result.request.speed_fraction, braking);
  if (braking < kBlockedSpeedFraction) {
    plan_result.request.steering =
        config_.mode == TrapMode::kNavigator && navigation.have_subgoal
            ? navigator_blocked_turn(plan_result.request.steering, perception, state,
                                     config_.navigator, now_ns)
            : blocked_turn(plan_result.request.steering, perception, state);
  } else if (braking >= kUnblockedSpeedFraction) {
    state.blocked_since_ns = -1;
  }
  out.command =
      map_command(plan_result.request, input, state, config_.command, goal_distance_m, dt_s);
  // The disc sweeps an arc, not the straight band: cap the speed along the arc it turns on
  // (the turn rate stays, so the robot can still turn away; a disc turning in place is safe).
  const auto cap_on_arc = [&](Command& c) {
    if (c.linear_mps <= 0.0) return;
    const double fraction = arc_braking_speed_fraction(perception, input.limits, braking_params,
                                                       c.angular_radps / c.linear_mps);
    c.linear_mps = std::min(c.linear_mps, fraction * input.limits.max_linear_mps);
  };
  if (config_.mode == TrapMode::kNavigator) cap_on_arc(out.command);
  if (config_.mode == TrapMode::kNavigator) {
    // Moving obstacles: the nearest command that lets them pass (slower, a stop, or turning
    // harder) instead of driving into where one will be.
    const geometry::Pose pose{{input.pose.x_m, input.pose.y_m}, input.pose.theta_rad};
    const bool first = state.last_step_ns < 0;
    const Command reference =
        first ? Command{input.linear_mps, input.angular_radps, 0.0} : state.last_command;
    const Command avoiding = state.navigation->movers.avoid(
        pose, out.command, reference, dt_s, input.limits, perception,
        std::span<const std::uint8_t>(state.navigation->moving.data(),
                                      std::min(input.readings.size(), kMaxReadings)),
        moving_params(config_.navigator));
    if (avoiding.linear_mps != out.command.linear_mps ||
        avoiding.angular_radps != out.command.angular_radps) {
      out.command = avoiding;
      cap_on_arc(out.command);  // the still obstacles' governor, on the new arc
    }
  }
  out.diag.mode = plan_result.mode;
  out.diag.trap_events = state.trap_events;
  state.last_command = out.command;
  state.last_step_ns = now_ns;
  return out;
}

}  // namespace fuzzynav::core
