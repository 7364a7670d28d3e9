#pragma once
// The navigator's way search: A* over a snapshot of the obstacle memory's window, unknown
// counted as free, from the robot to the goal, or to the window's border when the goal lies
// beyond it (the rest of the way is costed as straight, which is what "unknown is free" says).
//
// Cost per metre of a cell: 1 + clearance_weight * max(0, 1 - extra / clearance_band_m), with
// extra = clearance - robot radius, so the way keeps to the middle of gaps; cells closer than
// radius - footprint_margin_m to an obstacle are lethal (except near the start, so a robot
// that already stands too close can leave). The heuristic (straight distance to the goal less
// its tolerance) is admissible and consistent: the way found is the cheapest on the grid.
//
// Work is bounded: begin() takes the snapshot (a chamfer distance transform, O(cells)) and
// run(budget) expands at most `budget` cells, so a search may span several control steps while
// each step stays within its budget. Allocation happens in the constructor only.
#include <cstdint>
#include <memory>
#include <span>

#include "core/geometry/frames.hpp"
#include "core/planner/obstacle_memory.hpp"

namespace fuzzynav::core {

class SubgoalSearch {
 public:
  static constexpr std::size_t kMaxPath = 1024;  // cells kept from the start of a way
  enum class Result : std::uint8_t { kIdle, kRunning, kFound, kNoPath };

  SubgoalSearch();

  // Snapshot of `memory` (occupied cells -> clearance of every cell) and a new search from
  // `start_m` to within `goal_radius_m` of `goal_m` (world frame).
  void begin(const ObstacleMemory& memory, const NavigatorParams& params, double radius_m,
             const geometry::Vec2& start_m, const geometry::Vec2& goal_m,
             double goal_radius_m) noexcept;
  // Expands at most `budget` cells; kFound / kNoPath once the search is over.
  Result run(int budget) noexcept;
  Result result() const noexcept { return result_; }
  std::uint32_t expansions() const noexcept { return expansions_; }

  // The way found (kFound): cell centres from the start cell to the end (in the goal's
  // tolerance, or a border cell), at most kMaxPath, and its cost (end cost included).
  std::span<const geometry::Vec2> path() const noexcept { return {path_.get(), path_length_}; }
  double cost() const noexcept { return cost_; }

  // On the snapshot of the last begin(). Outside the window: clear (infinite clearance).
  double clearance_at(const geometry::Vec2& p) const noexcept;
  bool lethal_at(const geometry::Vec2& p) const noexcept;
  // No lethal cell on the segment (sampled every half cell).
  bool line_clear(const geometry::Vec2& a, const geometry::Vec2& b) const noexcept;
  // Cost of following `way` then going straight to the goal, as begin()'s costs would count
  // it; infinite when it crosses a lethal cell.
  double cost_of(std::span<const geometry::Vec2> way) const noexcept;

 private:
  double cost_per_m(std::size_t k) const noexcept { return static_cast<double>(cell_cost_[k]); }
  bool lethal(std::size_t k) const noexcept { return lethal_[k] != 0; }
  double end_cost(std::size_t k) const noexcept;  // straight on to the goal from cell k
  double heuristic(std::size_t k) const noexcept;
  double heuristic(int x, int y) const noexcept;
  geometry::Vec2 centre(std::size_t k) const noexcept;
  geometry::Vec2 centre(int x, int y) const noexcept;
  void heap_push_or_decrease(std::size_t k) noexcept;
  std::size_t heap_pop() noexcept;
  void sift_up(std::size_t h) noexcept;
  void sift_down(std::size_t h) noexcept;
  void build_path(std::size_t end) noexcept;

  std::unique_ptr<float[]> clearance_;      // m, capped
  std::unique_ptr<float[]> cell_cost_;      // cost per metre of each cell (begin())
  std::unique_ptr<std::uint8_t[]> lethal_;  // 1: not to be entered (begin())
  std::unique_ptr<float[]> g_;
  std::unique_ptr<float[]> f_;
  std::unique_ptr<std::int32_t[]> heap_;
  std::unique_ptr<std::int32_t[]> heap_pos_;  // -1: not in the heap
  std::unique_ptr<std::int8_t[]> parent_;     // direction 0..7 to the parent, -1: none
  std::unique_ptr<std::uint8_t[]> closed_;
  std::unique_ptr<geometry::Vec2[]> path_;
  std::size_t heap_size_ = 0;
  std::size_t path_length_ = 0;

  int side_ = 0;
  double res_ = 0.1;
  CellIndex origin_;
  std::int32_t start_x_ = 0;
  std::int32_t start_y_ = 0;
  int start_exempt_cells_ = 0;
  geometry::Vec2 goal_m_{0.0, 0.0};
  double goal_radius_m_ = 0.0;
  double radius_m_ = 0.0;
  double lethal_m_ = 0.0;
  double band_m_ = 0.4;
  double weight_ = 4.0;
  Result result_ = Result::kIdle;
  double best_cost_ = 0.0;
  std::int64_t best_end_ = -1;
  double cost_ = 0.0;
  std::uint32_t expansions_ = 0;
};

}  // namespace fuzzynav::core
