#pragma once
// Scenarios for planner tests: a sonar ring, obstacles placed as readings, a fake clock.
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/planner/local_state.hpp"
#include "core/planner/planner_factory.hpp"

namespace fuzzynav::core::testing {

inline constexpr double kPi = std::numbers::pi;
inline constexpr std::int64_t kStepNs = 100'000'000;  // 10 Hz
inline const std::string kPlannerYaml = std::string(FUZZYNAV_SOURCE_DIR) + "/config/planner.yaml";

inline PlannerConfig shipped_config(PlannerKind kind, TrapMode mode = TrapMode::kEscape) {
  PlannerConfig c = load_planner_config(kPlannerYaml);
  c.kind = kind;
  c.mode = mode;
  return c;
}

// A ring of `n` sonars at the robot centre, all seeing nothing (max range).
inline std::vector<RangeReading> empty_ring(std::size_t n = 16, double max_range_m = 5.0) {
  std::vector<RangeReading> ring(n);
  for (std::size_t i = 0; i < n; ++i) {
    RangeReading& r = ring[i];
    r.bearing_rad =
        std::remainder(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n), 2.0 * kPi);
    r.range_m = max_range_m;
    r.min_range_m = 0.02;
    r.max_range_m = max_range_m;
    r.cone_width_rad = 0.4;
    r.valid = true;
  }
  return ring;
}

// The reading of the ring whose bearing is closest to `bearing_rad` sees something at range.
inline void see(std::vector<RangeReading>& ring, double bearing_rad, double range_m) {
  std::size_t best = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (std::abs(std::remainder(ring[i].bearing_rad - bearing_rad, 2.0 * kPi)) <
        std::abs(std::remainder(ring[best].bearing_rad - bearing_rad, 2.0 * kPi))) {
      best = i;
    }
  }
  ring[best].range_m = range_m;
}

// A fresh state made by `planner` (every planner here is a LocalPlanner), as the LocalState
// it is, so that tests can set and read its fields.
inline std::unique_ptr<LocalState> local_state(const Planner& planner) {
  std::unique_ptr<PlannerState> state = planner.make_state();
  auto& local = dynamic_cast<LocalState&>(*state);  // throws std::bad_cast otherwise
  (void)state.release();
  return std::unique_ptr<LocalState>(&local);
}

// Robot at the origin heading +x, goal at (gx, gy).
inline PlannerInput make_input(const std::vector<RangeReading>& ring, double gx, double gy,
                               const PlannerConfig& config) {
  PlannerInput in;
  in.readings = ring;
  in.goal = Goal{gx, gy, 0.5, true};
  in.limits = config.limits;
  return in;
}

// Steps `n` times at 10 Hz (fake clock from `start_ns`) and returns the last output.
inline PlannerOutput step_n(const Planner& planner, const PlannerInput& in, PlannerState& state,
                            int n, std::int64_t start_ns = 0) {
  PlannerOutput out;
  for (int i = 0; i < n; ++i) out = planner.step(in, state, start_ns + i * kStepNs);
  return out;
}

}  // namespace fuzzynav::core::testing
