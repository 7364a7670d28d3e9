#pragma once
// Exact distance, ray and cone queries against single primitives (circles and segments).
// A cone is {p : angle(p - origin, axis) <= half_width}, half_width in [0, pi/2]; it is convex,
// so the nearest point of a convex primitive inside it is either the primitive's own nearest
// point (when that lies in the cone) or lies on one of the cone's two edge rays.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace fuzzynav::sim::geometry {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Signed distance from p to the circle's surface (negative inside).
inline double distance_to_circle(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double r) {
  return (p - c).norm() - r;
}

inline Eigen::Vector2d closest_on_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                          const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

inline double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                  const Eigen::Vector2d& b) {
  return (p - closest_on_segment(p, a, b)).norm();
}

// First t >= 0 with |o + t*d - c| = r (d unit); 0 when o is inside; kNoHit if none.
inline double ray_circle(const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                         const Eigen::Vector2d& c, double r) {
  const Eigen::Vector2d oc = c - o;
  const double c2 = oc.squaredNorm() - r * r;
  if (c2 <= 0.0) {
    return 0.0;
  }
  const double b = d.dot(oc);
  if (b <= 0.0) {
    return kNoHit;
  }
  const double disc = b * b - c2;
  if (disc < 0.0) {
    return kNoHit;
  }
  return b - std::sqrt(disc);
}

inline double cross2(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

// First t >= 0 where o + t*d meets segment ab (d unit); kNoHit if none.
inline double ray_segment(const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                          const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const Eigen::Vector2d ao = a - o;
  const double denom = cross2(d, ab);
  const double scale = ab.norm();
  if (std::abs(denom) <= 1e-12 * scale) {
    // Parallel: a hit only when collinear; then the nearer endpoint ahead (or o itself).
    if (std::abs(cross2(ao, d)) > 1e-12 * (1.0 + ao.norm())) {
      return kNoHit;
    }
    const double ta = ao.dot(d);
    const double tb = (b - o).dot(d);
    if (ta < 0.0 && tb < 0.0) {
      return kNoHit;
    }
    if (ta <= 0.0 || tb <= 0.0) {
      return 0.0;  // o lies on the segment
    }
    return std::min(ta, tb);
  }
  const double t = cross2(ao, ab) / denom;
  const double s = cross2(ao, d) / denom;
  if (t < 0.0 || s < 0.0 || s > 1.0) {
    return kNoHit;
  }
  return t;
}

// A cone with apex `o`, unit axis `axis` and half opening `half_width_rad` in [0, pi/2].
struct Cone {
  Eigen::Vector2d o;
  Eigen::Vector2d axis;
  double cos_half = 1.0;
  Eigen::Vector2d edge_left;   // axis rotated by +half_width
  Eigen::Vector2d edge_right;  // axis rotated by -half_width

  // Eigen fixed-size vectors are taken by reference (their alignment forbids by-value copies).
  Cone(const Eigen::Vector2d& apex,  // NOLINT(modernize-pass-by-value)
       double axis_rad, double half_width_rad)
      : o(apex),
        axis(std::cos(axis_rad), std::sin(axis_rad)),
        cos_half(std::cos(half_width_rad)),
        edge_left(std::cos(axis_rad + half_width_rad), std::sin(axis_rad + half_width_rad)),
        edge_right(std::cos(axis_rad - half_width_rad), std::sin(axis_rad - half_width_rad)) {}

  // Relative vector v = p - o inside the cone (the apex itself counts as inside).
  [[nodiscard]] bool contains_rel(const Eigen::Vector2d& v) const {
    const double n = v.norm();
    return n == 0.0 || v.dot(axis) >= n * cos_half - 1e-12 * n;
  }
};

// Distance from the apex to the nearest point of the disc inside the cone; kNoHit if none.
inline double cone_circle(const Cone& k, const Eigen::Vector2d& c, double r) {
  const Eigen::Vector2d v = c - k.o;
  const double d = v.norm();
  if (d <= r) {
    return 0.0;
  }
  if (k.contains_rel(v)) {
    return d - r;
  }
  return std::min(ray_circle(k.o, k.edge_left, c, r), ray_circle(k.o, k.edge_right, c, r));
}

// Distance from the apex to the nearest point of segment ab inside the cone; kNoHit if none.
// Candidates: endpoints and the foot of the perpendicular when inside the cone, and the
// segment's crossings with both edge rays (the ends of the clipped sub-segment).
inline double cone_segment(const Cone& k, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  double best = kNoHit;
  const auto consider = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d v = p - k.o;
    if (k.contains_rel(v)) {
      best = std::min(best, v.norm());
    }
  };
  consider(a);
  consider(b);
  consider(closest_on_segment(k.o, a, b));
  best = std::min(best, ray_segment(k.o, k.edge_left, a, b));
  best = std::min(best, ray_segment(k.o, k.edge_right, a, b));
  return best;
}

// Even-odd point-in-polygon test.
template <typename Points>
bool inside_polygon(const Eigen::Vector2d& p, const Points& vertices) {
  bool inside = false;
  const std::size_t n = vertices.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& vi = vertices[i];
    const Eigen::Vector2d& vj = vertices[j];
    if ((vi.y() > p.y()) != (vj.y() > p.y())) {
      const double x_cross = vj.x() + (p.y() - vj.y()) * (vi.x() - vj.x()) / (vi.y() - vj.y());
      if (p.x() < x_cross) {
        inside = !inside;
      }
    }
  }
  return inside;
}

}  // namespace fuzzynav::sim::geometry
