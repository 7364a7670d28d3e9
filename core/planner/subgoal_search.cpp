#include "core/planner/subgoal_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/planner/planner_config.hpp"

namespace fuzzynav::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kFarM = 1e6F;
constexpr double kSqrt2 = 1.4142135623730951;
// 8-neighbourhood; a parent is stored as the direction from the child to it.
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
constexpr double kLen[8] = {1, 1, 1, 1, kSqrt2, kSqrt2, kSqrt2, kSqrt2};
constexpr int kOpposite[8] = {1, 0, 3, 2, 7, 6, 5, 4};

}  // namespace

SubgoalSearch::SubgoalSearch()
    : clearance_(std::make_unique<float[]>(kMaxMapCells)),
      cell_cost_(std::make_unique<float[]>(kMaxMapCells)),
      lethal_(std::make_unique<std::uint8_t[]>(kMaxMapCells)),
      g_(std::make_unique<float[]>((kMaxMapSide + 2) * (kMaxMapSide + 2))),  // + scratch
      f_(std::make_unique<float[]>(kMaxMapCells)),
      heap_(std::make_unique<std::int32_t[]>(kMaxMapCells)),
      heap_pos_(std::make_unique<std::int32_t[]>(kMaxMapCells)),
      parent_(std::make_unique<std::int8_t[]>(kMaxMapCells)),
      closed_(std::make_unique<std::uint8_t[]>(kMaxMapCells)),
      path_(std::make_unique<geometry::Vec2[]>(kMaxPath)) {}

geometry::Vec2 SubgoalSearch::centre(std::size_t k) const noexcept {
  const auto s = static_cast<std::size_t>(side_);
  return {(origin_.i + static_cast<double>(k % s) + 0.5) * res_,
          (origin_.j + static_cast<double>(k / s) + 0.5) * res_};
}

double SubgoalSearch::heuristic(std::size_t k) const noexcept {
  return std::max(0.0, (centre(k) - goal_m_).norm() - goal_radius_m_);
}

double SubgoalSearch::heuristic(int x, int y) const noexcept {
  return std::max(0.0, (centre(x, y) - goal_m_).norm() - goal_radius_m_);
}

geometry::Vec2 SubgoalSearch::centre(int x, int y) const noexcept {
  return {(origin_.i + static_cast<double>(x) + 0.5) * res_,
          (origin_.j + static_cast<double>(y) + 0.5) * res_};
}

double SubgoalSearch::end_cost(std::size_t k) const noexcept {
  const double h = heuristic(k);
  if (h <= 0.0) return 0.0;  // within the goal's tolerance
  const auto s = static_cast<std::size_t>(side_);
  const std::size_t x = k % s;
  const std::size_t y = k / s;
  const bool border = x == 0 || y == 0 || x + 1 == s || y + 1 == s;
  return border ? h : kInf;  // beyond the border: unknown, free, straight on
}

void SubgoalSearch::begin(const ObstacleMemory& memory, const NavigatorParams& p, double radius_m,
                          const geometry::Vec2& start_m, const geometry::Vec2& goal_m,
                          double goal_radius_m) noexcept {
  side_ = memory.side();
  res_ = memory.resolution_m();
  origin_ = memory.origin();
  radius_m_ = radius_m;
  lethal_m_ = std::max(0.0, radius_m - p.footprint_margin_m);
  band_m_ = std::max(1e-3, p.clearance_band_m);
  weight_ = p.clearance_weight;
  goal_m_ = goal_m;
  goal_radius_m_ = std::max(0.0, goal_radius_m);
  start_exempt_cells_ = static_cast<int>(std::ceil(radius_m / res_));
  result_ = Result::kRunning;
  best_cost_ = kInf;
  best_end_ = -1;
  cost_ = kInf;
  path_length_ = 0;
  heap_size_ = 0;
  expansions_ = 0;
  const auto s = static_cast<std::size_t>(side_);
  const std::size_t n = s * s;
  if (side_ <= 0) {
    result_ = Result::kNoPath;
    return;
  }

  // Chamfer distance transform (1, sqrt 2) from the occupied cells, in cells, on a grid with a
  // one-cell border (g_ is free until the search starts: the scratch), then in metres.
  const std::int8_t occupied = memory.occupied_threshold_raw();
  const std::size_t w = s + 2;
  float* d = g_.get();
  std::fill(d, d + w * w, kFarM);
  for (std::size_t y = 0; y < s; ++y) {
    const CellIndex row{origin_.i, origin_.j + static_cast<std::int32_t>(y)};
    for (std::size_t x = 0; x < s; ++x) {
      const std::size_t slot = ObstacleMemory::slot({row.i + static_cast<std::int32_t>(x), row.j});
      if (memory.raw_at(slot) >= occupied) d[(y + 1) * w + x + 1] = 0.0F;
      cell_cost_[y * s + x] =
          static_cast<float>(p.visit_weight * std::min<int>(memory.visits_at(slot), 100));
    }
  }
  constexpr float kOne = 1.0F;
  constexpr auto kDiag = static_cast<float>(kSqrt2);
  for (std::size_t y = 1; y <= s; ++y) {
    float* c = d + y * w;
    const float* up = c - w;
    for (std::size_t x = 1; x <= s; ++x) {
      c[x] = std::min({c[x], c[x - 1] + kOne, up[x] + kOne, up[x - 1] + kDiag, up[x + 1] + kDiag});
    }
  }
  for (std::size_t y = s; y >= 1; --y) {
    float* c = d + y * w;
    const float* down = c + w;
    for (std::size_t x = s; x >= 1; --x) {
      c[x] = std::min(
          {c[x], c[x + 1] + kOne, down[x] + kOne, down[x + 1] + kDiag, down[x - 1] + kDiag});
    }
  }
  const auto res = static_cast<float>(res_);
  for (std::size_t y = 0; y < s; ++y) {
    for (std::size_t x = 0; x < s; ++x) clearance_[y * s + x] = d[(y + 1) * w + x + 1] * res;
  }

  std::memset(closed_.get(), 0, n);
  std::fill(heap_pos_.get(), heap_pos_.get() + n, -1);
  const double sx = std::floor(start_m.x() / res_) - origin_.i;
  const double sy = std::floor(start_m.y() / res_) - origin_.j;
  if (!(sx >= 0 && sy >= 0 && sx < side_ && sy < side_)) {
    result_ = Result::kNoPath;
    return;
  }
  start_x_ = static_cast<std::int32_t>(sx);
  start_y_ = static_cast<std::int32_t>(sy);
  // Per cell once: cost per metre (clearance and visits) and whether it may be entered (an
  // obstacle cell never; a cell too near one only within the start's exemption).
  const auto radius = static_cast<float>(radius_m_);
  const auto lethal_m = static_cast<float>(lethal_m_);
  const auto per_band = static_cast<float>(weight_ / band_m_);
  const auto weight = static_cast<float>(weight_);
  for (std::size_t k = 0; k < n; ++k) {
    const float c = clearance_[k];
    const float extra = std::max(0.0F, c - radius);
    cell_cost_[k] += 1.0F + std::max(0.0F, weight - extra * per_band);
    lethal_[k] = c < lethal_m ? 1 : 0;
  }
  const int e = start_exempt_cells_;
  for (int y = std::max(0, start_y_ - e); y <= std::min(side_ - 1, start_y_ + e); ++y) {
    for (int x = std::max(0, start_x_ - e); x <= std::min(side_ - 1, start_x_ + e); ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * s + static_cast<std::size_t>(x);
      lethal_[k] = clearance_[k] <= 0.0F ? 1 : 0;
    }
  }
  const std::size_t k0 =
      static_cast<std::size_t>(start_y_) * s + static_cast<std::size_t>(start_x_);
  g_[k0] = 0.0F;
  parent_[k0] = -1;
  f_[k0] = static_cast<float>(heuristic(k0));
  heap_push_or_decrease(k0);
}

SubgoalSearch::Result SubgoalSearch::run(int budget) noexcept {
  if (result_ != Result::kRunning) return result_;
  const auto s = static_cast<std::size_t>(side_);
  for (int e = 0; e < budget; ++e) {
    if (heap_size_ == 0 ||
        static_cast<double>(f_[static_cast<std::size_t>(heap_[0])]) >= best_cost_) {
      if (best_end_ < 0) {
        result_ = Result::kNoPath;
      } else {
        build_path(static_cast<std::size_t>(best_end_));
        result_ = Result::kFound;
      }
      return result_;
    }
    const std::size_t k = heap_pop();
    closed_[k] = 1;
    ++expansions_;
    const double g = static_cast<double>(g_[k]);
    const double end = g + end_cost(k);
    if (end < best_cost_) {
      best_cost_ = end;
      best_end_ = static_cast<std::int64_t>(k);
    }
    const int x = static_cast<int>(k % s);
    const int y = static_cast<int>(k / s);
    const double here = cost_per_m(k);
    for (int d = 0; d < 8; ++d) {
      const int nx = x + kDx[d];
      const int ny = y + kDy[d];
      if (nx < 0 || ny < 0 || nx >= side_ || ny >= side_) continue;
      const std::size_t m = static_cast<std::size_t>(ny) * s + static_cast<std::size_t>(nx);
      if (closed_[m] != 0 || lethal(m)) continue;
      // No corner cutting between two lethal cells.
      if (d >= 4 && (lethal(static_cast<std::size_t>(y) * s + static_cast<std::size_t>(nx)) ||
                     lethal(static_cast<std::size_t>(ny) * s + static_cast<std::size_t>(x)))) {
        continue;
      }
      const double ng = g + kLen[d] * res_ * 0.5 * (here + cost_per_m(m));
      if (heap_pos_[m] >= 0 && static_cast<double>(g_[m]) <= ng) continue;
      g_[m] = static_cast<float>(ng);
      f_[m] = static_cast<float>(ng + heuristic(nx, ny));
      parent_[m] = static_cast<std::int8_t>(kOpposite[d]);
      heap_push_or_decrease(m);
    }
  }
  return result_;
}

void SubgoalSearch::build_path(std::size_t end) noexcept {
  const auto s = static_cast<std::size_t>(side_);
  std::size_t count = 1;
  for (std::size_t k = end; parent_[k] >= 0; ++count) {
    const int d = parent_[k];
    k = static_cast<std::size_t>(static_cast<int>(k / s) + kDy[d]) * s +
        static_cast<std::size_t>(static_cast<int>(k % s) + kDx[d]);
  }
  path_length_ = std::min(count, kMaxPath);
  std::size_t index = count;  // position of k in the whole way, from the start
  for (std::size_t k = end;;) {
    --index;
    if (index < kMaxPath) path_[index] = centre(k);
    if (parent_[k] < 0) break;
    const int d = parent_[k];
    k = static_cast<std::size_t>(static_cast<int>(k / s) + kDy[d]) * s +
        static_cast<std::size_t>(static_cast<int>(k % s) + kDx[d]);
  }
  cost_ = best_cost_;
}

void SubgoalSearch::heap_push_or_decrease(std::size_t k) noexcept {
  if (heap_pos_[k] < 0) {
    heap_[heap_size_] = static_cast<std::int32_t>(k);
    heap_pos_[k] = static_cast<std::int32_t>(heap_size_);
    ++heap_size_;
  }
  sift_up(static_cast<std::size_t>(heap_pos_[k]));
}

std::size_t SubgoalSearch::heap_pop() noexcept {
  const auto top = static_cast<std::size_t>(heap_[0]);
  --heap_size_;
  heap_pos_[top] = -1;
  if (heap_size_ > 0) {
    heap_[0] = heap_[heap_size_];
    heap_pos_[static_cast<std::size_t>(heap_[0])] = 0;
    sift_down(0);
  }
  return top;
}

void SubgoalSearch::sift_up(std::size_t h) noexcept {
  const std::int32_t k = heap_[h];
  const float f = f_[static_cast<std::size_t>(k)];
  while (h > 0) {
    const std::size_t parent = (h - 1) / 2;
    const std::int32_t pk = heap_[parent];
    if (!(f < f_[static_cast<std::size_t>(pk)])) break;
    heap_[h] = pk;
    heap_pos_[static_cast<std::size_t>(pk)] = static_cast<std::int32_t>(h);
    h = parent;
  }
  heap_[h] = k;
  heap_pos_[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(h);
}

void SubgoalSearch::sift_down(std::size_t h) noexcept {
  const std::int32_t k = heap_[h];
  const float f = f_[static_cast<std::size_t>(k)];
  for (;;) {
    std::size_t child = 2 * h + 1;
    if (child >= heap_size_) break;
    if (child + 1 < heap_size_ && f_[static_cast<std::size_t>(heap_[child + 1])] <
                                      f_[static_cast<std::size_t>(heap_[child])]) {
      ++child;
    }
    const std::int32_t ck = heap_[child];
    if (!(f_[static_cast<std::size_t>(ck)] < f)) break;
    heap_[h] = ck;
    heap_pos_[static_cast<std::size_t>(ck)] = static_cast<std::int32_t>(h);
    h = child;
  }
  heap_[h] = k;
  heap_pos_[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(h);
}

double SubgoalSearch::clearance_at(const geometry::Vec2& p) const noexcept {
  if (side_ <= 0) return kInf;
  const double x = std::floor(p.x() / res_) - origin_.i;
  const double y = std::floor(p.y() / res_) - origin_.j;
  if (!(x >= 0 && y >= 0 && x < side_ && y < side_)) return kInf;
  return static_cast<double>(
      clearance_[static_cast<std::size_t>(y) * static_cast<std::size_t>(side_) +
                 static_cast<std::size_t>(x)]);
}

bool SubgoalSearch::lethal_at(const geometry::Vec2& p) const noexcept {
  if (side_ <= 0) return false;
  const double x = std::floor(p.x() / res_) - origin_.i;
  const double y = std::floor(p.y() / res_) - origin_.j;
  if (!(x >= 0 && y >= 0 && x < side_ && y < side_)) return false;
  return lethal(static_cast<std::size_t>(y) * static_cast<std::size_t>(side_) +
                static_cast<std::size_t>(x));
}

bool SubgoalSearch::line_clear(const geometry::Vec2& a, const geometry::Vec2& b) const noexcept {
  const double length = (b - a).norm();
  const int samples = std::max(1, static_cast<int>(std::ceil(length / (0.5 * res_))));
  for (int i = 0; i <= samples; ++i) {
    if (lethal_at(a + (b - a) * (static_cast<double>(i) / samples))) return false;
  }
  return true;
}

double SubgoalSearch::cost_of(std::span<const geometry::Vec2> way) const noexcept {
  if (way.empty() || side_ <= 0) return kInf;
  // Cost per metre of the cell under p, as the search counts it (1 outside the window).
  const auto per_m = [&](const geometry::Vec2& p) {
    const double x = std::floor(p.x() / res_) - origin_.i;
    const double y = std::floor(p.y() / res_) - origin_.j;
    if (!(x >= 0 && y >= 0 && x < side_ && y < side_)) return 1.0;
    return cost_per_m(static_cast<std::size_t>(y) * static_cast<std::size_t>(side_) +
                      static_cast<std::size_t>(x));
  };
  double total = 0.0;
  for (std::size_t i = 0; i < way.size(); ++i) {
    if (lethal_at(way[i])) return kInf;
    if (i > 0) total += (way[i] - way[i - 1]).norm() * 0.5 * (per_m(way[i]) + per_m(way[i - 1]));
  }
  return total + std::max(0.0, (way.back() - goal_m_).norm() - goal_radius_m_);
}

}  // namespace fuzzynav::core
