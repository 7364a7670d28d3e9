#pragma once
// The one planner interface of fuzzynav: step(input, state, now) -> output.
//
// Data flow:  PlannerInput (range readings in the robot frame, pose and goal in the world
// frame, robot limits)  ──step──▶  PlannerOutput (command, status, diagnostics).
// Every planner (the paper's fuzzy planner, Khatib's APF, VFH+) implements it. A step never
// allocates, throws, reads a clock or does I/O: time is the `now_ns` argument and every bit of
// memory between steps lives in the caller-owned PlannerState.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

namespace fuzzynav::core {

// Upper bound on readings per step; the DDS types bound their sequences to the same value.
inline constexpr std::size_t kMaxReadings = 256;

// One range sensor reading (a sonar cone or a narrow lidar-like beam), robot frame:
// x forward, y left, angles counter-clockwise in (-pi, pi].
struct RangeReading {
  double bearing_rad = 0.0;  // sensor axis relative to the robot's heading
  double mount_x_m = 0.0;    // sensor origin in the robot frame
  double mount_y_m = 0.0;
  double range_m = 0.0;         // measured range from the sensor origin
  double min_range_m = 0.0;     // below: invalid (blind zone)
  double max_range_m = 5.0;     // at or above: nothing seen within reach
  double cone_width_rad = 0.0;  // full opening angle; 0 for a narrow beam
  bool valid = false;           // the sensor's own validity flag
};

struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;  // world frame heading
};

struct Goal {
  double x_m = 0.0;
  double y_m = 0.0;
  double tolerance_m = 0.5;  // reached when |robot - goal| <= tolerance
  bool active = false;       // false: no goal set
};

enum class DriveType : std::uint8_t { kDifferential, kAckermann };

struct RobotLimits {
  double radius_m = 0.3;  // disc radius: clearance = range - radius
  double max_linear_mps = 0.5;
  double max_angular_radps = 1.5;
  double max_linear_accel_mps2 = 1.0;
  double max_angular_accel_radps2 = 3.0;
  DriveType drive = DriveType::kDifferential;
  double wheelbase_m = 0.4;    // Ackermann only
  double max_steer_rad = 0.6;  // Ackermann only
};

// The physically meaningful range of each limit: what a planner accepts (outside it a step
// refuses with kInvalidInput) and what every configuration schema accepts for the same key
// (planner.yaml, fuzzynavd.yaml overrides). A turn rate of 1e-300 rad/s is no robot's limit but
// a config error; within these bounds the command mapping meets every limit exactly.
struct LimitRange {
  double min;
  double max;
  constexpr bool contains(double v) const noexcept { return v >= min && v <= max; }  // NaN: no
};
struct RobotLimitBounds {
  LimitRange radius_m{0.01, 5.0};
  LimitRange max_linear_mps{0.01, 5.0};
  LimitRange max_angular_radps{0.05, 10.0};
  LimitRange max_linear_accel_mps2{0.05, 20.0};
  LimitRange max_angular_accel_radps2{0.1, 50.0};
  LimitRange wheelbase_m{0.05, 5.0};
  LimitRange max_steer_rad{0.05, 1.5};
};
inline constexpr RobotLimitBounds kRobotLimitBounds{};

// Every limit within kRobotLimitBounds (the Ackermann ones only for an Ackermann drive).
constexpr bool limits_valid(const RobotLimits& l) noexcept {
  const RobotLimitBounds& b = kRobotLimitBounds;
  return b.radius_m.contains(l.radius_m) && b.max_linear_mps.contains(l.max_linear_mps) &&
         b.max_angular_radps.contains(l.max_angular_radps) &&
         b.max_linear_accel_mps2.contains(l.max_linear_accel_mps2) &&
         b.max_angular_accel_radps2.contains(l.max_angular_accel_radps2) &&
         (l.drive == DriveType::kDifferential ||
          (l.drive == DriveType::kAckermann && b.wheelbase_m.contains(l.wheelbase_m) &&
           b.max_steer_rad.contains(l.max_steer_rad)));
}

struct PlannerInput {
  std::span<const RangeReading> readings;  // at most kMaxReadings are used, extra are ignored
  Pose2D pose;
  double linear_mps = 0.0;     // current measured (or last commanded) velocity, for the
  double angular_radps = 0.0;  // acceleration limits of the command mapping
  Goal goal;
  RobotLimits limits;
  bool inputs_stale = false;  // set by the caller (daemon) when sonar or pose is too old
};

enum class PlannerStatus : std::uint8_t {
  kOk,
  kGoalReached,
  kNoGoal,
  kInvalidInput,  // pose or limits not finite, or no usable reading at all
  kStaleInput,
  kNoRuleFired,  // the fuzzy engine produced no output: the default (stop) was used
  kTrapped,      // trap detected; with escape enabled the command is the escape behaviour
  kNoPath,       // mode navigator: the search over what was sensed found no way to the goal
};

std::string_view to_string(PlannerStatus s) noexcept;

enum class PlannerMode : std::uint8_t { kGoalSeeking, kAvoiding, kEscaping, kStopped };

std::string_view to_string(PlannerMode m) noexcept;

struct Command {
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  double steering = 0.0;  // normalised steering tau in [-1, 1], positive = left
};

struct Diagnostics {
  std::array<float, kMaxReadings> point_danger{};  // per reading, [0, 1]; 0 for invalid
  std::size_t point_count = 0;
  std::size_t invalid_readings = 0;
  double max_danger = 0.0;      // highest per-point dangerousness, [0, 1]
  double goal_danger = 0.0;     // the goal's dangerousness, [0, 1]
  double goal_attention = 1.0;  // weight of goal seeking against avoidance, [0, 1]
  double goal_distance_m = 0.0;
  PlannerMode mode = PlannerMode::kStopped;
  std::uint32_t trap_events = 0;
  // mode navigator: the subgoal the goal unit seeks (world frame), points from the memory.
  bool has_subgoal = false;
  double subgoal_x_m = 0.0;
  double subgoal_y_m = 0.0;
  std::uint16_t memory_points = 0;
  std::uint32_t searches = 0;
};

struct PlannerOutput {
  Command command;
  PlannerStatus status = PlannerStatus::kNoGoal;
  Diagnostics diag;
};

// Per-reading memory that spares recomputing what a reading repeats from one step to the next
// (the cos and sin of a fixed sensor bearing; the fuzzy planner's level 1 and 2 results for a
// point whose inputs fall in the same flat region or repeat exactly). Each entry is checked
// against the inputs it was computed from, so results are bit-identical to recomputing.
// 88 bytes per reading, 22.5 kB per robot.
inline constexpr std::size_t kMemoReadings = kMaxReadings;
struct ReadingMemo {
  // The result of a two-input rule base: valid for inputs whose flat-region index (>= 0)
  // equals `region`, or, outside any flat region (-1), that equal `in`; -2 matches nothing.
  struct Evaluation {
    double in[2] = {0.0, 0.0};
    double out = 0.0;
    std::int8_t region[2] = {-2, -2};
  };
  double bearing_rad = std::numeric_limits<double>::quiet_NaN();  // of the cached cos/sin
  double cos_bearing = 1.0;
  double sin_bearing = 0.0;
  std::array<Evaluation, 2> fuzzy{};  // levels 1 and 2
};

struct NavigationState;  // navigator.hpp

// All memory a planner keeps between steps, owned by the caller (one per robot).
// Planners may only read and write the fields documented for them.
struct PlannerState {
  // mode navigator: the obstacle memory and way search of this robot, allocated by the caller
  // (make_navigation_state()) and only pointed at here; a navigator step without one refuses
  // with kInvalidInput. The navigator resets it itself on a new goal.
  NavigationState* navigation = nullptr;
  Command last_command;            // for acceleration limits
  std::int64_t last_step_ns = -1;  // -1: first step
  // Trap detection (progress to the goal stalls, or oscillation) and escape.
  double best_goal_distance_m = 1e300;
  std::int64_t best_progress_ns = 0;
  double heading_integral_rad = 0.0;
  std::uint32_t trap_events = 0;
  bool escaping = false;
  std::int8_t escape_side = 0;  // +1 follow the boundary on the left, -1 on the right
  double escape_start_goal_distance_m = 0.0;
  std::int64_t escape_start_ns = 0;
  // VFH+ binary histogram with hysteresis (one bit per sector).
  std::array<std::uint8_t, 128> vfh_binary{};
  double vfh_previous_direction_rad = 0.0;
  // Per-reading memory (perception: bearings; fuzzy: its rule-base results, valid only for
  // the planner instance whose id is memo_owner; another one clears them first).
  std::uint64_t memo_owner = 0;
  std::array<ReadingMemo, kMemoReadings> memo{};
};

class Planner {
 public:
  virtual ~Planner() = default;
  // Real-time safe: no allocation, no exception, no clock, no I/O. Always returns a finite
  // command; on any doubt it is a stop with a status saying why.
  virtual PlannerOutput step(const PlannerInput& input, PlannerState& state,
                             std::int64_t now_ns) const noexcept = 0;
  virtual std::string_view name() const noexcept = 0;
};

}  // namespace fuzzynav::core
