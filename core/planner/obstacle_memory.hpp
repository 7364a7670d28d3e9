#pragma once
// Obstacle memory of the navigator (mode: navigator): a robot-centred, world-aligned rolling
// occupancy grid fused from every scan with the pose, the way costmap range-sensor and
// obstacle layers do it, in log-odds:
//   - a sonar cone marks its arc at the measured range occupied (hit, weighted towards the
//     axis, see observe()) and its inside free (miss); a narrow beam (lidar) marks its end
//     point occupied and its ray free;
//   - a reading at or beyond its max range clears its cone (nothing there within reach);
//   - every cell fades towards unknown (log-odds 0) at navigator.decay_time_s, so a thing that
//     moved away stops being a wall even where no sensor sees again;
//   - the window rolls with the robot (toroidal storage: moving costs only the rows and
//     columns that enter, which start unknown).
// Each cell is updated at most once per scan (a per-cell stamp): overlapping cones do not
// count one observation twice, and a hit wins over a miss of the same scan.
// All storage is allocated by the constructor at the largest window (kMaxMapCells); update()
// allocates nothing and costs O(readings * cells per cone), bounded by clear_range_m.
#include <cstdint>
#include <memory>
#include <span>

#include "core/geometry/frames.hpp"
#include "core/planner/planner.hpp"

namespace fuzzynav::core {

struct NavigatorParams;

// Largest window side in cells (navigator.map_size_m / navigator.resolution_m is bounded by it).
inline constexpr int kMapShift = 7;
inline constexpr int kMaxMapSide = 1 << kMapShift;
inline constexpr std::size_t kMaxMapCells = std::size_t{kMaxMapSide} * kMaxMapSide;

// World cell index (integer coordinates of a cell of side resolution: floor(x / res)).
struct CellIndex {
  std::int32_t i = 0;
  std::int32_t j = 0;
};

class ObstacleMemory {
 public:
  // Log-odds are stored as int8 in units of 1/kLogOddsScale.
  static constexpr double kLogOddsScale = 20.0;

  ObstacleMemory();

  // Forget everything and size the window from the parameters (side = ceil(size / res),
  // at most kMaxMapSide). No allocation.
  void reset(const NavigatorParams& params) noexcept;

  // Fuses one scan taken at `pose` (world frame); `dt_s` since the previous update decays
  // every cell. Readings that are invalid or not finite are skipped.
  // `moving[k]` != 0: reading k's return is a moving obstacle (moving_obstacles.hpp): its inside
  // is cleared, its arc not marked, so it leaves no wall behind.
  void update(std::span<const RangeReading> readings, const Pose2D& pose, double dt_s,
              std::span<const std::uint8_t> moving = {}) noexcept;

  bool initialised() const noexcept { return side_ > 0; }
  int side() const noexcept { return side_; }
  double resolution_m() const noexcept { return resolution_m_; }
  // World cell of the window's lower-left corner (window cell (0, 0)).
  CellIndex origin() const noexcept { return origin_; }

  CellIndex cell_of(double x_m, double y_m) const noexcept;
  geometry::Vec2 centre_of(CellIndex c) const noexcept;
  bool in_window(CellIndex c) const noexcept {
    return c.i >= origin_.i && c.j >= origin_.j && c.i < origin_.i + side_ &&
           c.j < origin_.j + side_;
  }
  // Log-odds of a cell (0: unknown, also outside the window).
  double log_odds(CellIndex c) const noexcept;
  // Occupied: log-odds at or above navigator.occupied_log_odds.
  bool occupied(CellIndex c) const noexcept;
  std::int8_t raw(CellIndex c) const noexcept { return in_window(c) ? cells_[slot(c)] : 0; }
  std::int8_t occupied_threshold_raw() const noexcept { return occupied_raw_; }
  std::size_t occupied_count() const noexcept;
  // The centres of the occupied cells (world frame) into `out`, every k-th one when more than
  // out.size() are (k the least that fits); returns how many were written. O(window cells).
  std::size_t occupied_cells(std::span<MapCell> out) const noexcept;

  // Steps the robot's centre spent in a cell (saturating): the search makes ways through
  // places already driven through dearer, so a robot that turned back from a gap tries
  // another instead of looping between two.
  std::uint8_t visits(CellIndex c) const noexcept { return in_window(c) ? visits_[slot(c)] : 0; }
  void visit(CellIndex c) noexcept {
    if (in_window(c) && visits_[slot(c)] < 255) ++visits_[slot(c)];
  }

  // Toroidal storage of kMaxMapSide^2 slots (a power of two: a mask, no division); the
  // window (side_ <= kMaxMapSide cells) maps its cells to distinct slots.
  static std::size_t slot(CellIndex c) noexcept {
    constexpr std::uint32_t kMask = kMaxMapSide - 1;
    return (static_cast<std::size_t>(static_cast<std::uint32_t>(c.j) & kMask) << kMapShift) |
           (static_cast<std::uint32_t>(c.i) & kMask);
  }
  // Raw storage by slot (window cells only are meaningful), for the search's snapshot.
  std::int8_t raw_at(std::size_t slot_index) const noexcept { return cells_[slot_index]; }
  std::uint8_t visits_at(std::size_t slot_index) const noexcept { return visits_[slot_index]; }

  // Marks (positive) or clears (negative) one cell directly, for tests and tools.
  void set_log_odds(CellIndex c, double log_odds) noexcept;

 private:
  void roll_to(const Pose2D& pose) noexcept;
  void clear_column(std::int32_t i) noexcept;
  void clear_row(std::int32_t j) noexcept;
  void observe(CellIndex c, bool hit, double weight) noexcept;
  void decay(double dt_s) noexcept;

  std::unique_ptr<std::int8_t[]> cells_;
  std::unique_ptr<std::uint16_t[]> stamp_;
  std::unique_ptr<std::uint8_t[]> visits_;
  int side_ = 0;
  double resolution_m_ = 0.1;
  CellIndex origin_;
  std::uint16_t scan_ = 0;  // stamp of the scan being fused (hit = odd, miss = even)
  std::int8_t hit_raw_ = 17;
  std::int8_t miss_raw_ = 8;
  std::int8_t occupied_raw_ = 20;
  double decay_rate_per_s_ = 0.0;  // raw units per second towards 0
  double decay_carry_ = 0.0;
  double clear_range_m_ = 4.0;
  double mark_range_m_ = 4.0;
};

}  // namespace fuzzynav::core
