#include "server/transport/ros2/ros2_profile.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <ctime>
#include <limits>
#include <numbers>
#include <utility>

namespace fuzzynav::server::transport::ros2 {

namespace {

bool token_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

Endpoint robot_endpoint(Topic topic, Direction d, std::size_t robot, std::string_view ns,
                        std::string_view name, Wire wire) {
  Endpoint e;
  e.topic = topic;
  e.direction = d;
  e.robot = robot;
  e.wire = wire;
  e.name = topic_name(ns, name);
  return e;
}

Endpoint global_endpoint(Topic topic, Direction d, std::string_view name, Wire wire) {
  Endpoint e;
  e.topic = topic;
  e.direction = d;
  e.wire = wire;
  e.name = topic_name("", name);
  return e;
}

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

template <class T>
void put_number(KeyValueText& kv, T value) {
  const auto r = std::to_chars(kv.value.data(), kv.value.data() + kv.value.size() - 1, value);
  kv.length = r.ec == std::errc() ? static_cast<std::size_t>(r.ptr - kv.value.data()) : 0;
  kv.value[kv.length] = '\0';
}

void put_text(KeyValueText& kv, std::string_view text) {
  kv.length = std::min(text.size(), kv.value.size() - 1);
  std::copy_n(text.data(), kv.length, kv.value.data());
  kv.value[kv.length] = '\0';
}

template <std::size_t N>
void put_chars(std::array<char, N>& out, std::string_view a, std::string_view b,
               std::string_view c) {
  std::size_t n = 0;
  for (const std::string_view part : {a, b, c}) {
    const std::size_t k = std::min(part.size(), N - 1 - n);
    std::copy_n(part.data(), k, out.data() + n);
    n += k;
  }
  out[n] = '\0';
}

// The keys of a status, in the order status_texts writes them.
constexpr std::array<std::string_view, kStatusValueCount> kKeys = {
    "seq",
    "stamp_ns",
    "state",
    "planner_status",
    "planner_mode",
    "goal_distance_m",
    "goal_active",
    "sonar_stale",
    "pose_stale",
    "cycles",
    "overruns",
    "skipped_slots",
    "invalid_samples",
    "stale_events",
    "deadline_missed",
    "liveliness_lost",
    "commands",
    "records_dropped",
    "compute_p50_us",
    "compute_p99_us",
    "compute_max_us",
    "lateness_p50_us",
    "lateness_p99_us",
    "lateness_max_us",
    "latency_p50_us",
    "latency_p99_us",
    "latency_max_us",
    "last_error",
};

template <class T>
bool parse_number(std::string_view text, T& out) {
  T v{};
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    return false;
  }
  out = v;
  return true;
}

bool parse_bool(std::string_view text, bool& out) {
  if (text == "true") {
    out = true;
    return true;
  }
  if (text == "false") {
    out = false;
    return true;
  }
  return false;
}

}  // namespace

std::string namespace_problem(std::string_view id) {
  std::string quoted(1, '\'');
  quoted.append(id).push_back('\'');
  if (id.empty()) {
    return "a robot namespace must not be empty";
  }
  if (id.size() > kMaxRobotIdLength) {
    return "robot namespace " + quoted + " is longer than " + std::to_string(kMaxRobotIdLength) +
           " characters";
  }
  std::size_t start = 0;
  while (start <= id.size()) {
    const std::size_t end = std::min(id.find('/', start), id.size());
    const std::string_view token = id.substr(start, end - start);
    if (token.empty()) {
      return "robot namespace " + quoted +
             " has an empty token (write it without leading, trailing or double '/')";
    }
    if (token.front() >= '0' && token.front() <= '9') {
      return "robot namespace " + quoted + ": a ROS name token must not start with a digit";
    }
    if (!std::all_of(token.begin(), token.end(), token_char)) {
      return "robot namespace " + quoted + ": ROS names allow only letters, digits, '_' and '/'";
    }
    start = end + 1;
  }
  return {};
}

std::string topic_name(std::string_view ns, std::string_view name) {
  std::string out = "rt/";
  if (!ns.empty()) {
    out.append(ns).push_back('/');
  }
  out.append(name);
  return out;
}

std::string_view ros_type(Wire w) noexcept {
  switch (w) {
    case Wire::kLaserScan:
      return "sensor_msgs/msg/LaserScan";
    case Wire::kRange:
      return "sensor_msgs/msg/Range";
    case Wire::kOdometry:
      return "nav_msgs/msg/Odometry";
    case Wire::kPoseStamped:
      return "geometry_msgs/msg/PoseStamped";
    case Wire::kTwist:
      return "geometry_msgs/msg/Twist";
    case Wire::kTwistStamped:
      return "geometry_msgs/msg/TwistStamped";
    case Wire::kDiagnosticArray:
      return "diagnostic_msgs/msg/DiagnosticArray";
    case Wire::kFuzzynav:
      break;
  }
  return "";
}

std::string dds_type_name(Wire w) {
  const std::string_view t = ros_type(w);  // pkg/msg/T
  const std::size_t a = t.find('/');
  const std::size_t b = t.rfind('/');
  if (a == std::string_view::npos) {
    return {};
  }
  return std::string(t.substr(0, a)) + "::msg::dds_::" + std::string(t.substr(b + 1)) + "_";
}

EndpointPlan plan_ros2_endpoints(const TransportOptions& options) {
  const Ros2Options& r = options.ros2;
  // ROS 2 has no counterpart of planner_debug, and fuzzynav-viz reads fuzzynav's own types.
  if (options.role == Role::kViewer) {
    throw TransportError("ros2 profile: the viewer needs dds.profile fuzzynav");
  }
  if (options.role != Role::kRobot && r.namespaces.empty()) {
    throw TransportError(
        "ros2 profile: list the robots' namespaces (dds.ros2.namespaces), e.g. [robot1, robot2]");
  }
  if (options.role == Role::kRobot && r.namespaces.size() != 1) {
    throw TransportError("ros2 profile: a robot has exactly one namespace");
  }
  if (options.role == Role::kService && !r.read_scan && !r.read_range) {
    throw TransportError("ros2 profile: the service reads neither scan nor range");
  }
  // DDS Security's per-robot binding needs no partitions here: every robot has topics of its
  // own (rt/<ns>/...), which its identity's permissions alone grant.
  for (const std::string& ns : r.namespaces) {
    if (const std::string why = namespace_problem(ns); !why.empty()) {
      throw TransportError("ros2 profile: " + why);
    }
  }
  EndpointPlan plan;
  const Wire command = r.twist_stamped ? Wire::kTwistStamped : Wire::kTwist;
  for (std::size_t i = 0; i < r.namespaces.size(); ++i) {
    const std::string& ns = r.namespaces[i];
    plan.robots.push_back(ns);
    switch (options.role) {
      case Role::kService:
        if (r.read_scan) {
          add_endpoint(plan, robot_endpoint(Topic::kSonar, Direction::kReader, i, ns, "scan",
                                            Wire::kLaserScan));
        }
        if (r.read_range) {
          add_endpoint(plan, robot_endpoint(Topic::kSonar, Direction::kReader, i, ns, "range",
                                            Wire::kRange));
        }
        add_endpoint(
            plan, robot_endpoint(Topic::kPose, Direction::kReader, i, ns, "odom", Wire::kOdometry));
        add_endpoint(plan, robot_endpoint(Topic::kGoal, Direction::kReader, i, ns, "goal_pose",
                                          Wire::kPoseStamped));
        add_endpoint(
            plan, robot_endpoint(Topic::kCommand, Direction::kWriter, i, ns, "cmd_vel", command));
        break;
      case Role::kRobot:
        if (r.robot_sends_range) {
          add_endpoint(plan, robot_endpoint(Topic::kSonar, Direction::kWriter, i, ns, "range",
                                            Wire::kRange));
        } else {
          add_endpoint(plan, robot_endpoint(Topic::kSonar, Direction::kWriter, i, ns, "scan",
                                            Wire::kLaserScan));
        }
        add_endpoint(
            plan, robot_endpoint(Topic::kPose, Direction::kWriter, i, ns, "odom", Wire::kOdometry));
        add_endpoint(plan, robot_endpoint(Topic::kGoal, Direction::kWriter, i, ns, "goal_pose",
                                          Wire::kPoseStamped));
        add_endpoint(
            plan, robot_endpoint(Topic::kCommand, Direction::kReader, i, ns, "cmd_vel", command));
        break;
      case Role::kOperator:
        add_endpoint(plan, robot_endpoint(Topic::kGoal, Direction::kWriter, i, ns, "goal_pose",
                                          Wire::kPoseStamped));
        break;
      case Role::kViewer:
        break;  // refused above
    }
  }
  if (options.role == Role::kService) {
    add_endpoint(plan, global_endpoint(Topic::kStatus, Direction::kWriter, kDiagnosticsTopic,
                                       Wire::kDiagnosticArray));
  } else if (options.role == Role::kOperator) {
    add_endpoint(plan, global_endpoint(Topic::kStatus, Direction::kReader, kDiagnosticsTopic,
                                       Wire::kDiagnosticArray));
  }
  // A robot's writers are its own: route them as shared ones.
  if (options.role == Role::kRobot) {
    for (std::size_t t = 0; t < kTopicCount; ++t) {
      if (plan.robot_writer[t].size() == 1) {
        plan.writer[t] = plan.robot_writer[t].front();
        plan.robot_writer[t].clear();
      }
    }
  }
  return plan;
}

Ros2Qos qos_of(const Endpoint& e, const Ros2Options& options) {
  switch (e.wire) {
    case Wire::kLaserScan:
    case Wire::kOdometry:
      return {false, 5};  // sensor data
    case Wire::kRange: {
      // Sensor data; a reader keeps a whole ring's burst.
      const auto frames = static_cast<std::int32_t>(options.frames.size());
      return {false, e.direction == Direction::kReader ? std::max(5, frames + 1) : 5};
    }
    default:
      return {true, 10};  // default
  }
}

RosTime to_ros_time(std::int64_t ns) noexcept {
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    --sec;
  }
  sec = std::clamp<std::int64_t>(sec, std::numeric_limits<std::int32_t>::min(),
                                 std::numeric_limits<std::int32_t>::max());
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}

std::int64_t from_ros_time(std::int32_t sec, std::uint32_t nanosec) noexcept {
  return static_cast<std::int64_t>(sec) * 1'000'000'000 + static_cast<std::int64_t>(nanosec);
}

std::int64_t wall_clock_ns() noexcept {
  timespec ts{};
  (void)clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

const Ros2Frame* find_frame(const Ros2Options& options, std::string_view ns,
                            std::string_view frame_id) noexcept {
  static const Ros2Frame kIdentity{std::string(kBaseFrame), 0.0, 0.0, 0.0};
  if (!ns.empty() && frame_id.size() > ns.size() + 1 && frame_id.substr(0, ns.size()) == ns &&
      frame_id[ns.size()] == '/') {
    frame_id.remove_prefix(ns.size() + 1);
  }
  for (const Ros2Frame& f : options.frames) {
    if (f.name == frame_id) {
      return &f;
    }
  }
  return frame_id == kBaseFrame ? &kIdentity : nullptr;
}

std::size_t frame_index(const Ros2Options& options, const Ros2Frame* frame) noexcept {
  if (frame >= options.frames.data() && frame < options.frames.data() + options.frames.size()) {
    return static_cast<std::size_t>(frame - options.frames.data());
  }
  return options.frames.size();  // base_link: one past the listed frames
}

void apply_rep117(double range, double min_range, double max_range,
                  core::RangeReading& r) noexcept {
  r.min_range_m = min_range;
  r.max_range_m = max_range;
  if (std::isnan(range)) {
    r.range_m = max_range;
    r.valid = false;
  } else if (range == std::numeric_limits<double>::infinity()) {
    r.range_m = max_range;  // nothing within reach
    r.valid = true;
  } else if (range == -std::numeric_limits<double>::infinity()) {
    r.range_m = min_range;  // something closer than the blind zone: the nearest it can be
    r.valid = true;
  } else {
    r.range_m = range;
    r.valid = true;  // the core judges the blind zone and the reach itself
  }
}

float rep117_of(const core::RangeReading& r) noexcept {
  if (!r.valid || !std::isfinite(r.range_m)) {
    return std::numeric_limits<float>::quiet_NaN();
  }
  if (r.range_m >= r.max_range_m) {
    return std::numeric_limits<float>::infinity();
  }
  return static_cast<float>(r.range_m);
}

bool scan_to_sample(const LaserScanView& scan, const Ros2Options& options, std::string_view ns,
                    std::uint64_t seq, SonarSample& s) noexcept {
  const Ros2Frame* frame = find_frame(options, ns, scan.frame_id);
  if (frame == nullptr || scan.count == 0 || scan.ranges == nullptr ||
      !std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) ||
      !std::isfinite(scan.range_min) || !std::isfinite(scan.range_max) || scan.range_max <= 0.0F) {
    return false;
  }
  s.seq = seq;
  s.stamp_ns = scan.stamp_ns;
  const std::size_t group = (scan.count + core::kMaxReadings - 1) / core::kMaxReadings;
  const std::size_t n = (scan.count + group - 1) / group;
  s.reading_count = static_cast<std::uint32_t>(n);
  s.received_count = static_cast<std::uint32_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t first = i * group;
    const std::size_t last = std::min(first + group, scan.count);  // one past
    core::RangeReading best;
    bool have = false;
    for (std::size_t b = first; b < last; ++b) {
      core::RangeReading r;
      apply_rep117(static_cast<double>(scan.ranges[b]), static_cast<double>(scan.range_min),
                   static_cast<double>(scan.range_max), r);
      if (r.valid && (!have || r.range_m < best.range_m)) {
        best = r;
        have = true;
      }
    }
    if (!have) {
      apply_rep117(std::numeric_limits<double>::quiet_NaN(), static_cast<double>(scan.range_min),
                   static_cast<double>(scan.range_max), best);
    }
    const double centre =
        static_cast<double>(scan.angle_min) +
        static_cast<double>(scan.angle_increment) * (static_cast<double>(first + last - 1) / 2.0);
    best.bearing_rad = wrap_angle(frame->yaw_rad + centre);
    best.mount_x_m = frame->x_m;
    best.mount_y_m = frame->y_m;
    best.cone_width_rad =
        std::abs(static_cast<double>(scan.angle_increment)) * static_cast<double>(last - first);
    s.readings[i] = best;
  }
  return true;
}

LaserScanFields scan_fields_of(const SonarSample& s) noexcept {
  LaserScanFields f;
  if (s.reading_count == 0) {
    return f;
  }
  const core::RangeReading& first = s.readings[0];
  f.angle_min = static_cast<float>(first.bearing_rad);
  f.range_min = static_cast<float>(first.min_range_m);
  f.range_max = static_cast<float>(first.max_range_m);
  if (s.reading_count > 1) {
    const double last = s.readings[s.reading_count - 1].bearing_rad;
    double span = last - first.bearing_rad;
    if (span <= 0.0) {
      span += 2.0 * std::numbers::pi;  // a full ring wraps
    }
    f.angle_increment = static_cast<float>(span / static_cast<double>(s.reading_count - 1));
    f.angle_max = static_cast<float>(first.bearing_rad + span);
  } else {
    f.angle_max = f.angle_min;
  }
  return f;
}

const std::string& sonar_frame(std::size_t i) {
  static const std::array<std::string, core::kMaxReadings> names = [] {
    std::array<std::string, core::kMaxReadings> n;
    for (std::size_t k = 0; k < n.size(); ++k) {
      n[k] = "sonar_" + std::to_string(k);
    }
    return n;
  }();
  return names[std::min(i, names.size() - 1)];
}

RangeAssembler::RangeAssembler(const Ros2Options& options, std::string ns)
    : options_(options), ns_(std::move(ns)) {}

RangeAssembler::Result RangeAssembler::add(const RangeView& range, std::int64_t receive_ns,
                                           SonarSample& out) noexcept {
  const Ros2Frame* frame = find_frame(options_, ns_, range.frame_id);
  if (frame == nullptr) {
    return Result::kUnknownFrame;
  }
  const std::size_t i = frame_index(options_, frame);
  if (i >= core::kMaxReadings || !std::isfinite(range.min_range) ||
      !std::isfinite(range.max_range) || range.max_range <= 0.0F ||
      !std::isfinite(range.field_of_view)) {
    return Result::kInvalid;
  }
  Result result = Result::kHeld;
  if (fresh_.test(i)) {
    // This sonar reports again before the others: the sweep is late (or, the first time, the
    // ring is now known: every sonar of a sweep has been seen).
    emit(receive_ns, out);
    result = Result::kScan;
    sweep_known_ = true;
  }
  core::RangeReading& r = latest_[i];
  apply_rep117(static_cast<double>(range.range), static_cast<double>(range.min_range),
               static_cast<double>(range.max_range), r);
  r.bearing_rad = wrap_angle(frame->yaw_rad);
  r.mount_x_m = frame->x_m;
  r.mount_y_m = frame->y_m;
  r.cone_width_rad = std::abs(static_cast<double>(range.field_of_view));
  received_ns_[i] = receive_ns;
  newest_stamp_ns_ = range.stamp_ns;
  seen_.set(i);
  fresh_.set(i);
  if (result == Result::kHeld && sweep_known_ && fresh_ == seen_) {
    emit(receive_ns, out);
    result = Result::kScan;
  }
  return result;
}

void RangeAssembler::emit(std::int64_t now_ns, SonarSample& out) noexcept {
  const auto max_age_ns = static_cast<std::int64_t>(options_.range_max_age_s * 1e9);
  std::size_t n = 0;
  for (std::size_t i = 0; i < core::kMaxReadings; ++i) {
    if (seen_.test(i) && now_ns - received_ns_[i] <= max_age_ns) {
      out.readings[n++] = latest_[i];
    }
  }
  out.seq = ++seq_;
  out.stamp_ns = newest_stamp_ns_;
  out.reading_count = static_cast<std::uint32_t>(n);
  out.received_count = static_cast<std::uint32_t>(n);
  fresh_.reset();
}

double yaw_of(double qx, double qy, double qz, double qw) noexcept {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

Quat quat_of_yaw(double yaw) noexcept {
  return {0.0, 0.0, std::sin(yaw / 2.0), std::cos(yaw / 2.0)};
}

void goal_from(std::int64_t stamp_ns, double x, double y, double tolerance_m, std::uint64_t seq,
               GoalSample& s) noexcept {
  s.seq = seq;
  s.stamp_ns = stamp_ns;
  s.goal.active = !std::isnan(x) && !std::isnan(y);
  s.goal.x_m = s.goal.active ? x : 0.0;  // a cancel carries no position to validate
  s.goal.y_m = s.goal.active ? y : 0.0;
  s.goal.tolerance_m = tolerance_m;
}

void command_from(double linear_x, double angular_z, std::int64_t stamp_ns, std::uint64_t seq,
                  CommandSample& s) noexcept {
  s.seq = seq;
  s.stamp_ns = stamp_ns;
  s.command = {};
  s.command.linear_mps = linear_x;
  s.command.angular_radps = angular_z;
  s.sonar_seq = 0;
  s.sonar_stamp_ns = 0;
  s.pose_seq = 0;
  s.pose_stamp_ns = 0;
  s.planner_status = core::PlannerStatus::kOk;
  s.state = RobotState::kActive;
  s.safe_stop = false;
}

std::uint8_t diagnostic_level(const StatusSample& s) noexcept {
  const std::string_view state = s.state.view();
  if (state == "shutdown") {
    return 3;  // STALE
  }
  if (state == "stale" || state == "invalid_input" || state == "overrun_stop") {
    return 2;  // ERROR
  }
  if (state == "waiting" || s.planner_status.view() == "no_path") {
    return 1;  // WARN
  }
  return 0;  // OK
}

void status_texts(const StatusSample& s, StatusTexts& out) noexcept {
  put_chars(out.name, kDiagnosticPrefix, s.robot_id.view(), "");
  put_chars(out.message, s.state.view(), ": ", s.planner_status.view());
  auto& v = out.values;
  for (std::size_t i = 0; i < kKeys.size(); ++i) {
    v[i].key = kKeys[i];
  }
  std::size_t k = 0;
  put_number(v[k++], s.seq);
  put_number(v[k++], s.stamp_ns);
  put_text(v[k++], s.state.view());
  put_text(v[k++], s.planner_status.view());
  put_text(v[k++], s.planner_mode.view());
  put_number(v[k++], s.goal_distance_m);
  put_text(v[k++], s.goal_active ? "true" : "false");
  put_text(v[k++], s.sonar_stale ? "true" : "false");
  put_text(v[k++], s.pose_stale ? "true" : "false");
  for (const std::uint64_t n :
       {s.cycles, s.overruns, s.skipped_slots, s.invalid_samples, s.stale_events, s.deadline_missed,
        s.liveliness_lost, s.commands, s.records_dropped}) {
    put_number(v[k++], n);
  }
  for (const TimingSummary* t : {&s.compute, &s.lateness, &s.latency}) {
    put_number(v[k++], t->p50_us);
    put_number(v[k++], t->p99_us);
    put_number(v[k++], t->max_us);
  }
  put_text(v[k++], s.last_error.view());
}

bool parse_status_value(std::string_view key, std::string_view text, StatusSample& s) noexcept {
  auto label = [&](Label& l) {
    if (text.size() > Label::kCapacity) {
      return false;
    }
    l.assign(text);
    return true;
  };
  if (key == "seq") return parse_number(text, s.seq);
  if (key == "stamp_ns") return parse_number(text, s.stamp_ns);
  if (key == "state") return label(s.state);
  if (key == "planner_status") return label(s.planner_status);
  if (key == "planner_mode") return label(s.planner_mode);
  if (key == "goal_distance_m") return parse_number(text, s.goal_distance_m);
  if (key == "goal_active") return parse_bool(text, s.goal_active);
  if (key == "sonar_stale") return parse_bool(text, s.sonar_stale);
  if (key == "pose_stale") return parse_bool(text, s.pose_stale);
  const std::pair<std::string_view, std::uint64_t*> counters[] = {
      {"cycles", &s.cycles},
      {"overruns", &s.overruns},
      {"skipped_slots", &s.skipped_slots},
      {"invalid_samples", &s.invalid_samples},
      {"stale_events", &s.stale_events},
      {"deadline_missed", &s.deadline_missed},
      {"liveliness_lost", &s.liveliness_lost},
      {"commands", &s.commands},
      {"records_dropped", &s.records_dropped}};
  for (const auto& [name, field] : counters) {
    if (key == name) return parse_number(text, *field);
  }
  const std::pair<std::string_view, double*> timings[] = {
      {"compute_p50_us", &s.compute.p50_us},   {"compute_p99_us", &s.compute.p99_us},
      {"compute_max_us", &s.compute.max_us},   {"lateness_p50_us", &s.lateness.p50_us},
      {"lateness_p99_us", &s.lateness.p99_us}, {"lateness_max_us", &s.lateness.max_us},
      {"latency_p50_us", &s.latency.p50_us},   {"latency_p99_us", &s.latency.p99_us},
      {"latency_max_us", &s.latency.max_us}};
  for (const auto& [name, field] : timings) {
    if (key == name) return parse_number(text, *field);
  }
  if (key == "last_error") {
    if (text.size() > ErrorText::kCapacity) {
      return false;
    }
    s.last_error.assign(text);
    return true;
  }
  return true;  // a key of a later version: skipped
}

bool is_fuzzynav_status(std::string_view name, std::string_view hardware_id) noexcept {
  return name.substr(0, kDiagnosticPrefix.size()) == kDiagnosticPrefix && !hardware_id.empty() &&
         hardware_id.size() <= kMaxRobotIdLength;
}

void copy_scan(const SonarSample& from, SonarSample& to) noexcept {
  to.seq = from.seq;
  to.stamp_ns = from.stamp_ns;
  to.reading_count = from.reading_count;
  to.received_count = from.received_count;
  std::copy_n(from.readings.begin(), from.reading_count, to.readings.begin());
}

bool status_from_values(std::string_view name, std::string_view hardware_id,
                        std::span<const KeyValueView> values, StatusSample& s) noexcept {
  if (!is_fuzzynav_status(name, hardware_id)) {
    return false;
  }
  s.robot_id.assign(hardware_id);
  bool have_state = false;
  for (const KeyValueView& kv : values) {
    if (!parse_status_value(kv.key, kv.value, s)) {
      return false;
    }
    have_state = have_state || kv.key == "state";
  }
  return have_state;
}

}  // namespace fuzzynav::server::transport::ros2
