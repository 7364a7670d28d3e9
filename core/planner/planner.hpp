#pragma once
// The one planner interface of fuzzynav: step(input, state, now) -> output.
//
// Data flow:  PlannerInput (range readings in the robot frame, pose and goal in the world
// frame, robot limits)  ──step──▶  PlannerOutput (command, status, diagnostics).
// Every planner (the paper's fuzzy planner, Khatib's APF, VFH+) implements it. A step never
// allocates, throws, reads a clock or does I/O: time is the `now_ns` argument and every bit of
// memory between steps lives in a PlannerState, made by the planner (make_state(), which
// allocates) and owned by the caller, one per robot. The caller reports what happens between
// steps through new_goal(), stopped() and reset(), which are real-time safe too.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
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
  // Fuzzy planner: per reading, its level-2 steering tau in [-1, 1] (positive = left), the
  // point's vote before the dangerousness-weighted mean; 0 for invalid readings and for APF and
  // VFH+, which steer differently.
  std::array<float, kMaxReadings> point_steering{};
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

// A cell of a planner's obstacle memory: its centre, world frame (for viewers).
struct MapCell {
  float x_m = 0.0F;
  float y_m = 0.0F;
};

class Planner;

// All memory a planner keeps between steps for one robot. Each planner has its own kind of
// state (LocalState and the planners' own, local_state.hpp), made by Planner::make_state() and
// owned by the caller; this base only records which planner instance made it (Planner::id()).
// A planner refuses a state another one made: the memory of one planner (other rules, other
// parameters) means nothing to another.
class PlannerState {
 public:
  virtual ~PlannerState() = default;
  PlannerState(const PlannerState&) = delete;
  PlannerState& operator=(const PlannerState&) = delete;

  // The id of the planner that made this state.
  std::uint64_t owner() const noexcept { return owner_; }

 protected:
  explicit PlannerState(const Planner& maker) noexcept;

 private:
  std::uint64_t owner_;
};

class Planner {
 public:
  Planner() noexcept;  // takes the next unique id
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // A fresh state for one robot. Allocates: call it off the real-time path (at start-up, or
  // with a new configuration before it is handed to the control thread).
  virtual std::unique_ptr<PlannerState> make_state() const = 0;

  // Real-time safe: no allocation, no exception, no clock, no I/O. Always returns a finite
  // command; on any doubt it is a stop with a status saying why. A state made by another
  // planner gives a stop with kInvalidInput and is left untouched.
  virtual PlannerOutput step(const PlannerInput& input, PlannerState& state,
                             std::int64_t now_ns) const noexcept = 0;

  // What the caller tells the planner about a robot between steps. Real-time safe, no
  // allocation; a state made by another planner is left untouched.
  // A new goal was set: progress towards it is measured anew (from now_ns).
  virtual void new_goal(PlannerState& state, const Goal& goal,
                        std::int64_t now_ns) const noexcept = 0;
  // The caller commanded a stop instead of stepping the planner (stale or invalid input, no
  // goal, shutdown): the next step ramps up from rest.
  virtual void stopped(PlannerState& state) const noexcept = 0;
  // Another robot takes the state over: everything is forgotten, as in a fresh make_state().
  virtual void reset(PlannerState& state) const noexcept = 0;

  virtual std::string_view name() const noexcept = 0;

  // For viewers: copies the occupied cells of the state's obstacle memory (mode navigator)
  // into `out`, evenly thinned when there are more, and returns how many; `resolution_m` is
  // set to the cell side (0 when there is no memory: other planners and modes, or a state
  // another planner made). Real-time safe: no allocation, O(cells of the window).
  virtual std::size_t occupied_cells(const PlannerState& state, std::span<MapCell> out,
                                     float& resolution_m) const noexcept;

  // Unique per planner instance in the process.
  std::uint64_t id() const noexcept { return id_; }
  bool owns(const PlannerState& state) const noexcept { return state.owner() == id_; }

 protected:
  // `state` as the planner's own state type S, or nullptr when another planner made it.
  // Sound as long as only this planner's make_state() gives a state its id (the local
  // planners' state types can be constructed by their planner only).
  template <typename S>
  S* own(PlannerState& state) const noexcept {
    return owns(state) ? static_cast<S*>(&state) : nullptr;
  }
  template <typename S>
  const S* own(const PlannerState& state) const noexcept {
    return owns(state) ? static_cast<const S*>(&state) : nullptr;
  }

 private:
  std::uint64_t id_;
};

inline PlannerState::PlannerState(const Planner& maker) noexcept : owner_(maker.id()) {}

}  // namespace fuzzynav::core
