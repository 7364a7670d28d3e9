#include "server/cyclonedds/wire.hpp"

#include <algorithm>
#include <cstdint>

namespace fuzzynav::server::cyclonedds {

namespace {
template <std::size_t N, class Fixed>
void copy_to(char (&out)[N], const Fixed& in) {
  static_assert(Fixed::kCapacity < N);
  std::memcpy(out, in.c_str(), in.size() + 1);
}
}  // namespace

void to_wire(const transport::SonarSample& s, SonarScanBuffer& buffer) {
  fuzzynav_msg_SonarScan& m = buffer.msg;
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.readings._length = std::min<std::uint32_t>(s.reading_count, core::kMaxReadings);
  for (std::size_t i = 0; i < m.readings._length; ++i) {
    const core::RangeReading& r = s.readings[i];
    m.readings._buffer[i] = {r.bearing_rad, r.mount_x_m,   r.mount_y_m,      r.range_m,
                             r.min_range_m, r.max_range_m, r.cone_width_rad, r.valid};
  }
}

void to_wire(const transport::PoseSample& s, fuzzynav_msg_Pose2D& m) {
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.x_m = s.pose.x_m;
  m.y_m = s.pose.y_m;
  m.theta_rad = s.pose.theta_rad;
  m.linear_mps = s.linear_mps;
  m.angular_radps = s.angular_radps;
}

void to_wire(const transport::GoalSample& s, fuzzynav_msg_Goal& m) {
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.x_m = s.goal.x_m;
  m.y_m = s.goal.y_m;
  m.tolerance_m = s.goal.tolerance_m;
  m.active = s.goal.active;
}

void to_wire(const transport::CommandSample& s, fuzzynav_msg_SteeringCommand& m) {
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.linear_mps = s.command.linear_mps;
  m.angular_radps = s.command.angular_radps;
  m.steering = s.command.steering;
  m.sonar_seq = s.sonar_seq;
  m.sonar_stamp_ns = s.sonar_stamp_ns;
  m.pose_seq = s.pose_seq;
  m.pose_stamp_ns = s.pose_stamp_ns;
  m.planner_status = static_cast<std::uint8_t>(s.planner_status);
  m.robot_state = static_cast<std::uint8_t>(s.state);
  m.safe_stop = s.safe_stop;
}

void to_wire(const transport::StatusSample& s, fuzzynav_msg_PlannerStatus& m) {
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  copy_to(m.state, s.state);
  copy_to(m.planner_status, s.planner_status);
  copy_to(m.planner_mode, s.planner_mode);
  m.goal_distance_m = s.goal_distance_m;
  m.goal_active = s.goal_active;
  m.sonar_stale = s.sonar_stale;
  m.pose_stale = s.pose_stale;
  m.cycles = s.cycles;
  m.overruns = s.overruns;
  m.skipped_slots = s.skipped_slots;
  m.invalid_samples = s.invalid_samples;
  m.stale_events = s.stale_events;
  m.deadline_missed = s.deadline_missed;
  m.liveliness_lost = s.liveliness_lost;
  m.commands = s.commands;
  m.records_dropped = s.records_dropped;
  m.compute_p50_us = s.compute.p50_us;
  m.compute_p99_us = s.compute.p99_us;
  m.compute_max_us = s.compute.max_us;
  m.lateness_p50_us = s.lateness.p50_us;
  m.lateness_p99_us = s.lateness.p99_us;
  m.lateness_max_us = s.lateness.max_us;
  m.latency_p50_us = s.latency.p50_us;
  m.latency_p99_us = s.latency.p99_us;
  m.latency_max_us = s.latency.max_us;
  copy_to(m.last_error, s.last_error);
  copy_to(m.service_name, s.service_name);
  m.ownership_strength = s.ownership_strength;
  m.goal_seq = s.goal_seq;
  m.goal_stamp_ns = s.goal_stamp_ns;
  m.goal_x_m = s.goal_x_m;
  m.goal_y_m = s.goal_y_m;
}

void to_wire(const transport::DebugSample& s, PlannerDebugBuffer& buffer) {
  fuzzynav_msg_PlannerDebug& m = buffer.msg;
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.cycle = s.cycle;
  m.x_m = s.pose.x_m;
  m.y_m = s.pose.y_m;
  m.theta_rad = s.pose.theta_rad;
  m.goal_x_m = s.goal.x_m;
  m.goal_y_m = s.goal.y_m;
  m.goal_tolerance_m = s.goal.tolerance_m;
  m.goal_active = s.goal.active;
  m.linear_mps = s.command.linear_mps;
  m.angular_radps = s.command.angular_radps;
  m.steering = s.command.steering;
  m.planner_status = static_cast<std::uint8_t>(s.planner_status);
  m.planner_mode = static_cast<std::uint8_t>(s.planner_mode);
  m.robot_state = static_cast<std::uint8_t>(s.state);
  m.goal_distance_m = s.goal_distance_m;
  m.max_danger = s.max_danger;
  m.goal_danger = s.goal_danger;
  m.goal_attention = s.goal_attention;
  m.has_subgoal = s.has_subgoal;
  m.subgoal_x_m = s.subgoal_x_m;
  m.subgoal_y_m = s.subgoal_y_m;
  m.searches = s.searches;
  m.trap_events = s.trap_events;
  m.memory_points = s.memory_points;
  m.lateness_us = s.lateness_us;
  m.compute_us = s.compute_us;
  m.memory_resolution_m = s.memory_resolution_m;
  m.points._length = std::min<std::uint32_t>(s.point_count, m.points._maximum);
  for (std::size_t i = 0; i < m.points._length; ++i) {
    const transport::DebugPoint& p = s.points[i];
    m.points._buffer[i] = {p.bearing_rad,    p.range_m, p.mount_x_m, p.mount_y_m, p.max_range_m,
                           p.cone_width_rad, p.danger,  p.steering,  p.valid};
  }
  m.memory._length = std::min<std::uint32_t>(s.memory_count, m.memory._maximum);
  for (std::size_t i = 0; i < m.memory._length; ++i) {
    m.memory._buffer[i] = {s.memory[i].x_m, s.memory[i].y_m};
  }
}

bool from_wire(const fuzzynav_msg_SonarScan& m, transport::SonarSample& s) {
  s.robot_id.assign(view(m.robot_id));
  s.seq = m.seq;
  s.stamp_ns = m.stamp_ns;
  s.received_count = m.readings._length;
  s.reading_count = std::min<std::uint32_t>(m.readings._length, core::kMaxReadings);
  for (std::size_t i = 0; i < s.reading_count; ++i) {
    const fuzzynav_msg_RangeReading& in = m.readings._buffer[i];
    s.readings[i] = {in.bearing_rad, in.mount_x_m,   in.mount_y_m,      in.range_m,
                     in.min_range_m, in.max_range_m, in.cone_width_rad, in.valid};
  }
  return true;
}

bool from_wire(const fuzzynav_msg_Pose2D& m, transport::PoseSample& s) {
  s.robot_id.assign(view(m.robot_id));
  s.seq = m.seq;
  s.stamp_ns = m.stamp_ns;
  s.pose = {m.x_m, m.y_m, m.theta_rad};
  s.linear_mps = m.linear_mps;
  s.angular_radps = m.angular_radps;
  return true;
}

bool from_wire(const fuzzynav_msg_Goal& m, transport::GoalSample& s) {
  s.robot_id.assign(view(m.robot_id));
  s.seq = m.seq;
  s.stamp_ns = m.stamp_ns;
  s.goal = {m.x_m, m.y_m, m.tolerance_m, m.active};
  return true;
}

bool from_wire(const fuzzynav_msg_SteeringCommand& m, transport::CommandSample& s) {
  s.robot_id.assign(view(m.robot_id));
  s.seq = m.seq;
  s.stamp_ns = m.stamp_ns;
  s.command = {m.linear_mps, m.angular_radps, m.steering};
  s.sonar_seq = m.sonar_seq;
  s.sonar_stamp_ns = m.sonar_stamp_ns;
  s.pose_seq = m.pose_seq;
  s.pose_stamp_ns = m.pose_stamp_ns;
  s.planner_status = static_cast<core::PlannerStatus>(m.planner_status);
  s.state = static_cast<transport::RobotState>(m.robot_state);
  s.safe_stop = m.safe_stop;
  return true;
}

bool from_wire(const fuzzynav_msg_PlannerStatus& m, transport::StatusSample& s) {
  s.robot_id.assign(view(m.robot_id));
  s.seq = m.seq;
  s.stamp_ns = m.stamp_ns;
  s.state.assign(view(m.state));
  s.planner_status.assign(view(m.planner_status));
  s.planner_mode.assign(view(m.planner_mode));
  s.goal_distance_m = m.goal_distance_m;
  s.goal_active = m.goal_active;
  s.sonar_stale = m.sonar_stale;
  s.pose_stale = m.pose_stale;
  s.cycles = m.cycles;
  s.overruns = m.overruns;
  s.skipped_slots = m.skipped_slots;
  s.invalid_samples = m.invalid_samples;
  s.stale_events = m.stale_events;
  s.deadline_missed = m.deadline_missed;
  s.liveliness_lost = m.liveliness_lost;
  s.commands = m.commands;
  s.records_dropped = m.records_dropped;
  s.compute = {m.compute_p50_us, m.compute_p99_us, m.compute_max_us};
  s.lateness = {m.lateness_p50_us, m.lateness_p99_us, m.lateness_max_us};
  s.latency = {m.latency_p50_us, m.latency_p99_us, m.latency_max_us};
  s.last_error.assign(view(m.last_error));
  s.service_name.assign(view(m.service_name));
  s.ownership_strength = m.ownership_strength;
  s.goal_seq = m.goal_seq;
  s.goal_stamp_ns = m.goal_stamp_ns;
  s.goal_x_m = m.goal_x_m;
  s.goal_y_m = m.goal_y_m;
  return true;
}

bool from_wire(const fuzzynav_msg_PlannerDebug& m, transport::DebugSample& s) {
  if (!transport::debug_enums_from_wire(m.planner_status, m.planner_mode, m.robot_state, s)) {
    return false;
  }
  s.robot_id.assign(view(m.robot_id));
  s.seq = m.seq;
  s.stamp_ns = m.stamp_ns;
  s.cycle = m.cycle;
  s.pose = {m.x_m, m.y_m, m.theta_rad};
  s.goal = {m.goal_x_m, m.goal_y_m, m.goal_tolerance_m, m.goal_active};
  s.command = {m.linear_mps, m.angular_radps, m.steering};
  s.goal_distance_m = m.goal_distance_m;
  s.max_danger = m.max_danger;
  s.goal_danger = m.goal_danger;
  s.goal_attention = m.goal_attention;
  s.has_subgoal = m.has_subgoal;
  s.subgoal_x_m = m.subgoal_x_m;
  s.subgoal_y_m = m.subgoal_y_m;
  s.searches = m.searches;
  s.trap_events = m.trap_events;
  s.memory_points = m.memory_points;
  s.lateness_us = m.lateness_us;
  s.compute_us = m.compute_us;
  s.memory_resolution_m = m.memory_resolution_m;
  s.point_count = std::min<std::uint32_t>(m.points._length, core::kMaxReadings);
  for (std::size_t i = 0; i < s.point_count; ++i) {
    const fuzzynav_msg_DebugPoint& p = m.points._buffer[i];
    s.points[i] = {p.bearing_rad,    p.range_m, p.mount_x_m, p.mount_y_m, p.max_range_m,
                   p.cone_width_rad, p.danger,  p.steering,  p.valid};
  }
  s.memory_count = std::min<std::uint32_t>(m.memory._length, transport::kMaxDebugMemoryCells);
  for (std::size_t i = 0; i < s.memory_count; ++i) {
    s.memory[i] = {m.memory._buffer[i].x_m, m.memory._buffer[i].y_m};
  }
  return true;
}

}  // namespace fuzzynav::server::cyclonedds
