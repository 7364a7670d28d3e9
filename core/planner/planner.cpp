#include "core/planner/planner.hpp"

#include <atomic>

namespace fuzzynav::core {

Planner::Planner() noexcept {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace fuzzynav::core
