#pragma once
// The backend-neutral samples exchanged through the inbox and outbox: plain, trivially copyable
// structs with no DDS type in sight, so the control loop and its tests know no middleware.
// Each mirrors one type of idl/fuzzynav_msgs.idl; `receive_ns` is added by the receiving
// side from its own monotonic clock (staleness is never judged by the sender's clock).
#include <array>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "core/planner/planner.hpp"
#include "server/realtime/fixed_string.hpp"
#include "server/realtime/id_index.hpp"
#include "server/transport/topics.hpp"

namespace fuzzynav::server::transport {

// Bounds shared with the IDL (string<63>, string<31>, string<127>).
using realtime::kMaxRobotIdLength;
using realtime::RobotId;
inline constexpr std::size_t kMaxLabelLength = 31;
inline constexpr std::size_t kMaxErrorLength = 127;
using Label = realtime::FixedString<kMaxLabelLength>;
using ErrorText = realtime::FixedString<kMaxErrorLength>;

struct SonarSample {
  RobotId robot_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;         // sender clock: latency only
  std::int64_t receive_ns = 0;       // receiver's CLOCK_MONOTONIC
  std::uint32_t reading_count = 0;   // readings[0, reading_count) are set
  std::uint32_t received_count = 0;  // as on the wire; > kMaxReadings means oversized
  std::array<core::RangeReading, core::kMaxReadings> readings{};
};

struct PoseSample {
  RobotId robot_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t receive_ns = 0;
  core::Pose2D pose;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
};

struct GoalSample {
  RobotId robot_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t receive_ns = 0;
  core::Goal goal;
};

// Why the service commanded what it did; on the wire as an octet.
enum class RobotState : std::uint8_t {
  kWaiting,  // seen, but not every input has arrived yet
  kActive,   // planner running on fresh, valid inputs
  kGoalReached,
  kNoGoal,
  kStale,         // sonar or pose older than its stale timeout: safe stop
  kInvalidInput,  // the newest sample failed validation: safe stop
  kOverrunStop,   // K consecutive missed deadlines: safe stop
  kShutdown,      // the service is stopping: final stop command
};

std::string_view to_string(RobotState s) noexcept;

struct CommandSample {
  RobotId robot_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;  // service monotonic clock at hand-off
  std::int64_t receive_ns = 0;
  core::Command command;
  std::uint64_t sonar_seq = 0;  // echo of the inputs the command was computed from
  std::int64_t sonar_stamp_ns = 0;
  std::uint64_t pose_seq = 0;
  std::int64_t pose_stamp_ns = 0;
  core::PlannerStatus planner_status = core::PlannerStatus::kNoGoal;
  RobotState state = RobotState::kWaiting;
  bool safe_stop = true;  // a stop imposed by the service rather than chosen by the planner
};

// Timing summary in microseconds.
struct TimingSummary {
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

struct StatusSample {
  RobotId robot_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t receive_ns = 0;
  Label state;
  Label planner_status;
  Label planner_mode;
  double goal_distance_m = 0.0;
  bool goal_active = false;
  bool sonar_stale = false;
  bool pose_stale = false;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_slots = 0;
  std::uint64_t invalid_samples = 0;
  std::uint64_t stale_events = 0;
  std::uint64_t deadline_missed = 0;
  std::uint64_t liveliness_lost = 0;
  std::uint64_t commands = 0;
  std::uint64_t records_dropped = 0;  // record: this robot's cycles the full queue refused
  TimingSummary compute;
  TimingSummary lateness;
  TimingSummary latency;  // sonar receive -> command hand-off
  ErrorText last_error;
  RobotId service_name;                 // the sending daemon's dds.participant_name
  std::int32_t ownership_strength = 0;  // its command writer's (0: shared ownership)
  std::uint64_t goal_seq = 0;  // echo of the accepted goal's seq and sender stamp (0: none)
  std::int64_t goal_stamp_ns = 0;
  double goal_x_m = 0.0;
  double goal_y_m = 0.0;
};

// One point the planner judged, for the debug topic: the reading (robot frame, as the planner
// got it) and what the planner made of it.
struct DebugPoint {
  float bearing_rad = 0.0F;
  float range_m = 0.0F;
  float mount_x_m = 0.0F;
  float mount_y_m = 0.0F;
  float max_range_m = 0.0F;
  float cone_width_rad = 0.0F;
  float danger = 0.0F;    // level-1 dangerousness, [0, 1]; 0 for invalid readings
  float steering = 0.0F;  // level-2 steering vote, [-1, 1] (fuzzy planner; 0 for APF, VFH+)
  bool valid = false;
};

// An occupied cell of the planner's obstacle memory (mode navigator): its centre, world frame.
using MemoryCell = core::MapCell;
inline constexpr std::size_t kMaxDebugMemoryCells = 1024;  // the IDL's bound

// service -> viewers (fuzzynav-viz): the planner's internals of one robot's cycle, at
// debug.rate_hz (low rate; best effort).
struct DebugSample {
  RobotId robot_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;  // service monotonic clock of the cycle
  std::int64_t receive_ns = 0;
  std::uint64_t cycle = 0;  // the loop's cycle count when taken
  core::Pose2D pose;        // the pose the planner stepped from
  core::Goal goal;
  core::Command command;  // the command sent
  core::PlannerStatus planner_status = core::PlannerStatus::kNoGoal;
  core::PlannerMode planner_mode = core::PlannerMode::kStopped;
  RobotState state = RobotState::kWaiting;
  double goal_distance_m = 0.0;
  double max_danger = 0.0;
  double goal_danger = 0.0;
  double goal_attention = 1.0;
  bool has_subgoal = false;
  double subgoal_x_m = 0.0;
  double subgoal_y_m = 0.0;
  std::uint32_t searches = 0;
  std::uint32_t trap_events = 0;
  std::uint32_t memory_points = 0;  // boundary points the obstacle unit took from the memory
  // The loop's previous cycle (loop-wide): how late it woke and how long it computed.
  double lateness_us = 0.0;
  double compute_us = 0.0;
  float memory_resolution_m = 0.0F;  // cell side of `memory`; 0: no memory (not navigator)
  std::uint32_t point_count = 0;     // points[0, point_count)
  std::array<DebugPoint, core::kMaxReadings> points{};
  std::uint32_t memory_count = 0;  // memory[0, memory_count)
  std::array<MemoryCell, kMaxDebugMemoryCells> memory{};
};

// The enums of a debug sample from their wire octets, for both backends' from_wire: false (the
// sample is unusable) when an octet names no value, and then `s` keeps its enums.
bool debug_enums_from_wire(std::uint8_t planner_status, std::uint8_t planner_mode,
                           std::uint8_t robot_state, DebugSample& s) noexcept;

// The topic of each sample type.
template <class Sample>
inline constexpr Topic kTopicOf = Topic::kSonar;
template <>
inline constexpr Topic kTopicOf<PoseSample> = Topic::kPose;
template <>
inline constexpr Topic kTopicOf<GoalSample> = Topic::kGoal;
template <>
inline constexpr Topic kTopicOf<CommandSample> = Topic::kCommand;
template <>
inline constexpr Topic kTopicOf<StatusSample> = Topic::kStatus;
template <>
inline constexpr Topic kTopicOf<DebugSample> = Topic::kDebug;

static_assert(std::is_trivially_copyable_v<SonarSample>);
static_assert(std::is_trivially_copyable_v<CommandSample>);
static_assert(std::is_trivially_copyable_v<StatusSample>);
static_assert(std::is_trivially_copyable_v<DebugSample>);

}  // namespace fuzzynav::server::transport
