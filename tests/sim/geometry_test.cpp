// Ray, cone and distance queries against hand-computed geometry.
#include "sim_client/world/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_client/world/obstacle_map.hpp"
#include "tests/sim/test_paths.hpp"

namespace fuzzynav::sim {
namespace {

using Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

World make_world(const std::string& body) {
  return parse_world("start 0 0 0\ngoal 10 0\n" + body, "<test>");
}

TEST(Geometry, RayCircleHandComputed) {
  // Circle at (5, 0) r 1: the ray along +x enters at 4.
  EXPECT_DOUBLE_EQ(geometry::ray_circle({0, 0}, {1, 0}, {5, 0}, 1.0), 4.0);
  // Offset by 0.6: enters at 5 - sqrt(1 - 0.36) = 4.2.
  EXPECT_NEAR(geometry::ray_circle({0, 0.6}, {1, 0}, {5, 0}, 1.0), 4.2, 1e-12);
  EXPECT_EQ(geometry::ray_circle({0, 1.5}, {1, 0}, {5, 0}, 1.0), geometry::kNoHit);
  EXPECT_EQ(geometry::ray_circle({0, 0}, {-1, 0}, {5, 0}, 1.0), geometry::kNoHit);
  EXPECT_DOUBLE_EQ(geometry::ray_circle({5, 0.5}, {1, 0}, {5, 0}, 1.0), 0.0);  // inside
}

TEST(Geometry, RaySegmentHandComputed) {
  EXPECT_DOUBLE_EQ(geometry::ray_segment({0, 0}, {1, 0}, {3, -1}, {3, 1}), 3.0);
  const Vector2d d = Vector2d(1, 1).normalized();
  EXPECT_NEAR(geometry::ray_segment({0, 0}, d, {2, 0}, {2, 5}), 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(geometry::ray_segment({0, 0}, {1, 0}, {3, 0.5}, {3, 1}), geometry::kNoHit);
  // Collinear: the nearer endpoint ahead.
  EXPECT_DOUBLE_EQ(geometry::ray_segment({0, 0}, {1, 0}, {4, 0}, {2, 0}), 2.0);
}

TEST(Geometry, ConeCircleUsesEdgeRaysWhenCentreIsOutside) {
  // Cone along +x with half width 15 deg; circle at (4, 2) r 1: its centre is at 26.6 deg,
  // outside the cone. The nearest point inside is where the +15 deg edge enters the disc.
  const geometry::Cone cone({0, 0}, 0.0, 15.0 * kDeg);
  const Vector2d edge(std::cos(15.0 * kDeg), std::sin(15.0 * kDeg));
  const double expected = geometry::ray_circle({0, 0}, edge, {4, 2}, 1.0);
  ASSERT_TRUE(std::isfinite(expected));
  EXPECT_DOUBLE_EQ(geometry::cone_circle(cone, {4, 2}, 1.0), expected);
  // By hand: the edge passes 0.897 m from the centre, so it enters at
  // t = c.e - sqrt(1 - 0.897^2) with c.e = 4 cos 15 + 2 sin 15.
  const double ce = 4.0 * std::cos(15.0 * kDeg) + 2.0 * std::sin(15.0 * kDeg);
  const double off = 4.0 * std::sin(15.0 * kDeg) - 2.0 * std::cos(15.0 * kDeg);
  EXPECT_NEAR(expected, ce - std::sqrt(1.0 - off * off), 1e-12);
  // The same disc is missed by a narrower cone (it spans 13.7 to 39.5 deg).
  EXPECT_EQ(geometry::cone_circle(geometry::Cone({0, 0}, 0.0, 10.0 * kDeg), {4, 2}, 1.0),
            geometry::kNoHit);
  // Centre inside the cone: distance to the surface.
  EXPECT_NEAR(geometry::cone_circle(cone, {3, 0.5}, 0.5), std::hypot(3.0, 0.5) - 0.5, 1e-12);
  // Far outside the cone: no hit.
  EXPECT_EQ(geometry::cone_circle(cone, {0, 3}, 0.5), geometry::kNoHit);
}

TEST(Geometry, ConeSegmentHandComputed) {
  const geometry::Cone cone({0, 0}, 0.0, 20.0 * kDeg);
  // A wall x = 2 across the cone: the perpendicular foot (2, 0) is inside.
  EXPECT_NEAR(geometry::cone_segment(cone, {2, -3}, {2, 3}), 2.0, 1e-12);
  // A wall y = 1 from x = 0.5 to 5: its foot (0, 1) is off the segment and (0.5, 1) outside
  // the cone; the nearest point inside is where the +20 deg edge crosses: 1 / sin 20.
  EXPECT_NEAR(geometry::cone_segment(cone, {0.5, 1}, {5, 1}), 1.0 / std::sin(20.0 * kDeg), 1e-12);
  // An endpoint inside: (2, 0.5) at 14 deg is the nearest point.
  EXPECT_NEAR(geometry::cone_segment(cone, {2, 0.5}, {2, 3}), std::hypot(2.0, 0.5), 1e-12);
  // Entirely beside the cone (26.6 to 56 deg).
  EXPECT_EQ(geometry::cone_segment(cone, {2, 1.0}, {2, 3}), geometry::kNoHit);
}

TEST(ObstacleMap, DistanceAndCollisionAgainstEveryPrimitive) {
  const World w = make_world("circle 5 0 1\nsegment 0 3 10 3\npolygon 0 -6 2 -6 2 -4 0 -4\n");
  const ObstacleMap map(w, 0.5);
  EXPECT_NEAR(map.distance({2, 0}, 10.0), 2.0, 1e-12);    // circle surface at x = 4
  EXPECT_NEAR(map.distance({8, 2}, 10.0), 1.0, 1e-12);    // the wall y = 3
  EXPECT_NEAR(map.distance({1, -3}, 10.0), 1.0, 1e-12);   // the square's top edge
  EXPECT_NEAR(map.distance({1, -5}, 10.0), -1.0, 1e-12);  // inside the square
  EXPECT_NEAR(map.distance({50, 50}, 2.0), 2.0, 1e-12);   // capped far away
  // A 0.3 m disc: touching counts, 1 mm off does not.
  EXPECT_TRUE(map.disc_collides({3.7, 0}, 0.3));
  EXPECT_FALSE(map.disc_collides({3.699, 0}, 0.3));
  EXPECT_TRUE(map.disc_collides({6, 2.75}, 0.3));
  EXPECT_TRUE(map.disc_collides({1, -5}, 0.3));  // deep inside the polygon, far from edges
  EXPECT_FALSE(map.disc_collides({1, -3.5}, 0.3));
}

TEST(ObstacleMap, DistanceMatchesBruteForceOnBarn) {
  const World w = load_world(testing::barn_dir() + "/world_001.txt");
  const ObstacleMap map(w, 0.5);
  for (int i = 0; i <= 13; ++i) {
    const double x = -4.8 + 0.37 * i;
    for (int j = 0; j <= 30; ++j) {
      const double y = -0.5 + 0.41 * j;
      double brute = 3.0;
      for (const Circle& c : w.circles) {
        brute = std::min(brute, (Vector2d(x, y) - c.center_m).norm() - c.radius_m);
      }
      ASSERT_NEAR(map.distance({x, y}, 3.0), brute, 1e-12) << x << " " << y;
    }
  }
}

TEST(ObstacleMap, RayAndConeCastsMatchBruteForce) {
  const World w = make_world(
      "circle 3 0 0.5\ncircle 1.5 1.5 0.3\nsegment -4 -1 -4 1\npolygon 0 -3 1 -3 1 -2\n");
  const ObstacleMap map(w, 0.5);
  std::vector<ObstacleMap::Candidate> candidates;
  map.gather({0, 0}, 6.0, candidates);
  EXPECT_EQ(candidates.size(), 2U + 1U + 3U);  // two circles, a segment, three polygon edges
  for (int i = 0; i < 360; i += 7) {
    const double a = i * kDeg;
    const Vector2d dir(std::cos(a), std::sin(a));
    double ray = 5.0;
    double cone = 5.0;
    for (const Circle& c : w.circles) {
      ray = std::min(ray, geometry::ray_circle({0, 0}, dir, c.center_m, c.radius_m));
      cone = std::min(cone, geometry::cone_circle(geometry::Cone({0, 0}, a, 10 * kDeg), c.center_m,
                                                  c.radius_m));
    }
    std::vector<Segment> segs = w.segments;
    const auto& v = w.polygons[0].vertices_m;
    for (std::size_t k = 0; k < v.size(); ++k) {
      segs.push_back({v[k], v[(k + 1) % v.size()]});
    }
    for (const Segment& s : segs) {
      ray = std::min(ray, geometry::ray_segment({0, 0}, dir, s.a_m, s.b_m));
      cone = std::min(cone,
                      geometry::cone_segment(geometry::Cone({0, 0}, a, 10 * kDeg), s.a_m, s.b_m));
    }
    EXPECT_NEAR(map.ray_cast({0, 0}, dir, 5.0), ray, 1e-12) << i;
    EXPECT_NEAR(map.cone_cast(candidates, {0, 0}, a, 10 * kDeg, 5.0), cone, 1e-12) << i;
  }
  // Hand-computed: straight ahead hits the circle at 2.5; a wide cone sees the nearer circle.
  EXPECT_DOUBLE_EQ(map.ray_cast({0, 0}, {1, 0}, 5.0), 2.5);
  EXPECT_NEAR(map.cone_cast(candidates, {0, 0}, 0.0, 50 * kDeg, 5.0), std::sqrt(4.5) - 0.3, 1e-12);
}

}  // namespace
}  // namespace fuzzynav::sim

namespace fuzzynav::sim {
namespace {

TEST(ObstacleMap, BarnRayAndConeCastsMatchBruteForce) {
  const World w = load_world(testing::barn_dir() + "/world_001.txt");
  const ObstacleMap map(w, 0.5);
  std::vector<ObstacleMap::Candidate> candidates;
  for (const Eigen::Vector2d& origin :
       {Eigen::Vector2d(-2.25, 3.0), Eigen::Vector2d(-2.0, 6.5), Eigen::Vector2d(-1.0, 9.0)}) {
    map.gather(origin, 5.0, candidates);
    for (int i = 0; i < 360; i += 5) {
      const double a = i * kDeg;
      const Vector2d dir(std::cos(a), std::sin(a));
      double ray = 5.0;
      double cone = 5.0;
      for (const Circle& c : w.circles) {
        ray = std::min(ray, geometry::ray_circle(origin, dir, c.center_m, c.radius_m));
        cone = std::min(cone, geometry::cone_circle(geometry::Cone(origin, a, 12.5 * kDeg),
                                                    c.center_m, c.radius_m));
      }
      ASSERT_NEAR(map.ray_cast(origin, dir, 5.0), ray, 1e-12) << origin.transpose() << " " << i;
      ASSERT_NEAR(map.cone_cast(candidates, origin, a, 12.5 * kDeg, 5.0), cone, 1e-12)
          << origin.transpose() << " " << i;
    }
  }
}

}  // namespace
}  // namespace fuzzynav::sim
