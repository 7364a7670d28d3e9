#include "core/planner/planner.hpp"

#include <atomic>

namespace fuzzynav::core {

Planner::Planner() noexcept {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id.fetch_add(1, std::memory_order_relaxed);
}

std::size_t Planner::occupied_cells(const PlannerState& /*state*/, std::span<MapCell> /*out*/,
                                    float& resolution_m) const noexcept {
  resolution_m = 0.0F;
  return 0;
}

}  // namespace fuzzynav::core
