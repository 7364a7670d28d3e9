#pragma once
// One sample of each type with every field set to a distinct value, for the wire round trips.
#include <cstdint>

#include "server/transport/samples.hpp"

namespace fuzzynav::server::testing {

inline transport::SonarSample full_sonar() {
  transport::SonarSample s;
  s.robot_id = "robot-7";
  s.seq = 11;
  s.stamp_ns = -12;
  s.reading_count = 3;
  s.received_count = 3;
  for (std::uint32_t i = 0; i < 3; ++i) {
    const double k = 1.0 + i;
    s.readings[i] = {0.1 * k, 0.2 * k, 0.3 * k, 0.4 * k, 0.05 * k, 5.0 * k, 0.26 * k, i != 1};
  }
  return s;
}

inline transport::PoseSample full_pose() {
  transport::PoseSample p;
  p.robot_id = "robot-7";
  p.seq = 21;
  p.stamp_ns = 22;
  p.pose = {1.5, -2.5, 0.75};
  p.linear_mps = 0.4;
  p.angular_radps = -0.3;
  return p;
}

inline transport::GoalSample full_goal() {
  transport::GoalSample g;
  g.robot_id = "robot-7";
  g.seq = 31;
  g.stamp_ns = 32;
  g.goal = {6.0, -7.0, 0.5, true};
  return g;
}

inline transport::CommandSample full_command() {
  transport::CommandSample c;
  c.robot_id = "robot-7";
  c.seq = 41;
  c.stamp_ns = 42;
  c.command = {0.6, -0.2, 0.1};
  c.sonar_seq = 43;
  c.sonar_stamp_ns = 44;
  c.pose_seq = 45;
  c.pose_stamp_ns = 46;
  c.planner_status = core::PlannerStatus::kGoalReached;
  c.state = transport::RobotState::kOverrunStop;
  c.safe_stop = true;
  return c;
}

inline transport::StatusSample full_status() {
  transport::StatusSample s;
  s.robot_id = "robot-7";
  s.seq = 51;
  s.stamp_ns = 52;
  s.state = "active";
  s.planner_status = "ok";
  s.planner_mode = "navigator";
  s.goal_distance_m = 3.25;
  s.goal_active = true;
  s.sonar_stale = true;
  s.pose_stale = false;
  s.cycles = 53;
  s.overruns = 54;
  s.skipped_slots = 55;
  s.invalid_samples = 56;
  s.stale_events = 57;
  s.deadline_missed = 58;
  s.liveliness_lost = 59;
  s.commands = 60;
  s.records_dropped = 61;
  s.compute = {1.0, 2.0, 3.0};
  s.lateness = {4.0, 5.0, 6.0};
  s.latency = {7.0, 8.0, 9.0};
  s.last_error = "stale sonar";
  s.service_name = "fuzzynavd-standby";
  s.ownership_strength = -62;
  s.goal_seq = 63;
  s.goal_stamp_ns = -64;
  s.goal_x_m = 6.5;
  s.goal_y_m = -6.75;
  return s;
}

// `points` points and `cells` memory cells, each field a distinct value (17 kB: callers keep it
// off small stacks).
inline void fill_debug(transport::DebugSample& d, std::uint32_t points, std::uint32_t cells) {
  d.robot_id = "robot-7";
  d.seq = 71;
  d.stamp_ns = -72;
  d.cycle = 73;
  d.pose = {1.25, -2.5, 0.625};
  d.goal = {8.0, -9.0, 0.375, true};
  d.command = {0.55, -0.45, -0.35};
  d.planner_status = core::PlannerStatus::kNoPath;
  d.planner_mode = core::PlannerMode::kEscaping;
  d.state = transport::RobotState::kOverrunStop;
  d.goal_distance_m = 12.5;
  d.max_danger = 0.875;
  d.goal_danger = 0.125;
  d.goal_attention = 0.25;
  d.has_subgoal = true;
  d.subgoal_x_m = 3.5;
  d.subgoal_y_m = -4.5;
  d.searches = 74;
  d.trap_events = 75;
  d.memory_points = 76;
  d.lateness_us = 77.5;
  d.compute_us = 78.5;
  d.memory_resolution_m = 0.1F;
  d.point_count = points;
  for (std::uint32_t i = 0; i < points; ++i) {
    const auto k = static_cast<float>(i + 1);
    d.points[i] = {0.01F * k, 0.02F * k, 0.03F * k,  0.04F * k, 0.05F * k,
                   0.06F * k, 0.07F * k, -0.08F * k, i % 3 != 0};
  }
  d.memory_count = cells;
  for (std::uint32_t i = 0; i < cells; ++i) {
    d.memory[i] = {0.5F * static_cast<float>(i), -0.25F * static_cast<float>(i + 1)};
  }
}

// Field-wise equality of what crosses the wire (receive_ns is the receiver's).
inline bool same_wire(const transport::SonarSample& a, const transport::SonarSample& b) {
  if (a.robot_id != b.robot_id || a.seq != b.seq || a.stamp_ns != b.stamp_ns ||
      a.reading_count != b.reading_count || a.received_count != b.received_count) {
    return false;
  }
  for (std::uint32_t i = 0; i < a.reading_count; ++i) {
    const core::RangeReading& x = a.readings[i];
    const core::RangeReading& y = b.readings[i];
    if (x.bearing_rad != y.bearing_rad || x.mount_x_m != y.mount_x_m ||
        x.mount_y_m != y.mount_y_m || x.range_m != y.range_m || x.min_range_m != y.min_range_m ||
        x.max_range_m != y.max_range_m || x.cone_width_rad != y.cone_width_rad ||
        x.valid != y.valid) {
      return false;
    }
  }
  return true;
}
inline bool same_wire(const transport::PoseSample& a, const transport::PoseSample& b) {
  return a.robot_id == b.robot_id && a.seq == b.seq && a.stamp_ns == b.stamp_ns &&
         a.pose.x_m == b.pose.x_m && a.pose.y_m == b.pose.y_m &&
         a.pose.theta_rad == b.pose.theta_rad && a.linear_mps == b.linear_mps &&
         a.angular_radps == b.angular_radps;
}
inline bool same_wire(const transport::GoalSample& a, const transport::GoalSample& b) {
  return a.robot_id == b.robot_id && a.seq == b.seq && a.stamp_ns == b.stamp_ns &&
         a.goal.x_m == b.goal.x_m && a.goal.y_m == b.goal.y_m &&
         a.goal.tolerance_m == b.goal.tolerance_m && a.goal.active == b.goal.active;
}
inline bool same_wire(const transport::CommandSample& a, const transport::CommandSample& b) {
  return a.robot_id == b.robot_id && a.seq == b.seq && a.stamp_ns == b.stamp_ns &&
         a.command.linear_mps == b.command.linear_mps &&
         a.command.angular_radps == b.command.angular_radps &&
         a.command.steering == b.command.steering && a.sonar_seq == b.sonar_seq &&
         a.sonar_stamp_ns == b.sonar_stamp_ns && a.pose_seq == b.pose_seq &&
         a.pose_stamp_ns == b.pose_stamp_ns && a.planner_status == b.planner_status &&
         a.state == b.state && a.safe_stop == b.safe_stop;
}
inline bool same_wire(const transport::StatusSample& a, const transport::StatusSample& b) {
  auto same = [](const transport::TimingSummary& x, const transport::TimingSummary& y) {
    return x.p50_us == y.p50_us && x.p99_us == y.p99_us && x.max_us == y.max_us;
  };
  return a.robot_id == b.robot_id && a.seq == b.seq && a.stamp_ns == b.stamp_ns &&
         a.state == b.state && a.planner_status == b.planner_status &&
         a.planner_mode == b.planner_mode && a.goal_distance_m == b.goal_distance_m &&
         a.goal_active == b.goal_active && a.sonar_stale == b.sonar_stale &&
         a.pose_stale == b.pose_stale && a.cycles == b.cycles && a.overruns == b.overruns &&
         a.skipped_slots == b.skipped_slots && a.invalid_samples == b.invalid_samples &&
         a.stale_events == b.stale_events && a.deadline_missed == b.deadline_missed &&
         a.liveliness_lost == b.liveliness_lost && a.commands == b.commands &&
         a.records_dropped == b.records_dropped && same(a.compute, b.compute) &&
         same(a.lateness, b.lateness) && same(a.latency, b.latency) &&
         a.last_error == b.last_error && a.service_name == b.service_name &&
         a.ownership_strength == b.ownership_strength && a.goal_seq == b.goal_seq &&
         a.goal_stamp_ns == b.goal_stamp_ns && a.goal_x_m == b.goal_x_m && a.goal_y_m == b.goal_y_m;
}

inline bool same_wire(const transport::DebugSample& a, const transport::DebugSample& b) {
  if (a.robot_id != b.robot_id || a.seq != b.seq || a.stamp_ns != b.stamp_ns ||
      a.cycle != b.cycle || a.pose.x_m != b.pose.x_m || a.pose.y_m != b.pose.y_m ||
      a.pose.theta_rad != b.pose.theta_rad || a.goal.x_m != b.goal.x_m ||
      a.goal.y_m != b.goal.y_m || a.goal.tolerance_m != b.goal.tolerance_m ||
      a.goal.active != b.goal.active || a.command.linear_mps != b.command.linear_mps ||
      a.command.angular_radps != b.command.angular_radps ||
      a.command.steering != b.command.steering || a.planner_status != b.planner_status ||
      a.planner_mode != b.planner_mode || a.state != b.state ||
      a.goal_distance_m != b.goal_distance_m || a.max_danger != b.max_danger ||
      a.goal_danger != b.goal_danger || a.goal_attention != b.goal_attention ||
      a.has_subgoal != b.has_subgoal || a.subgoal_x_m != b.subgoal_x_m ||
      a.subgoal_y_m != b.subgoal_y_m || a.searches != b.searches ||
      a.trap_events != b.trap_events || a.memory_points != b.memory_points ||
      a.lateness_us != b.lateness_us || a.compute_us != b.compute_us ||
      a.memory_resolution_m != b.memory_resolution_m || a.point_count != b.point_count ||
      a.memory_count != b.memory_count) {
    return false;
  }
  for (std::uint32_t i = 0; i < a.point_count; ++i) {
    const transport::DebugPoint& x = a.points[i];
    const transport::DebugPoint& y = b.points[i];
    if (x.bearing_rad != y.bearing_rad || x.range_m != y.range_m || x.mount_x_m != y.mount_x_m ||
        x.mount_y_m != y.mount_y_m || x.max_range_m != y.max_range_m ||
        x.cone_width_rad != y.cone_width_rad || x.danger != y.danger || x.steering != y.steering ||
        x.valid != y.valid) {
      return false;
    }
  }
  for (std::uint32_t i = 0; i < a.memory_count; ++i) {
    if (a.memory[i].x_m != b.memory[i].x_m || a.memory[i].y_m != b.memory[i].y_m) {
      return false;
    }
  }
  return true;
}

}  // namespace fuzzynav::server::testing
