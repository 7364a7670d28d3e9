#include "server/record/planner_cycle.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "server/record/cdr_reader.hpp"
#include "server/record/mcap_reader.hpp"

namespace fuzzynav::record {
namespace {

// fuzzynav_msgs/msg/RangeReading: core::RangeReading, field by field.
constexpr std::string_view kRangeReading =
    "float64 bearing_rad\n"
    "float64 mount_x_m\n"
    "float64 mount_y_m\n"
    "float64 range_m\n"
    "float64 min_range_m\n"
    "float64 max_range_m\n"
    "float64 cone_width_rad\n"
    "bool valid\n";

// fuzzynav_msgs/msg/PlannerCycle: PlannerInput, now_ns and PlannerOutput in this order.
constexpr std::string_view kPlannerCycle =
    "std_msgs/Header header\n"
    "int64 now_ns\n"
    "string robot_id\n"
    "uint32 cycle\n"
    "fuzzynav_msgs/RangeReading[] readings\n"
    "float64 pose_x_m\n"
    "float64 pose_y_m\n"
    "float64 pose_theta_rad\n"
    "float64 linear_mps\n"
    "float64 angular_radps\n"
    "float64 goal_x_m\n"
    "float64 goal_y_m\n"
    "float64 goal_tolerance_m\n"
    "bool goal_active\n"
    "float64 radius_m\n"
    "float64 max_linear_mps\n"
    "float64 max_angular_radps\n"
    "float64 max_linear_accel_mps2\n"
    "float64 max_angular_accel_radps2\n"
    "uint8 drive\n"
    "float64 wheelbase_m\n"
    "float64 max_steer_rad\n"
    "bool inputs_stale\n"
    "float64 cmd_linear_mps\n"
    "float64 cmd_angular_radps\n"
    "float64 cmd_steering\n"
    "uint8 status\n"
    "float32[] point_danger\n"
    "float32[] point_steering\n"
    "uint32 point_count\n"
    "uint32 invalid_readings\n"
    "float64 max_danger\n"
    "float64 goal_danger\n"
    "float64 goal_attention\n"
    "float64 goal_distance_m\n"
    "uint8 mode\n"
    "uint32 trap_events\n"
    "bool has_subgoal\n"
    "float64 subgoal_x_m\n"
    "float64 subgoal_y_m\n"
    "uint16 memory_points\n"
    "uint32 searches\n"
    "uint8 planner_calls\n"
    "uint8 CALL_FRESH_STATE=1\n"
    "uint8 CALL_RESET=2\n"
    "uint8 CALL_NEW_GOAL=4\n"
    "uint8 CALL_STOPPED=8\n"
    "uint8 CALL_STEP=16\n"
    "uint8 robot_state\n"
    "uint8 ROBOT_WAITING=0\n"
    "uint8 ROBOT_ACTIVE=1\n"
    "uint8 ROBOT_GOAL_REACHED=2\n"
    "uint8 ROBOT_NO_GOAL=3\n"
    "uint8 ROBOT_STALE=4\n"
    "uint8 ROBOT_INVALID_INPUT=5\n"
    "uint8 ROBOT_OVERRUN_STOP=6\n"
    "uint8 ROBOT_SHUTDOWN=7\n"
    "bool safe_stop\n"
    "float64 sent_linear_mps\n"
    "float64 sent_angular_radps\n"
    "float64 sent_steering\n"
    "uint32 dropped_before\n";

constexpr std::string_view kHeader =
    "builtin_interfaces/Time stamp\n"
    "string frame_id\n";
constexpr std::string_view kTime =
    "int32 sec\n"
    "uint32 nanosec\n";

bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same(float a, float b) {
  return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

template <typename E>
E enum_from(std::uint8_t v, E last, const char* what) {
  if (v > static_cast<std::uint8_t>(last)) {
    throw CdrError(std::string(what) + " " + std::to_string(v) + " is out of range");
  }
  return static_cast<E>(v);
}

}  // namespace

core::PlannerInput PlannerCycle::input() const {
  core::PlannerInput in;
  in.readings = readings;
  in.pose = pose;
  in.linear_mps = linear_mps;
  in.angular_radps = angular_radps;
  in.goal = goal;
  in.limits = limits;
  in.inputs_stale = inputs_stale;
  return in;
}

PlannerCycle PlannerCycle::from(const core::PlannerInput& input, const core::PlannerOutput& output,
                                std::int64_t now_ns, std::string robot_id, std::uint32_t cycle) {
  PlannerCycle c;
  c.now_ns = now_ns;
  c.robot_id = std::move(robot_id);
  c.cycle = cycle;
  c.readings.assign(input.readings.begin(), input.readings.end());
  c.pose = input.pose;
  c.linear_mps = input.linear_mps;
  c.angular_radps = input.angular_radps;
  c.goal = input.goal;
  c.limits = input.limits;
  c.inputs_stale = input.inputs_stale;
  c.output = output;
  c.sent = output.command;
  return c;
}

PlannerCycle PlannerCycle::from_frame(std::span<const std::uint8_t> frame, std::uint32_t cycle,
                                      std::uint32_t* config_generation) {
  CycleFrame f;
  if (frame.size() < sizeof(CycleFrame)) {
    throw std::invalid_argument("a cycle frame of " + std::to_string(frame.size()) +
                                " bytes is shorter than its header");
  }
  std::memcpy(&f, frame.data(), sizeof(CycleFrame));
  const CycleHead& h = f.head;
  if (frame.size() != sizeof(CycleFrame) + h.reading_count * sizeof(core::RangeReading) ||
      h.reading_count > core::kMaxReadings || h.robot_id_length > kMaxRecordedIdLength) {
    throw std::invalid_argument("a cycle frame of " + std::to_string(frame.size()) +
                                " bytes does not match its header");
  }
  PlannerCycle c;
  c.now_ns = h.now_ns;
  c.robot_id = std::string(h.robot_id_view());
  c.cycle = cycle;
  c.readings.resize(h.reading_count);
  std::memcpy(c.readings.data(), frame.data() + sizeof(CycleFrame),
              h.reading_count * sizeof(core::RangeReading));
  c.pose = h.pose;
  c.linear_mps = h.linear_mps;
  c.angular_radps = h.angular_radps;
  c.goal = h.goal;
  c.limits = h.limits;
  c.inputs_stale = h.inputs_stale;
  c.output = f.output;
  c.planner_calls = h.planner_calls;
  c.robot_state = h.robot_state;
  c.safe_stop = h.safe_stop;
  c.sent = h.sent;
  c.dropped_before = h.dropped_before;
  if (config_generation != nullptr) {
    *config_generation = h.config_generation;
  }
  return c;
}

ros2::Schema planner_cycle_schema() {
  return {std::string(kPlannerCycleType),
          ros2::compose_ros2msg(kPlannerCycle, {{"std_msgs/Header", kHeader},
                                                {"builtin_interfaces/Time", kTime},
                                                {"fuzzynav_msgs/RangeReading", kRangeReading}})};
}

std::span<const std::uint8_t> encode(CdrWriter& w, const PlannerCycle& c) {
  w.reset();
  ros2::Header header;
  header.stamp =
      ros2::time_from_ns(static_cast<std::uint64_t>(std::max<std::int64_t>(c.now_ns, 0)));
  header.frame_id = "map";
  ros2::serialize(w, header);
  w.write(c.now_ns);
  w.write_string(c.robot_id);
  w.write(c.cycle);
  w.write_sequence_length(static_cast<std::uint32_t>(c.readings.size()));
  for (const core::RangeReading& r : c.readings) {
    for (double v : {r.bearing_rad, r.mount_x_m, r.mount_y_m, r.range_m, r.min_range_m,
                     r.max_range_m, r.cone_width_rad}) {
      w.write(v);
    }
    w.write_bool(r.valid);
  }
  for (double v : {c.pose.x_m, c.pose.y_m, c.pose.theta_rad, c.linear_mps, c.angular_radps,
                   c.goal.x_m, c.goal.y_m, c.goal.tolerance_m}) {
    w.write(v);
  }
  w.write_bool(c.goal.active);
  const core::RobotLimits& l = c.limits;
  for (double v : {l.radius_m, l.max_linear_mps, l.max_angular_radps, l.max_linear_accel_mps2,
                   l.max_angular_accel_radps2}) {
    w.write(v);
  }
  w.write(static_cast<std::uint8_t>(l.drive));
  w.write(l.wheelbase_m);
  w.write(l.max_steer_rad);
  w.write_bool(c.inputs_stale);
  const core::PlannerOutput& o = c.output;
  for (double v : {o.command.linear_mps, o.command.angular_radps, o.command.steering}) {
    w.write(v);
  }
  w.write(static_cast<std::uint8_t>(o.status));
  const core::Diagnostics& d = o.diag;
  const std::size_t points = std::min(d.point_count, d.point_danger.size());
  w.write_sequence(std::span<const float>(d.point_danger.data(), points));
  w.write_sequence(std::span<const float>(d.point_steering.data(), points));
  w.write(static_cast<std::uint32_t>(d.point_count));
  w.write(static_cast<std::uint32_t>(d.invalid_readings));
  for (double v : {d.max_danger, d.goal_danger, d.goal_attention, d.goal_distance_m}) {
    w.write(v);
  }
  w.write(static_cast<std::uint8_t>(d.mode));
  w.write(d.trap_events);
  w.write_bool(d.has_subgoal);
  w.write(d.subgoal_x_m);
  w.write(d.subgoal_y_m);
  w.write(d.memory_points);
  w.write(d.searches);
  w.write(c.planner_calls);
  w.write(c.robot_state);
  w.write_bool(c.safe_stop);
  for (double v : {c.sent.linear_mps, c.sent.angular_radps, c.sent.steering}) {
    w.write(v);
  }
  w.write(c.dropped_before);
  return w.bytes();
}

PlannerCycle decode_planner_cycle(std::span<const std::uint8_t> bytes) {
  CdrReader r(bytes);
  PlannerCycle c;
  r.read<std::int32_t>();  // header.stamp: the same time as now_ns
  r.read<std::uint32_t>();
  r.read_string();  // header.frame_id
  c.now_ns = r.read<std::int64_t>();
  c.robot_id = r.read_string();
  c.cycle = r.read<std::uint32_t>();
  const std::uint32_t n = r.read_sequence_length(static_cast<std::uint32_t>(core::kMaxReadings));
  c.readings.resize(n);
  for (core::RangeReading& x : c.readings) {
    for (double* v : {&x.bearing_rad, &x.mount_x_m, &x.mount_y_m, &x.range_m, &x.min_range_m,
                      &x.max_range_m, &x.cone_width_rad}) {
      *v = r.read<double>();
    }
    x.valid = r.read_bool();
  }
  for (double* v : {&c.pose.x_m, &c.pose.y_m, &c.pose.theta_rad, &c.linear_mps, &c.angular_radps,
                    &c.goal.x_m, &c.goal.y_m, &c.goal.tolerance_m}) {
    *v = r.read<double>();
  }
  c.goal.active = r.read_bool();
  core::RobotLimits& l = c.limits;
  for (double* v : {&l.radius_m, &l.max_linear_mps, &l.max_angular_radps, &l.max_linear_accel_mps2,
                    &l.max_angular_accel_radps2}) {
    *v = r.read<double>();
  }
  l.drive = enum_from(r.read<std::uint8_t>(), core::DriveType::kAckermann, "drive");
  l.wheelbase_m = r.read<double>();
  l.max_steer_rad = r.read<double>();
  c.inputs_stale = r.read_bool();
  core::PlannerOutput& o = c.output;
  for (double* v : {&o.command.linear_mps, &o.command.angular_radps, &o.command.steering}) {
    *v = r.read<double>();
  }
  o.status = enum_from(r.read<std::uint8_t>(), core::PlannerStatus::kNoPath, "status");
  core::Diagnostics& d = o.diag;
  const std::uint32_t points =
      r.read_sequence_length(static_cast<std::uint32_t>(d.point_danger.size()));
  for (std::uint32_t i = 0; i < points; ++i) {
    d.point_danger.at(i) = r.read<float>();
  }
  const std::uint32_t steering_points =
      r.read_sequence_length(static_cast<std::uint32_t>(d.point_steering.size()));
  if (steering_points != points) {
    throw CdrError(std::to_string(steering_points) + " point_steering values but " +
                   std::to_string(points) + " point_danger values");
  }
  for (std::uint32_t i = 0; i < points; ++i) {
    d.point_steering.at(i) = r.read<float>();
  }
  d.point_count = r.read<std::uint32_t>();
  if (d.point_count != points) {
    throw CdrError("point_count " + std::to_string(d.point_count) + " but " +
                   std::to_string(points) + " point_danger values");
  }
  d.invalid_readings = r.read<std::uint32_t>();
  for (double* v : {&d.max_danger, &d.goal_danger, &d.goal_attention, &d.goal_distance_m}) {
    *v = r.read<double>();
  }
  d.mode = enum_from(r.read<std::uint8_t>(), core::PlannerMode::kStopped, "mode");
  d.trap_events = r.read<std::uint32_t>();
  d.has_subgoal = r.read_bool();
  d.subgoal_x_m = r.read<double>();
  d.subgoal_y_m = r.read<double>();
  d.memory_points = r.read<std::uint16_t>();
  d.searches = r.read<std::uint32_t>();
  c.planner_calls = r.read<std::uint8_t>();
  const bool stopped_and_stepped =
      (c.planner_calls & kCallStopped) != 0 && (c.planner_calls & kCallStep) != 0;
  if ((c.planner_calls & ~kAllCalls) != 0 || stopped_and_stepped) {
    throw CdrError("planner_calls " + std::to_string(c.planner_calls) + " is not a valid set");
  }
  c.robot_state = r.read<std::uint8_t>();
  if (c.robot_state > kMaxRobotState) {
    throw CdrError("robot_state " + std::to_string(c.robot_state) + " is out of range");
  }
  c.safe_stop = r.read_bool();
  for (double* v : {&c.sent.linear_mps, &c.sent.angular_radps, &c.sent.steering}) {
    *v = r.read<double>();
  }
  c.dropped_before = r.read<std::uint32_t>();
  if (!r.at_end()) {
    throw CdrError("trailing bytes after the message (at " + std::to_string(r.position()) + " of " +
                   std::to_string(bytes.size()) + ")");
  }
  return c;
}

bool bitwise_equal(const core::Command& a, const core::Command& b) {
  return same(a.linear_mps, b.linear_mps) && same(a.angular_radps, b.angular_radps) &&
         same(a.steering, b.steering);
}

bool bitwise_equal(const PlannerCycle& a, const PlannerCycle& b) {
  const auto reading_equal = [](const core::RangeReading& x, const core::RangeReading& y) {
    return same(x.bearing_rad, y.bearing_rad) && same(x.mount_x_m, y.mount_x_m) &&
           same(x.mount_y_m, y.mount_y_m) && same(x.range_m, y.range_m) &&
           same(x.min_range_m, y.min_range_m) && same(x.max_range_m, y.max_range_m) &&
           same(x.cone_width_rad, y.cone_width_rad) && x.valid == y.valid;
  };
  const core::RobotLimits& la = a.limits;
  const core::RobotLimits& lb = b.limits;
  const core::Diagnostics& da = a.output.diag;
  const core::Diagnostics& db = b.output.diag;
  if (da.point_count != db.point_count || da.point_count > da.point_danger.size()) {
    return false;
  }
  for (std::size_t i = 0; i < da.point_count; ++i) {
    if (!same(da.point_danger[i], db.point_danger[i]) ||
        !same(da.point_steering[i], db.point_steering[i])) {
      return false;
    }
  }
  return a.now_ns == b.now_ns && a.robot_id == b.robot_id && a.cycle == b.cycle &&
         std::equal(a.readings.begin(), a.readings.end(), b.readings.begin(), b.readings.end(),
                    reading_equal) &&
         same(a.pose.x_m, b.pose.x_m) && same(a.pose.y_m, b.pose.y_m) &&
         same(a.pose.theta_rad, b.pose.theta_rad) && same(a.linear_mps, b.linear_mps) &&
         same(a.angular_radps, b.angular_radps) && same(a.goal.x_m, b.goal.x_m) &&
         same(a.goal.y_m, b.goal.y_m) && same(a.goal.tolerance_m, b.goal.tolerance_m) &&
         a.goal.active == b.goal.active && same(la.radius_m, lb.radius_m) &&
         same(la.max_linear_mps, lb.max_linear_mps) &&
         same(la.max_angular_radps, lb.max_angular_radps) &&
         same(la.max_linear_accel_mps2, lb.max_linear_accel_mps2) &&
         same(la.max_angular_accel_radps2, lb.max_angular_accel_radps2) && la.drive == lb.drive &&
         same(la.wheelbase_m, lb.wheelbase_m) && same(la.max_steer_rad, lb.max_steer_rad) &&
         a.inputs_stale == b.inputs_stale && bitwise_equal(a.output.command, b.output.command) &&
         a.output.status == b.output.status && da.invalid_readings == db.invalid_readings &&
         same(da.max_danger, db.max_danger) && same(da.goal_danger, db.goal_danger) &&
         same(da.goal_attention, db.goal_attention) &&
         same(da.goal_distance_m, db.goal_distance_m) && da.mode == db.mode &&
         da.trap_events == db.trap_events && da.has_subgoal == db.has_subgoal &&
         same(da.subgoal_x_m, db.subgoal_x_m) && same(da.subgoal_y_m, db.subgoal_y_m) &&
         da.memory_points == db.memory_points && da.searches == db.searches &&
         a.planner_calls == b.planner_calls && a.robot_state == b.robot_state &&
         a.safe_stop == b.safe_stop && bitwise_equal(a.sent, b.sent) &&
         a.dropped_before == b.dropped_before;
}

PlannerCycleWriter::PlannerCycleWriter(const std::string& path,
                                       const std::map<std::string, std::string>& config_metadata,
                                       const McapOptions& options,
                                       const std::map<std::string, McapWriter::Metadata>& extra) {
  mcap_.open(path, options);
  mcap_.add_metadata(kConfigMetadataName, config_metadata);
  for (const auto& [name, values] : extra) {
    mcap_.add_metadata(name, values);
  }
  const ros2::Schema cycle = planner_cycle_schema();
  const ros2::Schema twist = ros2::twist_schema();
  const ros2::Schema pose = ros2::pose_stamped_schema();
  cycle_schema_ = mcap_.add_schema(cycle.name, ros2::Schema::kEncoding, cycle.text);
  twist_schema_ = mcap_.add_schema(twist.name, ros2::Schema::kEncoding, twist.text);
  pose_schema_ = mcap_.add_schema(pose.name, ros2::Schema::kEncoding, pose.text);
}

PlannerCycleWriter::PlannerCycleWriter(const std::string& path, std::string robot_id,
                                       const std::map<std::string, std::string>& config_metadata)
    : PlannerCycleWriter(path, config_metadata) {
  robot_id_ = std::move(robot_id);
  channels_of(robot_id_);  // the channels exist even for a recording of no cycle
}

PlannerCycleWriter::Channels& PlannerCycleWriter::channels_of(const std::string& robot_id) {
  const auto it = channels_.find(robot_id);
  if (it != channels_.end()) {
    return it->second;
  }
  const std::string prefix = "/" + robot_id + "/";
  Channels c;
  c.cycle = mcap_.add_channel(cycle_schema_, prefix + "planner_cycle", "cdr");
  c.cmd = mcap_.add_channel(twist_schema_, prefix + "cmd_vel", "cdr");
  c.pose = mcap_.add_channel(pose_schema_, prefix + "pose", "cdr");
  return channels_.emplace(robot_id, c).first->second;
}

void PlannerCycleWriter::write(const core::PlannerInput& input, const core::PlannerOutput& output,
                               std::int64_t now_ns) {
  PlannerCycle c = PlannerCycle::from(input, output, now_ns, robot_id_, cycle_);
  c.planner_calls = cycle_ == 0 ? static_cast<std::uint8_t>(kCallReset | kCallStep) : kCallStep;
  write(c);
}

void PlannerCycleWriter::write(PlannerCycle& c) {
  const Channels& ch = channels_of(c.robot_id);
  c.cycle = cycle_;
  const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(c.now_ns, 0));
  mcap_.write(ch.cycle, cycle_, t, t, encode(cdr_, c));
  ros2::Twist twist;
  twist.linear.x = c.sent.linear_mps;
  twist.angular.z = c.sent.angular_radps;
  mcap_.write(ch.cmd, cycle_, t, t, ros2::encode(cdr_, twist));
  ros2::PoseStamped pose;
  pose.header.stamp = ros2::time_from_ns(t);
  pose.header.frame_id = "map";
  pose.pose.position.x = c.pose.x_m;
  pose.pose.position.y = c.pose.y_m;
  pose.pose.orientation = ros2::quaternion_from_yaw(c.pose.theta_rad);
  mcap_.write(ch.pose, cycle_, t, t, ros2::encode(cdr_, pose));
  ++cycle_;
}

void PlannerCycleWriter::close() {
  mcap_.close();
}

RecordedCycles read_planner_cycles(const std::string& path) {
  const McapContents file = read_mcap(path);
  RecordedCycles out;
  out.complete = file.complete;
  out.chunks = file.chunks;
  if (const McapMetadataRecord* m = file.find_metadata(std::string(kConfigMetadataName))) {
    out.config = m->values;
  }
  for (std::size_t i = 0; i < file.messages.size(); ++i) {
    const McapMessage& msg = file.messages[i];
    const McapChannelInfo& ch = file.channels.at(msg.channel_id);
    const auto schema = file.schemas.find(ch.schema_id);
    if (schema == file.schemas.end() || schema->second.name != kPlannerCycleType) {
      continue;
    }
    if (ch.message_encoding != "cdr") {
      throw McapReadError("channel " + ch.topic + ": message encoding '" + ch.message_encoding +
                          "', not cdr");
    }
    try {
      out.cycles.push_back(decode_planner_cycle(msg.data));
    } catch (const CdrError& e) {
      throw CdrError("message " + std::to_string(i) + " on " + ch.topic + " (log time " +
                     std::to_string(msg.log_time_ns) + "): " + e.what());
    }
  }
  return out;
}

}  // namespace fuzzynav::record
