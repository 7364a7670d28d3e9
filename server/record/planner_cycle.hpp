#pragma once
// One planner cycle as recorded (issue 20): everything core::PlannerInput held, the cycle's
// now_ns and the whole PlannerOutput (command, status, diagnostics), as the fuzzynav message
// fuzzynav_msgs/msg/PlannerCycle (ros2msg schema, plain CDR), so that a replay can step a
// planner through the same inputs bit for bit: doubles are float64 (NaN payloads kept), the
// per-point dangerousness float32 as the planner keeps it.
//
// PlannerCycleWriter writes a recording: the planner configuration as a Metadata record
// (kConfigMetadataName, filled by the caller: see recorded_config.hpp), and per cycle
// /ROBOT/planner_cycle with Foxglove-friendly /ROBOT/cmd_vel (geometry_msgs/msg/Twist) and
// /ROBOT/pose (geometry_msgs/msg/PoseStamped). read_planner_cycles reads one back.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "core/planner/planner.hpp"
#include "server/record/cdr_writer.hpp"
#include "server/record/cycle_frame.hpp"
#include "server/record/mcap_writer.hpp"
#include "server/record/ros2_schemas.hpp"

namespace fuzzynav::record {

inline constexpr std::string_view kPlannerCycleType = "fuzzynav_msgs/msg/PlannerCycle";
inline constexpr std::string_view kConfigMetadataName = "fuzzynav/planner_config";
inline constexpr std::uint8_t kAllCalls =
    kCallFreshState | kCallReset | kCallNewGoal | kCallStopped | kCallStep;
inline constexpr std::uint8_t kRobotActive = 1;    // ROBOT_ACTIVE (what fuzzynav-sim records)
inline constexpr std::uint8_t kMaxRobotState = 7;  // ROBOT_SHUTDOWN

struct PlannerCycle {
  std::int64_t now_ns = 0;  // the step's now_ns; header.stamp carries the same time
  std::string robot_id;
  std::uint32_t cycle = 0;  // index of the cycle in the recording
  std::vector<core::RangeReading> readings;
  core::Pose2D pose;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  core::Goal goal;
  core::RobotLimits limits;
  bool inputs_stale = false;
  core::PlannerOutput output;
  // The planner calls made for this cycle (cycle_frame.hpp: kCall*), in the order fresh state,
  // reset, new goal, then stopped or step. Without kCallStep, `output` is the loop's safe stop.
  std::uint8_t planner_calls = kCallStep;
  std::uint8_t robot_state = kRobotActive;
  bool safe_stop = false;
  core::Command sent;  // the command sent to the robot
  // This robot's cycles lost (the recorder's queue was full) just before this one.
  std::uint32_t dropped_before = 0;

  // The input as the planner got it (readings point into this cycle).
  [[nodiscard]] core::PlannerInput input() const;
  // A cycle from what a planner step took and gave (the readings are copied).
  static PlannerCycle from(const core::PlannerInput& input, const core::PlannerOutput& output,
                           std::int64_t now_ns, std::string robot_id, std::uint32_t cycle);
  // A cycle from a CycleFrame and its readings (a ByteRing frame: cycle_frame.hpp). Throws
  // std::invalid_argument when the bytes are not one.
  static PlannerCycle from_frame(std::span<const std::uint8_t> frame, std::uint32_t cycle,
                                 std::uint32_t* config_generation = nullptr);
};

// The ros2msg schema of fuzzynav_msgs/msg/PlannerCycle (with its dependencies).
ros2::Schema planner_cycle_schema();

// One whole message (the writer reset first); returns the writer's bytes.
std::span<const std::uint8_t> encode(CdrWriter& w, const PlannerCycle& c);
// Throws CdrError (cdr_reader.hpp) for a malformed message or values out of their enums.
PlannerCycle decode_planner_cycle(std::span<const std::uint8_t> bytes);

// Every field equal, doubles and floats bit for bit (point_danger up to point_count).
bool bitwise_equal(const PlannerCycle& a, const PlannerCycle& b);
bool bitwise_equal(const core::Command& a, const core::Command& b);

// Writes a recording of one or more robots: per robot /ROBOT/planner_cycle, /ROBOT/cmd_vel (the
// command sent) and /ROBOT/pose, their channels added when the robot first appears.
class PlannerCycleWriter {
 public:
  // Opens `path` (McapWriter::open) and writes the configuration metadata, and `extra`
  // metadata records after it (name -> values).
  PlannerCycleWriter(const std::string& path,
                     const std::map<std::string, std::string>& config_metadata,
                     const McapOptions& options = {},
                     const std::map<std::string, McapWriter::Metadata>& extra = {});
  // One robot's recording (fuzzynav-sim --record): write(input, output, now_ns) records it.
  PlannerCycleWriter(const std::string& path, std::string robot_id,
                     const std::map<std::string, std::string>& config_metadata);
  // A step of the one robot: planner_calls kCallStep (kCallReset too on the first).
  void write(const core::PlannerInput& input, const core::PlannerOutput& output,
             std::int64_t now_ns);
  // Any robot's cycle; `c.cycle` is set to its index in this file.
  void write(PlannerCycle& c);
  void flush() { mcap_.flush(); }
  void close();  // summary and footer; the destructor does it too (without throwing)
  [[nodiscard]] std::uint32_t cycles() const { return cycle_; }
  [[nodiscard]] McapStatistics statistics() const { return mcap_.statistics(); }
  [[nodiscard]] const std::string& path() const { return mcap_.path(); }

 private:
  struct Channels {
    std::uint16_t cycle = 0, cmd = 0, pose = 0;
  };
  Channels& channels_of(const std::string& robot_id);

  McapWriter mcap_;
  CdrWriter cdr_;
  std::string robot_id_;  // the one robot's, for write(input, output, now_ns)
  std::uint16_t cycle_schema_ = 0, twist_schema_ = 0, pose_schema_ = 0;
  std::map<std::string, Channels, std::less<>> channels_;
  std::uint32_t cycle_ = 0;
};

// A recording read back: every PlannerCycle message of every robot in file order, the
// configuration metadata, and whether the file was complete.
struct RecordedCycles {
  std::vector<PlannerCycle> cycles;
  std::map<std::string, std::string> config;  // empty when the file has none
  bool complete = false;
  std::uint32_t chunks = 0;
};
// Throws McapReadError or CdrError (the message's log time and index in the text).
RecordedCycles read_planner_cycles(const std::string& path);

}  // namespace fuzzynav::record
