#include "server/fastdds/wire.hpp"

#include <algorithm>
#include <cstdint>

namespace fuzzynav::server::fastdds {

static_assert(msg::kMaxReadings == core::kMaxReadings);

namespace {
template <class Out, class In>
void assign(Out& out, const In& in) {
  out.assign({in.c_str(), in.size()});
}
}  // namespace

void to_wire(const transport::SonarSample& s, msg::SonarScan& m) {
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  auto& out = m.readings();
  out.resize(std::min<std::size_t>(s.reading_count, core::kMaxReadings));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const core::RangeReading& r = s.readings[i];
    out[i].bearing_rad(r.bearing_rad);
    out[i].mount_x_m(r.mount_x_m);
    out[i].mount_y_m(r.mount_y_m);
    out[i].range_m(r.range_m);
    out[i].min_range_m(r.min_range_m);
    out[i].max_range_m(r.max_range_m);
    out[i].cone_width_rad(r.cone_width_rad);
    out[i].valid(r.valid);
  }
}

void to_wire(const transport::PoseSample& s, msg::Pose2D& m) {
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.x_m(s.pose.x_m);
  m.y_m(s.pose.y_m);
  m.theta_rad(s.pose.theta_rad);
  m.linear_mps(s.linear_mps);
  m.angular_radps(s.angular_radps);
}

void to_wire(const transport::GoalSample& s, msg::Goal& m) {
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.x_m(s.goal.x_m);
  m.y_m(s.goal.y_m);
  m.tolerance_m(s.goal.tolerance_m);
  m.active(s.goal.active);
}

void to_wire(const transport::CommandSample& s, msg::SteeringCommand& m) {
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.linear_mps(s.command.linear_mps);
  m.angular_radps(s.command.angular_radps);
  m.steering(s.command.steering);
  m.sonar_seq(s.sonar_seq);
  m.sonar_stamp_ns(s.sonar_stamp_ns);
  m.pose_seq(s.pose_seq);
  m.pose_stamp_ns(s.pose_stamp_ns);
  m.planner_status(static_cast<std::uint8_t>(s.planner_status));
  m.robot_state(static_cast<std::uint8_t>(s.state));
  m.safe_stop(s.safe_stop);
}

void to_wire(const transport::StatusSample& s, msg::PlannerStatus& m) {
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.state(s.state.c_str());
  m.planner_status(s.planner_status.c_str());
  m.planner_mode(s.planner_mode.c_str());
  m.goal_distance_m(s.goal_distance_m);
  m.goal_active(s.goal_active);
  m.sonar_stale(s.sonar_stale);
  m.pose_stale(s.pose_stale);
  m.cycles(s.cycles);
  m.overruns(s.overruns);
  m.skipped_slots(s.skipped_slots);
  m.invalid_samples(s.invalid_samples);
  m.stale_events(s.stale_events);
  m.deadline_missed(s.deadline_missed);
  m.liveliness_lost(s.liveliness_lost);
  m.commands(s.commands);
  m.records_dropped(s.records_dropped);
  m.compute_p50_us(s.compute.p50_us);
  m.compute_p99_us(s.compute.p99_us);
  m.compute_max_us(s.compute.max_us);
  m.lateness_p50_us(s.lateness.p50_us);
  m.lateness_p99_us(s.lateness.p99_us);
  m.lateness_max_us(s.lateness.max_us);
  m.latency_p50_us(s.latency.p50_us);
  m.latency_p99_us(s.latency.p99_us);
  m.latency_max_us(s.latency.max_us);
  m.last_error(s.last_error.c_str());
  m.service_name(s.service_name.c_str());
  m.ownership_strength(s.ownership_strength);
  m.goal_seq(s.goal_seq);
  m.goal_stamp_ns(s.goal_stamp_ns);
  m.goal_x_m(s.goal_x_m);
  m.goal_y_m(s.goal_y_m);
}

void to_wire(const transport::DebugSample& s, msg::PlannerDebug& m) {
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.cycle(s.cycle);
  m.x_m(s.pose.x_m);
  m.y_m(s.pose.y_m);
  m.theta_rad(s.pose.theta_rad);
  m.goal_x_m(s.goal.x_m);
  m.goal_y_m(s.goal.y_m);
  m.goal_tolerance_m(s.goal.tolerance_m);
  m.goal_active(s.goal.active);
  m.linear_mps(s.command.linear_mps);
  m.angular_radps(s.command.angular_radps);
  m.steering(s.command.steering);
  m.planner_status(static_cast<std::uint8_t>(s.planner_status));
  m.planner_mode(static_cast<std::uint8_t>(s.planner_mode));
  m.robot_state(static_cast<std::uint8_t>(s.state));
  m.goal_distance_m(s.goal_distance_m);
  m.max_danger(s.max_danger);
  m.goal_danger(s.goal_danger);
  m.goal_attention(s.goal_attention);
  m.has_subgoal(s.has_subgoal);
  m.subgoal_x_m(s.subgoal_x_m);
  m.subgoal_y_m(s.subgoal_y_m);
  m.searches(s.searches);
  m.trap_events(s.trap_events);
  m.memory_points(s.memory_points);
  m.lateness_us(s.lateness_us);
  m.compute_us(s.compute_us);
  m.memory_resolution_m(s.memory_resolution_m);
  auto& points = m.points();
  points.resize(std::min<std::size_t>(s.point_count, s.points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const transport::DebugPoint& p = s.points[i];
    points[i].bearing_rad(p.bearing_rad);
    points[i].range_m(p.range_m);
    points[i].mount_x_m(p.mount_x_m);
    points[i].mount_y_m(p.mount_y_m);
    points[i].max_range_m(p.max_range_m);
    points[i].cone_width_rad(p.cone_width_rad);
    points[i].danger(p.danger);
    points[i].steering(p.steering);
    points[i].valid(p.valid);
  }
  auto& memory = m.memory();
  memory.resize(std::min<std::size_t>(s.memory_count, s.memory.size()));
  for (std::size_t i = 0; i < memory.size(); ++i) {
    memory[i].x_m(s.memory[i].x_m);
    memory[i].y_m(s.memory[i].y_m);
  }
}

bool from_wire(const msg::SonarScan& m, transport::SonarSample& s) {
  s.robot_id.assign(robot_id_of(m.robot_id()));
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  const auto& in = m.readings();
  s.received_count = static_cast<std::uint32_t>(std::min<std::size_t>(in.size(), UINT32_MAX));
  s.reading_count = static_cast<std::uint32_t>(std::min(in.size(), core::kMaxReadings));
  for (std::size_t i = 0; i < s.reading_count; ++i) {
    core::RangeReading& r = s.readings[i];
    r.bearing_rad = in[i].bearing_rad();
    r.mount_x_m = in[i].mount_x_m();
    r.mount_y_m = in[i].mount_y_m();
    r.range_m = in[i].range_m();
    r.min_range_m = in[i].min_range_m();
    r.max_range_m = in[i].max_range_m();
    r.cone_width_rad = in[i].cone_width_rad();
    r.valid = in[i].valid();
  }
  return true;
}

bool from_wire(const msg::Pose2D& m, transport::PoseSample& s) {
  s.robot_id.assign(robot_id_of(m.robot_id()));
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  s.pose = {m.x_m(), m.y_m(), m.theta_rad()};
  s.linear_mps = m.linear_mps();
  s.angular_radps = m.angular_radps();
  return true;
}

bool from_wire(const msg::Goal& m, transport::GoalSample& s) {
  s.robot_id.assign(robot_id_of(m.robot_id()));
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  s.goal = {m.x_m(), m.y_m(), m.tolerance_m(), m.active()};
  return true;
}

bool from_wire(const msg::SteeringCommand& m, transport::CommandSample& s) {
  s.robot_id.assign(robot_id_of(m.robot_id()));
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  s.command = {m.linear_mps(), m.angular_radps(), m.steering()};
  s.sonar_seq = m.sonar_seq();
  s.sonar_stamp_ns = m.sonar_stamp_ns();
  s.pose_seq = m.pose_seq();
  s.pose_stamp_ns = m.pose_stamp_ns();
  s.planner_status = static_cast<core::PlannerStatus>(m.planner_status());
  s.state = static_cast<transport::RobotState>(m.robot_state());
  s.safe_stop = m.safe_stop();
  return true;
}

bool from_wire(const msg::PlannerStatus& m, transport::StatusSample& s) {
  s.robot_id.assign(robot_id_of(m.robot_id()));
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  assign(s.state, m.state());
  assign(s.planner_status, m.planner_status());
  assign(s.planner_mode, m.planner_mode());
  s.goal_distance_m = m.goal_distance_m();
  s.goal_active = m.goal_active();
  s.sonar_stale = m.sonar_stale();
  s.pose_stale = m.pose_stale();
  s.cycles = m.cycles();
  s.overruns = m.overruns();
  s.skipped_slots = m.skipped_slots();
  s.invalid_samples = m.invalid_samples();
  s.stale_events = m.stale_events();
  s.deadline_missed = m.deadline_missed();
  s.liveliness_lost = m.liveliness_lost();
  s.commands = m.commands();
  s.records_dropped = m.records_dropped();
  s.compute = {m.compute_p50_us(), m.compute_p99_us(), m.compute_max_us()};
  s.lateness = {m.lateness_p50_us(), m.lateness_p99_us(), m.lateness_max_us()};
  s.latency = {m.latency_p50_us(), m.latency_p99_us(), m.latency_max_us()};
  assign(s.last_error, m.last_error());
  assign(s.service_name, m.service_name());
  s.ownership_strength = m.ownership_strength();
  s.goal_seq = m.goal_seq();
  s.goal_stamp_ns = m.goal_stamp_ns();
  s.goal_x_m = m.goal_x_m();
  s.goal_y_m = m.goal_y_m();
  return true;
}

bool from_wire(const msg::PlannerDebug& m, transport::DebugSample& s) {
  if (!transport::debug_enums_from_wire(m.planner_status(), m.planner_mode(), m.robot_state(), s)) {
    return false;
  }
  s.robot_id.assign(robot_id_of(m.robot_id()));
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  s.cycle = m.cycle();
  s.pose = {m.x_m(), m.y_m(), m.theta_rad()};
  s.goal = {m.goal_x_m(), m.goal_y_m(), m.goal_tolerance_m(), m.goal_active()};
  s.command = {m.linear_mps(), m.angular_radps(), m.steering()};
  s.goal_distance_m = m.goal_distance_m();
  s.max_danger = m.max_danger();
  s.goal_danger = m.goal_danger();
  s.goal_attention = m.goal_attention();
  s.has_subgoal = m.has_subgoal();
  s.subgoal_x_m = m.subgoal_x_m();
  s.subgoal_y_m = m.subgoal_y_m();
  s.searches = m.searches();
  s.trap_events = m.trap_events();
  s.memory_points = m.memory_points();
  s.lateness_us = m.lateness_us();
  s.compute_us = m.compute_us();
  s.memory_resolution_m = m.memory_resolution_m();
  const auto& points = m.points();
  s.point_count = static_cast<std::uint32_t>(std::min(points.size(), s.points.size()));
  for (std::size_t i = 0; i < s.point_count; ++i) {
    s.points[i] = {points[i].bearing_rad(), points[i].range_m(),     points[i].mount_x_m(),
                   points[i].mount_y_m(),   points[i].max_range_m(), points[i].cone_width_rad(),
                   points[i].danger(),      points[i].steering(),    points[i].valid()};
  }
  const auto& memory = m.memory();
  s.memory_count = static_cast<std::uint32_t>(std::min(memory.size(), s.memory.size()));
  for (std::size_t i = 0; i < s.memory_count; ++i) {
    s.memory[i] = {memory[i].x_m(), memory[i].y_m()};
  }
  return true;
}

}  // namespace fuzzynav::server::fastdds
