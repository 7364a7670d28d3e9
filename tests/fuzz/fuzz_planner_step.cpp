// Sample validation and planner steps from arbitrary bytes decoded as the samples the daemon
// receives: sonar scans (counts beyond the wire bound, NaN/inf/negative ranges, bearings, cone
// widths), poses and goals, over several steps with fuzzer-chosen clock steps (backwards too).
//
// A header byte picks the planner (fuzzy/APF/VFH+ x paper/escape/navigator, built once from
// config/planner.yaml), the robot limits (three valid sets or fuzzed values) and whether the
// samples pass through server/control/input_validation.cpp first, as in the daemon, or reach
// the planner raw (the planner promises a finite command for any input).
//
// Properties: the command is finite; |steering| <= 1; with valid limits |v| and |omega| are
// within them; a stop status comes with a zero command; diagnostics are in their ranges.
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/planner/planner_factory.hpp"
#include "server/control/input_validation.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace fuzzynav::core;
namespace control = fuzzynav::server::control;
namespace transport = fuzzynav::server::transport;
using fuzzynav::fuzz::number;

// Raw inputs may exceed the bound: the planner must ignore readings past kMaxReadings.
constexpr std::size_t kRawCapacity = kMaxReadings + 64;
constexpr double kMaxRangeM = 100.0;  // inputs.max_range_m of config/fuzzynavd.yaml
constexpr int kMaxSteps = 8;

struct Fixture {
  std::vector<std::unique_ptr<Planner>> planners;
  std::vector<std::unique_ptr<PlannerState>> states;  // one per planner, reset per input
  std::array<RobotLimits, 3> limits;
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture fx;
    const PlannerConfig base =
        load_planner_config(std::string(FUZZYNAV_SOURCE_DIR) + "/config/planner.yaml");
    for (const PlannerKind kind : {PlannerKind::kFuzzy, PlannerKind::kApf, PlannerKind::kVfh}) {
      for (const TrapMode mode : {TrapMode::kPaper, TrapMode::kEscape, TrapMode::kNavigator}) {
        PlannerConfig c = base;
        c.kind = kind;
        c.mode = mode;
        fx.planners.push_back(make_planner(c));
        fx.states.push_back(fx.planners.back()->make_state());
      }
    }
    fx.limits[0] = base.limits;
    fx.limits[1] = RobotLimits{};  // the smallest accepted robot, slow
    fx.limits[1].radius_m = kRobotLimitBounds.radius_m.min;
    fx.limits[2] = base.limits;
    fx.limits[2].drive = DriveType::kAckermann;
    return fx;
  }();
  return f;
}

// Mostly plausible values in [lo, hi], sometimes the values that break arithmetic.
double value(FuzzedDataProvider& fdp, double lo, double hi) {
  const auto pick = fdp.ConsumeIntegral<std::uint8_t>();
  if (pick < std::size(fuzzynav::fuzz::kSpecialValues)) return fuzzynav::fuzz::kSpecialValues[pick];
  if (pick < 20) return fdp.ConsumeFloatingPoint<double>();
  if (pick < 30) return pick % 2 == 0 ? lo : hi;
  return fdp.ConsumeFloatingPointInRange<double>(lo, hi);
}

RobotLimits fuzzed_limits(FuzzedDataProvider& fdp) {
  RobotLimits l;
  l.radius_m = value(fdp, 0.0, 1.0);
  l.max_linear_mps = value(fdp, 0.0, 3.0);
  l.max_angular_radps = value(fdp, 0.0, 6.0);
  l.max_linear_accel_mps2 = value(fdp, 0.0, 5.0);
  l.max_angular_accel_radps2 = value(fdp, 0.0, 10.0);
  l.drive = fdp.ConsumeBool() ? DriveType::kAckermann : DriveType::kDifferential;
  l.wheelbase_m = value(fdp, 0.0, 2.0);
  l.max_steer_rad = value(fdp, 0.0, 1.5);
  return l;
}

RangeReading reading(FuzzedDataProvider& fdp) {
  RangeReading r;
  r.bearing_rad = value(fdp, -M_PI, M_PI);
  r.mount_x_m = value(fdp, -0.5, 0.5);
  r.mount_y_m = value(fdp, -0.5, 0.5);
  r.range_m = value(fdp, 0.0, 6.0);
  r.min_range_m = value(fdp, 0.0, 0.3);
  r.max_range_m = value(fdp, 0.0, 8.0);
  r.cone_width_rad = value(fdp, 0.0, 0.6);
  r.valid = fdp.ConsumeIntegral<std::uint8_t>() >= 32;
  return r;
}

std::uint32_t count(FuzzedDataProvider& fdp) {
  const auto pick = fdp.ConsumeIntegral<std::uint8_t>();
  if (pick < 8) return fdp.ConsumeIntegral<std::uint32_t>();  // any wire value
  if (pick < 40) return fdp.ConsumeIntegralInRange<std::uint32_t>(0, kRawCapacity);
  return fdp.ConsumeIntegralInRange<std::uint32_t>(1, 24);
}

bool is_stop(PlannerStatus s) {
  return s == PlannerStatus::kGoalReached || s == PlannerStatus::kNoGoal ||
         s == PlannerStatus::kInvalidInput || s == PlannerStatus::kStaleInput ||
         s == PlannerStatus::kNoRuleFired;
}

bool unit_interval(double v) {
  return std::isfinite(v) && v >= 0.0 && v <= 1.0;
}

void check(const PlannerOutput& out, const PlannerInput& input, bool valid_limits,
           std::string_view planner) {
  const Command& c = out.command;
  const std::string what = std::string(planner) + ", status " + std::string(to_string(out.status)) +
                           ": v " + number(c.linear_mps) + " m/s, omega " +
                           number(c.angular_radps) + " rad/s, steering " + number(c.steering);
  FUZZ_CHECK(
      std::isfinite(c.linear_mps) && std::isfinite(c.angular_radps) && std::isfinite(c.steering),
      "non-finite command: " + what);
  FUZZ_CHECK(std::abs(c.steering) <= 1.0, "steering outside [-1, 1]: " + what);
  FUZZ_CHECK(static_cast<unsigned>(out.status) <= static_cast<unsigned>(PlannerStatus::kNoPath),
             "status out of its enum");
  if (valid_limits) {
    // Exact: within the accepted bounds (kRobotLimitBounds) the mapping meets every limit.
    FUZZ_CHECK(std::abs(c.linear_mps) <= input.limits.max_linear_mps,
               "speed beyond max_linear_mps " + number(input.limits.max_linear_mps) + ": " + what);
    FUZZ_CHECK(std::abs(c.angular_radps) <= input.limits.max_angular_radps,
               "turn rate beyond max_angular_radps " + number(input.limits.max_angular_radps) +
                   ": " + what);
  } else if (!input.inputs_stale) {
    FUZZ_CHECK(out.status == PlannerStatus::kInvalidInput, "invalid limits not refused: " + what);
  }
  if (is_stop(out.status)) {
    FUZZ_CHECK(c.linear_mps == 0.0 && c.angular_radps == 0.0, "stop status, moving: " + what);
  }
  if (out.status == PlannerStatus::kNoPath) {  // looks around in place, or stands still
    FUZZ_CHECK(c.linear_mps == 0.0, "no_path, driving: " + what);
  }
  if (input.inputs_stale) {
    FUZZ_CHECK(out.status == PlannerStatus::kStaleInput, "stale input not refused: " + what);
  }
  const Diagnostics& d = out.diag;
  FUZZ_CHECK(d.point_count <= kMaxReadings && d.invalid_readings <= d.point_count,
             "reading counts out of bounds: " + std::to_string(d.point_count) + " points, " +
                 std::to_string(d.invalid_readings) + " invalid");
  FUZZ_CHECK(unit_interval(d.max_danger) && unit_interval(d.goal_danger) &&
                 unit_interval(d.goal_attention),
             "diagnostics outside [0, 1]: max_danger " + number(d.max_danger) + ", goal_danger " +
                 number(d.goal_danger) + ", goal_attention " + number(d.goal_attention));
  for (std::size_t i = 0; i < d.point_count; ++i) {
    const auto danger = static_cast<double>(d.point_danger[i]);
    FUZZ_CHECK(unit_interval(danger),
               "point_danger[" + std::to_string(i) + "] = " + number(danger));
  }
}

// Samples of one cycle, as the transport hands them to the control loop.
struct Cycle {
  transport::SonarSample sonar;
  std::array<RangeReading, kRawCapacity> raw{};  // readings past the wire bound
  transport::PoseSample pose;
  transport::GoalSample goal;
  bool stale = false;
  std::int64_t dt_ns = 0;
};

void decode(FuzzedDataProvider& fdp, Cycle& c) {
  c.sonar.reading_count = count(fdp);
  c.sonar.received_count = fdp.ConsumeBool() ? c.sonar.reading_count : count(fdp);
  const std::size_t n = std::min<std::size_t>(c.sonar.reading_count, kRawCapacity);
  for (std::size_t i = 0; i < n; ++i) {
    c.raw[i] = reading(fdp);
    if (i < kMaxReadings) c.sonar.readings[i] = c.raw[i];
  }
  c.pose.pose = Pose2D{value(fdp, -20.0, 20.0), value(fdp, -20.0, 20.0), value(fdp, -7.0, 7.0)};
  c.pose.linear_mps = value(fdp, -1.0, 1.0);
  c.pose.angular_radps = value(fdp, -3.0, 3.0);
  c.goal.goal = Goal{value(fdp, -20.0, 20.0), value(fdp, -20.0, 20.0), value(fdp, 0.0, 1.0),
                     fdp.ConsumeIntegral<std::uint8_t>() >= 16};
  c.stale = fdp.ConsumeIntegral<std::uint8_t>() < 8;
  const auto pick = fdp.ConsumeIntegral<std::uint8_t>();
  c.dt_ns = pick < 8 ? fdp.ConsumeIntegral<std::int64_t>()
                     : fdp.ConsumeIntegralInRange<std::int64_t>(-100'000'000, 2'000'000'000);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  (void)fixture();  // load the rule bases before the first input
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Fixture& fx = fixture();
  FuzzedDataProvider fdp(data, size);
  const std::size_t pick = fdp.ConsumeIntegralInRange<std::size_t>(0, fx.planners.size() - 1);
  const Planner& planner = *fx.planners[pick];
  PlannerState& state = *fx.states[pick];
  planner.reset(state);  // a new robot, as the daemon's slot
  const auto limits_pick = fdp.ConsumeIntegralInRange<std::size_t>(0, fx.limits.size());
  const RobotLimits limits =
      limits_pick < fx.limits.size() ? fx.limits[limits_pick] : fuzzed_limits(fdp);
  const bool valid_limits = limits_valid(limits);
  const bool validate = fdp.ConsumeBool();
  const int steps = fdp.ConsumeIntegralInRange<int>(1, kMaxSteps);
  std::int64_t now_ns = fdp.ConsumeIntegral<std::int64_t>();

  static Cycle cycle;  // 30 KiB: not on the stack
  static std::array<RangeReading, kMaxReadings> validated{};
  for (int k = 0; k < steps && fdp.remaining_bytes() > 0; ++k) {
    cycle = Cycle{};
    decode(fdp, cycle);
    if (__builtin_add_overflow(now_ns, cycle.dt_ns, &now_ns)) now_ns = cycle.dt_ns;

    PlannerInput input;
    input.limits = limits;
    input.inputs_stale = cycle.stale;
    if (validate) {
      std::size_t n = kMaxReadings + 1;
      const control::InputFault sonar_fault =
          control::validate_sonar(cycle.sonar, kMaxRangeM, validated, n);
      if (sonar_fault != control::InputFault::kNone) {
        FUZZ_CHECK(n == 0, "a refused scan reported " + std::to_string(n) + " readings");
      }
      if (sonar_fault != control::InputFault::kNone ||
          control::validate_pose(cycle.pose) != control::InputFault::kNone ||
          control::validate_goal(cycle.goal) != control::InputFault::kNone) {
        planner.stopped(state);  // the daemon's safe stop
        continue;
      }
      FUZZ_CHECK(n == cycle.sonar.reading_count && n >= 1 && n <= kMaxReadings,
                 "validated scan count " + std::to_string(n));
      input.readings = std::span<const RangeReading>(validated.data(), n);
    } else {
      input.readings = std::span<const RangeReading>(
          cycle.raw.data(), std::min<std::size_t>(cycle.sonar.reading_count, kRawCapacity));
    }
    input.pose = cycle.pose.pose;
    input.linear_mps = cycle.pose.linear_mps;
    input.angular_radps = cycle.pose.angular_radps;
    input.goal = cycle.goal.goal;
    const PlannerOutput out = planner.step(input, state, now_ns);
    check(out, input, valid_limits, planner.name());
  }
  return 0;
}
