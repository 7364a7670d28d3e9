#pragma once
// The ROS 2 profile (dds.profile: ros2): fuzzynav's inputs and outputs under ROS 2's topic,
// type and QoS conventions, so ROS 2 nodes (rmw_fastrtps, rmw_cyclonedds) talk to fuzzynavd
// with no bridge and nothing of ROS linked in. Backend-neutral: names, the endpoint plan, the
// QoS of each endpoint and the conversions between ROS message fields and the plain samples.
// The backends (fastdds/ros2_wire, cyclonedds/ros2_wire) only move fields in and out of their
// generated types (idl/ros2_msgs.idl).
//
// Conventions followed (from the rmw implementations, rmw_dds_common and REP-103/105/117):
//   ROS topic /ns/name        -> DDS topic "rt/ns/name"
//   ROS type  pkg/msg/T       -> DDS type "pkg::msg::dds_::T_", plain CDR (XCDR1), no key
//   QoS "sensor data"         -> best effort, keep last 5, volatile
//   QoS "default"             -> reliable, keep last 10, volatile; no deadline, no lifespan
//   ranges (REP-117)          -> +Inf: nothing within max_range; -Inf: closer than min_range;
//                                NaN: no valid reading
#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "server/transport/endpoint_plan.hpp"
#include "server/transport/samples.hpp"
#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::transport::ros2 {

// Empty when `id` can be a robot's ROS namespace (without the leading '/'): tokens of
// [A-Za-z0-9_] not starting with a digit, joined by single '/', within the robot id bound.
std::string namespace_problem(std::string_view id);

// "rt/<ns>/<name>" for robot namespace `ns`; "rt/<name>" for a global name.
std::string topic_name(std::string_view ns, std::string_view name);
// The ROS type (pkg/msg/T) and DDS type name (pkg::msg::dds_::T_) of a wire kind.
std::string_view ros_type(Wire w) noexcept;
std::string dds_type_name(Wire w);

// The endpoints of a participant in the ROS 2 profile; throws TransportError when the
// namespaces or inputs cannot work (no namespace for a service or operator, no input).
EndpointPlan plan_ros2_endpoints(const TransportOptions& options);

// The QoS of a ROS 2 profile endpoint (the rmw profiles), whatever the vendor.
struct Ros2Qos {
  bool reliable = true;
  std::int32_t depth = 10;
};
Ros2Qos qos_of(const Endpoint& e, const Ros2Options& options);

// --- time (builtin_interfaces/Time) ---
struct RosTime {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
RosTime to_ros_time(std::int64_t ns) noexcept;
std::int64_t from_ros_time(std::int32_t sec, std::uint32_t nanosec) noexcept;
// The wall clock (ROS stamps are system time unless a robot runs on sim time).
std::int64_t wall_clock_ns() noexcept;

// --- frames (no TF here: mounts from dds.ros2.frames) ---
// The mount of frame `frame_id` as seen by robot `ns`: an entry of `frames` named exactly so,
// or so once a leading "<ns>/" (tf prefix) is stripped; base_link is the identity. nullptr:
// unknown frame.
const Ros2Frame* find_frame(const Ros2Options& options, std::string_view ns,
                            std::string_view frame_id) noexcept;
std::size_t frame_index(const Ros2Options& options, const Ros2Frame* frame) noexcept;

// One REP-117 range value as a core reading's range and validity, between min and max.
void apply_rep117(double range, double min_range, double max_range, core::RangeReading& r) noexcept;
// The range value a reading is sent as (REP-117).
float rep117_of(const core::RangeReading& r) noexcept;

// --- sensor_msgs/LaserScan -> SonarSample ---
struct LaserScanView {
  std::int64_t stamp_ns = 0;
  std::string_view frame_id;
  float angle_min = 0.0F;
  float angle_increment = 0.0F;
  float range_min = 0.0F;
  float range_max = 0.0F;
  const float* ranges = nullptr;
  std::size_t count = 0;
};
// False (counted as invalid wire) for an unknown frame or a scan without beams or with a
// non-finite geometry. A scan of more than core::kMaxReadings beams is binned: each group of
// adjacent beams becomes one reading at the group's centre, with the group's width as its
// cone and the nearest valid range of the group (the conservative reading).
bool scan_to_sample(const LaserScanView& scan, const Ros2Options& options, std::string_view ns,
                    std::uint64_t seq, SonarSample& s) noexcept;
// The scan fields a robot sends for `s` (evenly spaced beams from one mount, as
// fuzzynav-sim's lidars are): frame "base_scan" (give it in the service's frames when it is
// not at base_link).
struct LaserScanFields {
  float angle_min = 0.0F;
  float angle_max = 0.0F;
  float angle_increment = 0.0F;
  float range_min = 0.0F;
  float range_max = 0.0F;
};
LaserScanFields scan_fields_of(const SonarSample& s) noexcept;
inline constexpr std::string_view kScanFrame = "base_scan";

// --- sensor_msgs/Range, one sonar per message -> SonarSample ---
struct RangeView {
  std::int64_t stamp_ns = 0;
  std::string_view frame_id;
  float field_of_view = 0.0F;
  float min_range = 0.0F;
  float max_range = 0.0F;
  float range = 0.0F;
};
// The frame a robot names reading i of its ring "sonar_<i>" (i < core::kMaxReadings), from a
// table made once: sending a Range per sonar allocates no name.
const std::string& sonar_frame(std::size_t i);

// Assembles one robot's sonars (one Range sample each, named by frame_id) into scans: the
// newest reading per configured frame, a scan handed on when every sonar seen so far has
// reported since the last one (or when one reports twice: the sweep is late). The first sweep
// only learns the ring: the first scan goes out when a sonar reports a second time. A sonar
// whose newest reading is older than range_max_age_s is left out. One per reader; listener
// thread only; allocates nothing after construction.
class RangeAssembler {
 public:
  explicit RangeAssembler(const Ros2Options& options, std::string ns);
  enum class Result : std::uint8_t { kHeld, kScan, kUnknownFrame, kInvalid };
  // kScan: `out` holds a scan (every field but receive_ns).
  Result add(const RangeView& range, std::int64_t receive_ns, SonarSample& out) noexcept;

 private:
  void emit(std::int64_t now_ns, SonarSample& out) noexcept;
  const Ros2Options& options_;
  std::string ns_;
  std::array<core::RangeReading, core::kMaxReadings> latest_{};
  std::array<std::int64_t, core::kMaxReadings> received_ns_{};
  std::bitset<core::kMaxReadings> seen_;
  std::bitset<core::kMaxReadings> fresh_;
  bool sweep_known_ = false;
  std::int64_t newest_stamp_ns_ = 0;
  std::uint64_t seq_ = 0;
};

// --- nav_msgs/Odometry, geometry_msgs/PoseStamped ---
double yaw_of(double qx, double qy, double qz, double qw) noexcept;
struct Quat {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};
Quat quat_of_yaw(double yaw) noexcept;
inline constexpr std::string_view kOdomFrame = "odom";
// The samples of the other messages, from their fields: a goal at NaN cancels (goal_pose has
// no cancel of its own); a Twist says nothing of the planner, so a command from one is active.
void goal_from(std::int64_t stamp_ns, double x, double y, double tolerance_m, std::uint64_t seq,
               GoalSample& s) noexcept;
void command_from(double linear_x, double angular_z, std::int64_t stamp_ns, std::uint64_t seq,
                  CommandSample& s) noexcept;
inline constexpr std::string_view kBaseFrame = "base_link";

// --- diagnostic_msgs/DiagnosticArray <-> StatusSample ---
// One DiagnosticStatus per robot: level OK (0) while the robot is served normally, WARN (1)
// while waiting for inputs or without a way to the goal, ERROR (2) in a safe stop, STALE (3)
// once the service stopped; name "fuzzynav/<ns>", hardware_id "<ns>", message "<state>:
// <planner status>"; values: every field of PlannerStatus as key and text.
inline constexpr std::string_view kDiagnosticsTopic = "diagnostics";
inline constexpr std::string_view kDiagnosticPrefix = "fuzzynav/";
std::uint8_t diagnostic_level(const StatusSample& s) noexcept;

// The key-value pairs of a status, texts in fixed buffers (no allocation).
struct KeyValueText {
  std::string_view key;
  std::array<char, kMaxErrorLength + 1> value{};
  std::size_t length = 0;
  [[nodiscard]] std::string_view view() const noexcept { return {value.data(), length}; }
};
inline constexpr std::size_t kStatusValueCount = 28;
struct StatusTexts {
  std::array<KeyValueText, kStatusValueCount> values{};
  std::array<char, 2 * kMaxRobotIdLength + 16> name{};  // "fuzzynav/<ns>"
  std::array<char, 2 * kMaxLabelLength + 4> message{};  // "<state>: <planner status>"
};
void status_texts(const StatusSample& s, StatusTexts& out) noexcept;
// A received DiagnosticStatus into a status: false when it is not fuzzynav's (name prefix,
// a robot id as hardware_id) or a known key's value does not parse; unknown keys are skipped.
struct KeyValueView {
  std::string_view key;
  std::string_view value;
};
bool status_from_values(std::string_view name, std::string_view hardware_id,
                        std::span<const KeyValueView> values, StatusSample& s) noexcept;
// Whether a DiagnosticStatus on /diagnostics is one of fuzzynav's (other nodes publish there).
bool is_fuzzynav_status(std::string_view name, std::string_view hardware_id) noexcept;

// Copies an assembled scan into an inbox slot (all but robot_id and receive_ns).
void copy_scan(const SonarSample& from, SonarSample& to) noexcept;

}  // namespace fuzzynav::server::transport::ros2
