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
};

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

static_assert(std::is_trivially_copyable_v<SonarSample>);
static_assert(std::is_trivially_copyable_v<CommandSample>);
static_assert(std::is_trivially_copyable_v<StatusSample>);

}  // namespace fuzzynav::server::transport
