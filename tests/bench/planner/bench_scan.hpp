#pragma once
// The scan both planner benchmarks time: a ring of readings that all see an obstacle (the
// worst case: no reading is skipped as "nothing seen"), re-noised every step by up to +-1 cm
// as from a real sensor, so that no planner is timed on a scan it has seen before (the fuzzy
// planner reuses results for equal inputs).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include "core/planner/fuzzy_planner.hpp"
#include "core/planner/planner_factory.hpp"

namespace fuzzynav::core::bench {

// near: every point within 0.9 m of range, inside every term's slope of level 1's distance
// (no flat region: the fuzzy planner's worst case); otherwise 0.4-2.0 m, 10 of 16 points
// beyond the last vertex of level 1's "far" (the clearance no longer matters there).
inline std::vector<RangeReading> cluttered_ring(std::size_t n, bool near = false) {
  std::vector<RangeReading> ring(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double b =
        std::remainder(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n),
                       2.0 * std::numbers::pi);
    ring[i].bearing_rad = b;
    ring[i].mount_x_m = 0.2 * std::cos(b);
    ring[i].mount_y_m = 0.2 * std::sin(b);
    ring[i].range_m = near ? 0.3 + 0.6 * std::abs(std::sin(3.0 * b + 0.3))
                           : 0.4 + 1.6 * std::abs(std::sin(3.0 * b + 0.3));
    ring[i].min_range_m = 0.02;
    ring[i].max_range_m = 5.0;
    ring[i].valid = true;
  }
  return ring;
}

// The planner under test: `kind` in `mode`, or (every_point) the fuzzy planner evaluating every
// point without its shortcuts (the reference).
inline std::unique_ptr<const Planner> make_bench_planner(PlannerConfig config, PlannerKind kind,
                                                         bool every_point,
                                                         TrapMode mode = TrapMode::kPaper) {
  config.kind = kind;
  config.mode = mode;
  if (every_point)
    return std::make_unique<const FuzzyPlanner>(config, FuzzyPlanner::Options{false});
  return make_planner(config);
}

// Steps `planner` at 10 Hz towards a fixed goal on the ring re-noised every step, with a small
// pose change that keeps the trap detector in its normal (progressing) branch. drive: the
// robot moves 5 cm per step instead (mode navigator: the memory rolls, searches meet new
// cells), back to the start every 10 m.
class BenchScenario {
 public:
  BenchScenario(const Planner& planner, std::size_t readings, bool near, const RobotLimits& limits,
                bool drive = false)
      : planner_(planner),
        state_(planner.make_state()),
        clean_(cluttered_ring(readings, near)),
        ring_(clean_),
        drive_(drive) {
    in_.readings = ring_;
    in_.goal = Goal{drive ? 30.0 : 6.0, 2.0, 0.5, true};
    in_.limits = limits;
  }
  PlannerOutput step() {
    now_ns_ += 100'000'000;
    const std::int64_t k = now_ns_ / 100'000'000;
    in_.pose.x_m = drive_ ? 0.05 * static_cast<double>(k % 200)
                          : 1e-3 * static_cast<double>(now_ns_ % 1'000'000'000 / 100'000'000);
    for (std::size_t i = 0; i < ring_.size(); ++i) {
      noise_ = noise_ * 6364136223846793005ULL + 1442695040888963407ULL;
      ring_[i].range_m =
          clean_[i].range_m + 0.01 * (static_cast<double>(noise_ >> 11) * 0x1p-53 - 0.5) * 2.0;
    }
    return planner_.step(in_, *state_, now_ns_);
  }

 private:
  const Planner& planner_;
  std::unique_ptr<PlannerState> state_;  // in mode navigator with its memory and search
  std::vector<RangeReading> clean_;
  std::vector<RangeReading> ring_;
  PlannerInput in_;
  bool drive_ = false;
  std::int64_t now_ns_ = 0;
  std::uint64_t noise_ = 1;  // LCG state
};

}  // namespace fuzzynav::core::bench
