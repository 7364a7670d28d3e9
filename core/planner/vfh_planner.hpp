#pragma once
// VFH+ (Ulrich and Borenstein, ICRA 1998), the classical sonar peer: obstacle points enter a
// polar histogram with magnitude c^2 (a - b d^2) (c = 1; the sector keeps the largest), enlarged by
// the robot radius plus a safety distance; the binary histogram applies hysteresis (memory in
// VfhPlanner::State); the masked histogram (sectors fixed in the world frame) removes directions
// the robot cannot reach on its current turning circles; the candidate directions of the free
// valleys are scored by the cost
//   g = mu_target * D(c, target) + mu_heading * D(c, heading) + mu_previous * D(c, previous).
#include <array>
#include <cstdint>
#include <memory>

#include "core/planner/local_planner.hpp"

namespace fuzzynav::core {

class VfhPlanner final : public LocalPlanner {
 public:
  static constexpr std::size_t kMaxSectors = 128;

  // LocalState and the histogram's memory.
  struct State final : LocalState {
    // The binary histogram with hysteresis, one entry per sector (fixed in the world frame).
    std::array<std::uint8_t, kMaxSectors> binary{};
    double previous_direction_rad = 0.0;  // world frame

   private:
    friend class VfhPlanner;
    explicit State(const VfhPlanner& maker) noexcept : LocalState(maker) {}
  };

  explicit VfhPlanner(const PlannerConfig& config) : LocalPlanner(config) {}
  std::string_view name() const noexcept override { return "vfh"; }

 protected:
  std::unique_ptr<LocalState> make_local_state() const override;
  void reset_local(LocalState& state) const noexcept override;
  PlanResult plan(const Perception& perception, const PlannerInput& input, LocalState& state,
                  Diagnostics& diag) const noexcept override;
};

}  // namespace fuzzynav::core
