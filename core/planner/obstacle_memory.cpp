#include "core/planner/obstacle_memory.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/geometry/angle.hpp"
#include "core/planner/planner_config.hpp"

namespace fuzzynav::core {

namespace {

std::int8_t to_raw(double log_odds) noexcept {
  const double r = std::round(log_odds * ObstacleMemory::kLogOddsScale);
  return static_cast<std::int8_t>(std::clamp(r, -127.0, 127.0));
}

// Readings the memory can use: valid, finite, within the sensor's own range limits.
bool usable(const RangeReading& r) noexcept {
  return r.valid && std::isfinite(r.range_m) && std::isfinite(r.bearing_rad) &&
         std::isfinite(r.mount_x_m) && std::isfinite(r.mount_y_m) && std::isfinite(r.max_range_m) &&
         std::isfinite(r.min_range_m) && std::isfinite(r.cone_width_rad) &&
         r.range_m >= r.min_range_m && r.max_range_m > 0.0 && std::abs(r.mount_x_m) < 10.0 &&
         std::abs(r.mount_y_m) < 10.0;
}

}  // namespace

ObstacleMemory::ObstacleMemory()
    : cells_(std::make_unique<std::int8_t[]>(kMaxMapCells)),
      stamp_(std::make_unique<std::uint16_t[]>(kMaxMapCells)),
      visits_(std::make_unique<std::uint8_t[]>(kMaxMapCells)) {}

void ObstacleMemory::reset(const NavigatorParams& p) noexcept {
  resolution_m_ = p.resolution_m;
  side_ =
      std::clamp(static_cast<int>(std::ceil(p.map_size_m / p.resolution_m - 1e-9)), 4, kMaxMapSide);
  std::memset(cells_.get(), 0, kMaxMapCells);
  std::memset(stamp_.get(), 0, kMaxMapCells * sizeof(std::uint16_t));
  std::memset(visits_.get(), 0, kMaxMapCells);
  scan_ = 0;
  hit_raw_ = std::max<std::int8_t>(1, to_raw(p.hit_log_odds));
  miss_raw_ = std::max<std::int8_t>(1, to_raw(p.miss_log_odds));
  occupied_raw_ = std::max<std::int8_t>(1, to_raw(p.occupied_log_odds));
  // An obstacle just seen at its strongest (2 x occupied, see observe()) stays one for
  // decay_time_s unseen: it loses `occupied` in that time, linearly.
  decay_rate_per_s_ = occupied_raw_ / p.decay_time_s;
  decay_carry_ = 0.0;
  clear_range_m_ = p.clear_range_m;
  mark_range_m_ = p.mark_range_m;
  origin_ = {std::numeric_limits<std::int32_t>::min(), 0};  // first update places the window
}

CellIndex ObstacleMemory::cell_of(double x_m, double y_m) const noexcept {
  // Clamped far beyond any window: a cell index never overflows.
  const double fi = std::clamp(std::floor(x_m / resolution_m_), -1e9, 1e9);
  const double fj = std::clamp(std::floor(y_m / resolution_m_), -1e9, 1e9);
  return {static_cast<std::int32_t>(fi), static_cast<std::int32_t>(fj)};
}

geometry::Vec2 ObstacleMemory::centre_of(CellIndex c) const noexcept {
  return {(c.i + 0.5) * resolution_m_, (c.j + 0.5) * resolution_m_};
}

double ObstacleMemory::log_odds(CellIndex c) const noexcept {
  return raw(c) / kLogOddsScale;
}

bool ObstacleMemory::occupied(CellIndex c) const noexcept {
  return raw(c) >= occupied_raw_;
}

std::size_t ObstacleMemory::occupied_count() const noexcept {
  std::size_t n = 0;
  for (std::int32_t j = origin_.j; j < origin_.j + side_; ++j) {
    for (std::int32_t i = origin_.i; i < origin_.i + side_; ++i) n += occupied({i, j}) ? 1 : 0;
  }
  return n;
}

std::size_t ObstacleMemory::occupied_cells(std::span<MapCell> out) const noexcept {
  if (out.empty() || side_ <= 0) return 0;
  // Straight over the window's storage, row by row (every window cell is its own slot): the
  // daemon's control thread runs this for its debug topic.
  const auto row_occupied = [this](std::int32_t j, auto&& each) {
    for (std::int32_t i = origin_.i; i < origin_.i + side_; ++i) {
      if (cells_[slot({i, j})] >= occupied_raw_) each(i);
    }
  };
  std::size_t total = 0;
  for (std::int32_t j = origin_.j; j < origin_.j + side_; ++j) {
    row_occupied(j, [&total](std::int32_t) { ++total; });
  }
  const std::size_t stride = (total + out.size() - 1) / out.size();  // 0 when none
  std::size_t seen = 0;
  std::size_t n = 0;
  for (std::int32_t j = origin_.j; j < origin_.j + side_ && n < out.size(); ++j) {
    row_occupied(j, [&](std::int32_t i) {
      if (seen++ % stride != 0 || n >= out.size()) return;
      out[n++] = {static_cast<float>((i + 0.5) * resolution_m_),
                  static_cast<float>((j + 0.5) * resolution_m_)};
    });
  }
  return n;
}

void ObstacleMemory::set_log_odds(CellIndex c, double log_odds) noexcept {
  if (in_window(c)) cells_[slot(c)] = to_raw(log_odds);
}

void ObstacleMemory::clear_column(std::int32_t i) noexcept {
  for (std::int32_t j = origin_.j; j < origin_.j + side_; ++j) {
    cells_[slot({i, j})] = 0;
    stamp_[slot({i, j})] = 0;
    visits_[slot({i, j})] = 0;
  }
}

void ObstacleMemory::clear_row(std::int32_t j) noexcept {
  for (std::int32_t i = origin_.i; i < origin_.i + side_; ++i) {
    cells_[slot({i, j})] = 0;
    stamp_[slot({i, j})] = 0;
    visits_[slot({i, j})] = 0;
  }
}

// Keeps the robot's cell at the window's centre. Storage is toroidal: a cell keeps its slot
// while it stays in the window; the columns and rows that enter are cleared (unknown).
void ObstacleMemory::roll_to(const Pose2D& pose) noexcept {
  const CellIndex c = cell_of(pose.x_m, pose.y_m);
  const CellIndex want{c.i - side_ / 2, c.j - side_ / 2};
  if (origin_.i == std::numeric_limits<std::int32_t>::min()) {
    origin_ = want;
    std::memset(cells_.get(), 0, kMaxMapCells);
    std::memset(visits_.get(), 0, kMaxMapCells);
    return;
  }
  const std::int64_t di = std::int64_t{want.i} - origin_.i;
  const std::int64_t dj = std::int64_t{want.j} - origin_.j;
  if (std::abs(di) >= side_ || std::abs(dj) >= side_) {  // a jump: nothing stays
    origin_ = want;
    std::memset(cells_.get(), 0, kMaxMapCells);
    std::memset(visits_.get(), 0, kMaxMapCells);
    return;
  }
  // Columns first (the row range is the old one), then rows over the new column range.
  const CellIndex old = origin_;
  origin_.i = want.i;
  if (di > 0) {
    for (std::int32_t i = old.i + side_; i < want.i + side_; ++i) clear_column(i);
  } else {
    for (std::int32_t i = want.i; i < old.i; ++i) clear_column(i);
  }
  origin_.j = want.j;
  if (dj > 0) {
    for (std::int32_t j = old.j + side_; j < want.j + side_; ++j) clear_row(j);
  } else {
    for (std::int32_t j = want.j; j < old.j; ++j) clear_row(j);
  }
}

// One observation of a cell in the current scan: a miss once, a hit once (undoing a miss of
// the same scan). Stamps: 2k = missed in scan k, 2k + 1 = hit in scan k. A hit of weight w
// (a sonar return may come from anywhere on its arc: w = 1 on the axis, falling to 0 at the
// edges) adds w * hit and raises the cell to at most w * 2 * occupied: from one viewpoint only
// the inner half of an arc can become an obstacle, and a repeated scan of a robot standing still
// cannot turn a whole arc into a wall.
void ObstacleMemory::observe(CellIndex c, bool hit, double weight) noexcept {
  if (!in_window(c)) return;
  const std::size_t s = slot(c);
  const std::uint16_t miss_stamp = static_cast<std::uint16_t>(scan_ * 2U);
  const std::uint16_t hit_stamp = static_cast<std::uint16_t>(miss_stamp + 1U);
  std::int8_t& v = cells_[s];
  if (stamp_[s] == hit_stamp) return;
  int value = v;
  if (stamp_[s] == miss_stamp) {
    if (!hit) return;
    value += miss_raw_;  // the hit replaces this scan's miss
  }
  if (hit) {
    const int cap = static_cast<int>(weight * 2.0 * occupied_raw_);
    value =
        std::max(std::min(value + static_cast<int>(std::lround(weight * hit_raw_)), cap), value);
  } else {
    value -= miss_raw_;
  }
  v = static_cast<std::int8_t>(std::clamp(value, -127, 127));
  stamp_[s] = hit ? hit_stamp : miss_stamp;
}

void ObstacleMemory::decay(double dt_s) noexcept {
  if (!(dt_s > 0.0)) return;
  decay_carry_ += dt_s * decay_rate_per_s_;
  if (decay_carry_ < 1.0) return;
  const int step = static_cast<int>(std::min(decay_carry_, 127.0));
  decay_carry_ -= step;
  // Every slot (cells outside the window are 0 and stay 0): one pass the compiler vectorises.
  std::int8_t* c = cells_.get();
  for (std::size_t k = 0; k < kMaxMapCells; ++k) {
    const int v = c[k];
    c[k] = static_cast<std::int8_t>(v > 0 ? std::max(0, v - step) : std::min(0, v + step));
  }
}

void ObstacleMemory::update(std::span<const RangeReading> readings, const Pose2D& pose, double dt_s,
                            std::span<const std::uint8_t> moving) noexcept {
  if (side_ == 0 || !std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) ||
      !std::isfinite(pose.theta_rad) || std::abs(pose.x_m) > 1e7 || std::abs(pose.y_m) > 1e7) {
    return;
  }
  roll_to(pose);
  decay(dt_s);
  visit(cell_of(pose.x_m, pose.y_m));
  ++scan_;
  if (scan_ >= 32767U) {  // stamps would repeat: start them again
    std::memset(stamp_.get(), 0, kMaxMapCells * sizeof(std::uint16_t));
    scan_ = 1;
  }
  const double heading = geometry::normalize_angle(pose.theta_rad);  // huge but finite: fine
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  const double res = resolution_m_;
  const std::size_t n = std::min(readings.size(), kMaxReadings);
  // Misses first, then hits, so that a hit of this scan wins over any miss of it.
  for (int pass = 0; pass < 2; ++pass) {
    const bool hits = pass == 1;
    for (std::size_t k = 0; k < n; ++k) {
      const RangeReading& r = readings[k];
      if (!usable(r)) continue;
      const bool nothing = r.range_m >= r.max_range_m;
      const double range = std::min(r.range_m, r.max_range_m);
      if (hits && (nothing || range > mark_range_m_ || (k < moving.size() && moving[k] != 0))) {
        continue;
      }
      const double reach = hits ? range : std::min(range - (nothing ? 0.0 : res), clear_range_m_);
      if (!hits && reach <= 0.0) continue;
      const double half = std::clamp(0.5 * r.cone_width_rad, 0.0, 1.5);
      // Sub-rays across the cone, at most one cell apart at the far end; an odd number, so the
      // axis (a hit's full weight) is one of them even where the arc spans less than a cell.
      const int rays =
          half > 0.0 ? std::min(63, 1 + 2 * static_cast<int>(std::ceil(half * reach / res))) : 1;
      const double mx = pose.x_m + c * r.mount_x_m - s * r.mount_y_m;
      const double my = pose.y_m + s * r.mount_x_m + c * r.mount_y_m;
      for (int q = 0; q < rays; ++q) {
        const double off = rays == 1 ? 0.0 : -half + 2.0 * half * q / (rays - 1);
        const double a = heading + geometry::normalize_angle(r.bearing_rad) + off;
        const double ux = std::cos(a);
        const double uy = std::sin(a);
        if (hits) {
          const double weight = half > 0.0 ? 1.0 - std::abs(off) / half : 1.0;
          if (weight > 0.0) observe(cell_of(mx + range * ux, my + range * uy), true, weight);
          continue;
        }
        const int steps = static_cast<int>(std::ceil(reach / res));
        for (int t = 0; t <= steps; ++t) {
          const double d = std::min(reach, t * res);
          observe(cell_of(mx + d * ux, my + d * uy), false, 1.0);
        }
      }
    }
  }
}

}  // namespace fuzzynav::core
