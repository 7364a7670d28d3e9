#include "sim_client/world/obstacle_map.hpp"

#include <algorithm>
#include <cmath>

#include "sim_client/world/geometry.hpp"

namespace fuzzynav::sim {
namespace {

Bounds box_of(const Eigen::Vector2d& c, double r) {
  return {c - Eigen::Vector2d(r, r), c + Eigen::Vector2d(r, r)};
}

Bounds box_of(const Segment& s) {
  return {s.a_m.cwiseMin(s.b_m), s.a_m.cwiseMax(s.b_m)};
}

}  // namespace

ObstacleMap::ObstacleMap(const World& world, double cell_size_m)
    : circles_(world.circles), polygons_(world.polygons), cell_size_m_(cell_size_m) {
  segments_ = world.segments;
  for (const Polygon& poly : polygons_) {
    Bounds box{poly.vertices_m.front(), poly.vertices_m.front()};
    for (std::size_t i = 0; i < poly.vertices_m.size(); ++i) {
      const Eigen::Vector2d& a = poly.vertices_m[i];
      const Eigen::Vector2d& b = poly.vertices_m[(i + 1) % poly.vertices_m.size()];
      if (a != b) {
        segments_.push_back({a, b});
      }
      box.min_m = box.min_m.cwiseMin(a);
      box.max_m = box.max_m.cwiseMax(a);
    }
    polygon_boxes_.push_back(box);
  }
  for (const Circle& c : circles_) {
    circle_bounds_.push_back({c.center_m, c.radius_m});
  }
  for (const Segment& s : segments_) {
    segment_bounds_.push_back({0.5 * (s.a_m + s.b_m), 0.5 * (s.b_m - s.a_m).norm()});
  }

  // Grid over the bounding box of every primitive.
  std::vector<std::pair<Candidate, Bounds>> boxes;
  for (std::uint32_t i = 0; i < circles_.size(); ++i) {
    boxes.push_back({{i, 0}, box_of(circles_[i].center_m, circles_[i].radius_m)});
  }
  for (std::uint32_t i = 0; i < segments_.size(); ++i) {
    boxes.push_back({{i, 1}, box_of(segments_[i])});
  }
  Bounds all{{0.0, 0.0}, {cell_size_m_, cell_size_m_}};
  if (!boxes.empty()) {
    all = boxes.front().second;
    for (const auto& [item, box] : boxes) {
      all.min_m = all.min_m.cwiseMin(box.min_m);
      all.max_m = all.max_m.cwiseMax(box.max_m);
    }
  }
  origin_ = all.min_m - Eigen::Vector2d(cell_size_m_, cell_size_m_);
  nx_ = static_cast<int>(std::ceil((all.max_m.x() - origin_.x()) / cell_size_m_)) + 1;
  ny_ = static_cast<int>(std::ceil((all.max_m.y() - origin_.y()) / cell_size_m_)) + 1;
  cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), Cell{});

  // Two passes (count, then fill) give a compact CSR layout.
  std::vector<std::uint32_t> counts(cells_.size() + 1, 0);
  const auto for_cells = [&](const Bounds& box, auto&& fn) {
    for (int iy = cell_y(box.min_m.y()); iy <= cell_y(box.max_m.y()); ++iy) {
      for (int ix = cell_x(box.min_m.x()); ix <= cell_x(box.max_m.x()); ++ix) {
        fn(static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(ix));
      }
    }
  };
  for (const auto& [item, box] : boxes) {
    for_cells(box, [&](std::size_t c) { ++counts[c + 1]; });
  }
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    counts[c + 1] += counts[c];
  }
  items_.resize(counts.back());
  std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
  for (const auto& [item, box] : boxes) {
    for_cells(box, [&, it = item](std::size_t c) { items_[fill[c]++] = it; });
  }
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    cells_[c] = {counts[c], counts[c + 1]};
  }
}

int ObstacleMap::cell_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_size_m_)), 0, nx_ - 1);
}

int ObstacleMap::cell_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / cell_size_m_)), 0, ny_ - 1);
}

bool ObstacleMap::inside_any_polygon(const Eigen::Vector2d& p) const {
  for (std::size_t i = 0; i < polygons_.size(); ++i) {
    const Bounds& b = polygon_boxes_[i];
    if (p.x() < b.min_m.x() || p.y() < b.min_m.y() || p.x() > b.max_m.x() || p.y() > b.max_m.y()) {
      continue;
    }
    if (geometry::inside_polygon(p, polygons_[i].vertices_m)) {
      return true;
    }
  }
  return false;
}

double ObstacleMap::primitive_distance(const Candidate& c, const Eigen::Vector2d& p) const {
  if (c.kind == 0) {
    const Circle& circle = circles_[c.index];
    return geometry::distance_to_circle(p, circle.center_m, circle.radius_m);
  }
  const Segment& s = segments_[c.index];
  return geometry::distance_to_segment(p, s.a_m, s.b_m);
}

double ObstacleMap::distance(const Eigen::Vector2d& p, double max_m) const {
  if (items_.empty()) {
    return max_m;
  }
  // Exact rings of cells around p's cell: ring k is at least (k - 1) cells away, so the
  // search stops as soon as the best distance is below that bound.
  const double fx = std::floor((p.x() - origin_.x()) / cell_size_m_);
  const double fy = std::floor((p.y() - origin_.y()) / cell_size_m_);
  const double max_cells = std::ceil(max_m / cell_size_m_) + 1.0;
  // Far outside the grid: nothing within max_m.
  if (fx < -max_cells || fy < -max_cells || fx > nx_ + max_cells || fy > ny_ + max_cells) {
    return max_m;
  }
  const int ix = static_cast<int>(fx);
  const int iy = static_cast<int>(fy);
  const int k_max = static_cast<int>(max_cells);
  double best = max_m;
  const auto visit = [&](int cx, int cy) {
    if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) {
      return;
    }
    const Cell& c = cell(cx, cy);
    for (std::uint32_t i = c.begin; i < c.end; ++i) {
      best = std::min(best, primitive_distance(items_[i], p));
    }
  };
  for (int k = 0; k <= k_max; ++k) {
    if (k == 0) {
      visit(ix, iy);
    } else {
      for (int x = ix - k; x <= ix + k; ++x) {
        visit(x, iy - k);
        visit(x, iy + k);
      }
      for (int y = iy - k + 1; y <= iy + k - 1; ++y) {
        visit(ix - k, y);
        visit(ix + k, y);
      }
    }
    if (best <= static_cast<double>(k) * cell_size_m_) {
      break;
    }
  }
  if (!polygons_.empty() && inside_any_polygon(p)) {
    return -std::max(best, 0.0);
  }
  return best;
}

double ObstacleMap::ray_cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                             double max_range_m) const {
  if (items_.empty()) {
    return max_range_m;
  }
  // Clip the ray to the grid box (slab method), then walk the cells it crosses (Amanatides &
  // Woo); a hit closer than the current cell's exit is final.
  const Eigen::Vector2d lo = origin_;
  const Eigen::Vector2d hi =
      origin_ + cell_size_m_ * Eigen::Vector2d(static_cast<double>(nx_), static_cast<double>(ny_));
  double t0 = 0.0;
  double t1 = max_range_m;
  for (int a = 0; a < 2; ++a) {
    if (std::abs(dir[a]) < 1e-15) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) {
        return max_range_m;
      }
      continue;
    }
    double ta = (lo[a] - origin[a]) / dir[a];
    double tb = (hi[a] - origin[a]) / dir[a];
    if (ta > tb) {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) {
    return max_range_m;
  }

  const Eigen::Vector2d entry = origin + t0 * dir;
  int ix = cell_x(entry.x());
  int iy = cell_y(entry.y());
  const int step_x = dir.x() > 0.0 ? 1 : -1;
  const int step_y = dir.y() > 0.0 ? 1 : -1;
  const auto boundary_t = [&](int a, int index, int step) {
    if (std::abs(dir[a]) < 1e-15) {
      return geometry::kNoHit;
    }
    const double edge = origin_[a] + cell_size_m_ * static_cast<double>(index + (step > 0 ? 1 : 0));
    return (edge - origin[a]) / dir[a];
  };
  double t_next_x = boundary_t(0, ix, step_x);
  double t_next_y = boundary_t(1, iy, step_y);
  const double dt_x =
      std::abs(dir.x()) < 1e-15 ? geometry::kNoHit : cell_size_m_ / std::abs(dir.x());
  const double dt_y =
      std::abs(dir.y()) < 1e-15 ? geometry::kNoHit : cell_size_m_ / std::abs(dir.y());

  double best = geometry::kNoHit;
  for (;;) {
    const Cell& c = cell(ix, iy);
    for (std::uint32_t i = c.begin; i < c.end; ++i) {
      const Candidate& item = items_[i];
      const double t = item.kind == 0
                           ? geometry::ray_circle(origin, dir, circles_[item.index].center_m,
                                                  circles_[item.index].radius_m)
                           : geometry::ray_segment(origin, dir, segments_[item.index].a_m,
                                                   segments_[item.index].b_m);
      best = std::min(best, t);
    }
    const double t_exit = std::min(t_next_x, t_next_y);
    if (best <= t_exit || t_exit > t1) {
      break;
    }
    if (t_next_x < t_next_y) {
      ix += step_x;
      t_next_x += dt_x;
      if (ix < 0 || ix >= nx_) {
        break;
      }
    } else {
      iy += step_y;
      t_next_y += dt_y;
      if (iy < 0 || iy >= ny_) {
        break;
      }
    }
  }
  return std::min(best, max_range_m);
}

void ObstacleMap::gather(const Eigen::Vector2d& center, double radius_m,
                         std::vector<Candidate>& out) const {
  out.clear();
  const Bounds box = box_of(center, radius_m);
  const Eigen::Vector2d grid_hi =
      origin_ + cell_size_m_ * Eigen::Vector2d(static_cast<double>(nx_), static_cast<double>(ny_));
  if (items_.empty() || box.max_m.x() < origin_.x() || box.max_m.y() < origin_.y() ||
      box.min_m.x() > grid_hi.x() || box.min_m.y() > grid_hi.y()) {
    return;
  }
  for (int iy = cell_y(box.min_m.y()); iy <= cell_y(box.max_m.y()); ++iy) {
    for (int ix = cell_x(box.min_m.x()); ix <= cell_x(box.max_m.x()); ++ix) {
      const Cell& c = cell(ix, iy);
      for (std::uint32_t i = c.begin; i < c.end; ++i) {
        const Candidate& item = items_[i];
        const BoundSphere& b =
            item.kind == 0 ? circle_bounds_[item.index] : segment_bounds_[item.index];
        if ((b.center - center).norm() - b.radius <= radius_m) {
          out.push_back(item);
        }
      }
    }
  }
  // A primitive spanning several cells was added once per cell.
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.kind != b.kind ? a.kind < b.kind : a.index < b.index;
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const Candidate& a, const Candidate& b) {
                          return a.kind == b.kind && a.index == b.index;
                        }),
            out.end());
}

double ObstacleMap::cone_cast(const std::vector<Candidate>& candidates,
                              const Eigen::Vector2d& origin, double axis_rad, double half_width_rad,
                              double max_range_m) const {
  const geometry::Cone cone(origin, axis_rad, half_width_rad);
  double best = max_range_m;
  for (const Candidate& item : candidates) {
    const BoundSphere& b =
        item.kind == 0 ? circle_bounds_[item.index] : segment_bounds_[item.index];
    if ((b.center - origin).norm() - b.radius >= best) {
      continue;  // cannot beat the best
    }
    const double r = item.kind == 0 ? geometry::cone_circle(cone, circles_[item.index].center_m,
                                                            circles_[item.index].radius_m)
                                    : geometry::cone_segment(cone, segments_[item.index].a_m,
                                                             segments_[item.index].b_m);
    best = std::min(best, r);
  }
  return best;
}

}  // namespace fuzzynav::sim
