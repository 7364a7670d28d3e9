#include "sim_client/world/moving_obstacles.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "sim_client/world/geometry.hpp"

namespace fuzzynav::sim {
namespace {

// Signed distance from p to an axis-aligned box (centre c, half size h).
double distance_to_box(const Eigen::Vector2d& p, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& h) {
  const Eigen::Vector2d q = (p - c).cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(std::max(q.x(), q.y()), 0.0);
  return outside + inside;
}

// The box's edges, counter-clockwise from the lower-left corner.
std::array<Eigen::Vector2d, 4> box_corners(const Eigen::Vector2d& c, const Eigen::Vector2d& h) {
  return {
      Eigen::Vector2d(c.x() - h.x(), c.y() - h.y()), Eigen::Vector2d(c.x() + h.x(), c.y() - h.y()),
      Eigen::Vector2d(c.x() + h.x(), c.y() + h.y()), Eigen::Vector2d(c.x() - h.x(), c.y() + h.y())};
}

// First t >= 0 where o + t*d enters the box (d unit); 0 when o is inside; kNoHit if none.
double ray_box(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& c,
               const Eigen::Vector2d& h) {
  if (distance_to_box(o, c, h) <= 0.0) {
    return 0.0;
  }
  double t_near = 0.0;
  double t_far = geometry::kNoHit;
  for (int a = 0; a < 2; ++a) {
    const double lo = c[a] - h[a];
    const double hi = c[a] + h[a];
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < lo || o[a] > hi) {
        return geometry::kNoHit;
      }
      continue;
    }
    double ta = (lo - o[a]) / d[a];
    double tb = (hi - o[a]) / d[a];
    if (ta > tb) {
      std::swap(ta, tb);
    }
    t_near = std::max(t_near, ta);
    t_far = std::min(t_far, tb);
  }
  return t_near <= t_far ? t_near : geometry::kNoHit;
}

// Nearest point of a solid box inside the cone: the apex when inside, else on an edge.
double cone_box(const geometry::Cone& k, const Eigen::Vector2d& c, const Eigen::Vector2d& h) {
  if (distance_to_box(k.o, c, h) <= 0.0) {
    return 0.0;
  }
  const auto v = box_corners(c, h);
  double best = geometry::kNoHit;
  for (std::size_t i = 0; i < v.size(); ++i) {
    best = std::min(best, geometry::cone_segment(k, v[i], v[(i + 1) % v.size()]));
  }
  return best;
}

}  // namespace

MovingObstacles::MovingObstacles(const World& world)
    : movers_(world.movers), centers_(world.movers.size(), Eigen::Vector2d::Zero()) {
  set_time(0.0);
}

void MovingObstacles::set_time(double t_s) {
  time_s_ = t_s;
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    centers_[i] = movers_[i].center_at(t_s);
  }
}

double MovingObstacles::distance(const Eigen::Vector2d& p, double max_m,
                                 std::ptrdiff_t* nearest) const {
  double best = max_m;
  std::ptrdiff_t best_i = -1;
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const Mover& m = movers_[i];
    const double d = m.shape == MoverShape::kDisc
                         ? geometry::distance_to_circle(p, centers_[i], m.radius_m)
                         : distance_to_box(p, centers_[i], m.half_size_m);
    if (d < best) {
      best = d;
      best_i = static_cast<std::ptrdiff_t>(i);
    }
  }
  if (nearest != nullptr) {
    *nearest = best_i;
  }
  return best;
}

double MovingObstacles::ray_cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                                 double max_range_m) const {
  double best = max_range_m;
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const Mover& m = movers_[i];
    if ((centers_[i] - origin).norm() - m.bounding_radius_m() >= best) {
      continue;  // cannot beat the best
    }
    const double t = m.shape == MoverShape::kDisc
                         ? geometry::ray_circle(origin, dir, centers_[i], m.radius_m)
                         : ray_box(origin, dir, centers_[i], m.half_size_m);
    best = std::min(best, t);
  }
  return best;
}

double MovingObstacles::cone_cast(const Eigen::Vector2d& origin, double axis_rad,
                                  double half_width_rad, double max_range_m) const {
  if (movers_.empty()) {
    return max_range_m;
  }
  const geometry::Cone cone(origin, axis_rad, half_width_rad);
  double best = max_range_m;
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const Mover& m = movers_[i];
    if ((centers_[i] - origin).norm() - m.bounding_radius_m() >= best) {
      continue;
    }
    const double r = m.shape == MoverShape::kDisc
                         ? geometry::cone_circle(cone, centers_[i], m.radius_m)
                         : cone_box(cone, centers_[i], m.half_size_m);
    best = std::min(best, r);
  }
  return best;
}

}  // namespace fuzzynav::sim
