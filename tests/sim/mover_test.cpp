// Moving obstacles (issue 22): trajectories, the world-file keyword and its errors, and
// sensing a mover where it is at the sensing time.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "sim_client/sensor/range_sensor.hpp"
#include "sim_client/world/moving_obstacles.hpp"
#include "sim_client/world/trajectory.hpp"
#include "sim_client/world/world.hpp"
#include "tests/sim/test_paths.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::sim {
namespace {

void expect_at(const Trajectory& tr, double t, double x, double y, double tol = 1e-9) {
  const Eigen::Vector2d p = tr.position(t);
  EXPECT_NEAR(p.x(), x, tol) << "t = " << t;
  EXPECT_NEAR(p.y(), y, tol) << "t = " << t;
}

// Largest jump between positions dt apart over two periods, over dt: at most the top speed
// for a continuous path.
double max_step_speed(const Trajectory& tr, double dt) {
  double worst = 0.0;
  for (double t = -tr.period_s(); t < tr.period_s(); t += dt) {
    worst = std::max(worst, (tr.position(t + dt) - tr.position(t)).norm() / dt);
  }
  return worst;
}

const std::vector<Eigen::Vector2d> kSquare{{0, 0}, {1, 0}, {1, 1}, {0, 1}};

TEST(Trajectory, LoopGoesRoundAndCloses) {
  const Trajectory tr(TrajectoryMode::kLoop, kSquare, {1.0});
  EXPECT_DOUBLE_EQ(tr.period_s(), 4.0);
  EXPECT_DOUBLE_EQ(tr.length_m(), 4.0);
  expect_at(tr, 0.0, 0, 0);
  expect_at(tr, 0.5, 0.5, 0);
  expect_at(tr, 1.5, 1, 0.5);
  expect_at(tr, 2.5, 0.5, 1);
  expect_at(tr, 3.5, 0, 0.5);  // the closing leg
  expect_at(tr, 4.25, 0.25, 0);
  expect_at(tr, -0.5, 0, 0.5);  // periodic backwards too
  EXPECT_LE(max_step_speed(tr, 0.01), 1.0 + 1e-9);
}

TEST(Trajectory, LoopWithOneSpeedPerLeg) {
  const Trajectory tr(TrajectoryMode::kLoop, kSquare, {1.0, 2.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(tr.period_s(), 3.0);
  expect_at(tr, 1.25, 1, 0.5);  // second leg at 2 m/s, entered at t = 1
  expect_at(tr, 2.0, 0.5, 1);
  expect_at(tr, 2.75, 0, 0.5);
  EXPECT_LE(max_step_speed(tr, 0.01), 2.0 + 1e-9);
}

TEST(Trajectory, PingPongGoesBackAndForth) {
  const Trajectory tr(TrajectoryMode::kPingPong, {{0, 0}, {2, 0}, {2, 1}}, {1.0});
  EXPECT_DOUBLE_EQ(tr.pass_time_s(), 3.0);
  EXPECT_DOUBLE_EQ(tr.period_s(), 6.0);
  expect_at(tr, 1.0, 1, 0);
  expect_at(tr, 2.5, 2, 0.5);
  expect_at(tr, 3.0, 2, 1);    // the far end
  expect_at(tr, 3.5, 2, 0.5);  // on the way back
  expect_at(tr, 5.0, 1, 0);
  expect_at(tr, 6.0, 0, 0);
  expect_at(tr, 7.0, 1, 0);
  EXPECT_LE(max_step_speed(tr, 0.01), 1.0 + 1e-9);
}

TEST(Trajectory, ClosedCurvePassesThroughItsPointsAtConstantSpeed) {
  const std::vector<Eigen::Vector2d> pts{{0, 0}, {4, -1}, {6, 2}, {2, 4}, {-1, 2}};
  const Trajectory tr(TrajectoryMode::kCurve, pts, {0.8});
  EXPECT_NEAR(tr.period_s(), tr.length_m() / 0.8, 1e-12);
  EXPECT_GT(tr.length_m(), 18.0);  // the chords alone are 18.03 m
  expect_at(tr, 0.0, 0, 0, 1e-12);
  // Continuous and closed: the period end meets the start.
  const Eigen::Vector2d a = tr.position(tr.period_s() - 1e-6);
  const Eigen::Vector2d b = tr.position(tr.period_s() + 1e-6);
  EXPECT_LT((a - b).norm(), 1e-5);
  // Goes through every control point.
  for (const Eigen::Vector2d& p : pts) {
    double nearest = 1e9;
    for (double t = 0.0; t < tr.period_s(); t += 0.005) {
      nearest = std::min(nearest, (tr.position(t) - p).norm());
    }
    EXPECT_LT(nearest, 0.005) << p.transpose();
  }
  // Arc-length parametrised: the speed stays within 1 % of the given one.
  for (double t = 0.0; t < tr.period_s(); t += 0.1) {
    const double v = (tr.position(t + 0.01) - tr.position(t)).norm() / 0.01;
    EXPECT_NEAR(v, 0.8, 0.008) << "t = " << t;
  }
  // Smooth: the direction of motion turns gradually (no corner at the control points).
  for (double t = 0.0; t < tr.period_s(); t += 0.05) {
    const Eigen::Vector2d d1 = tr.position(t) - tr.position(t - 0.02);
    const Eigen::Vector2d d2 = tr.position(t + 0.02) - tr.position(t);
    EXPECT_GT(d1.normalized().dot(d2.normalized()), 0.98) << "t = " << t;
  }
}

TEST(Trajectory, OpenCurvePingPongEndsAtItsEnds) {
  const Trajectory tr(TrajectoryMode::kCurvePingPong, {{0, 0}, {2, 1}, {4, 0}}, {0.5});
  const double pass = tr.pass_time_s();
  EXPECT_GT(tr.length_m(), 4.0);
  expect_at(tr, 0.0, 0, 0, 1e-12);
  expect_at(tr, pass, 4, 0, 1e-9);
  expect_at(tr, 2.0 * pass, 0, 0, 1e-9);
  EXPECT_LT((tr.position(0.3 * pass) - tr.position(1.7 * pass)).norm(), 1e-9);  // same way back
  EXPECT_LE(max_step_speed(tr, 0.01), 0.5 * 1.01);
}

TEST(Trajectory, RejectsBadPaths) {
  EXPECT_THROW(Trajectory(TrajectoryMode::kLoop, {{0, 0}}, {1.0}), std::invalid_argument);
  EXPECT_THROW(Trajectory(TrajectoryMode::kCurve, {{0, 0}, {1, 0}}, {1.0}), std::invalid_argument);
  EXPECT_THROW(Trajectory(TrajectoryMode::kPingPong, {{0, 0}, {0, 0}}, {1.0}),
               std::invalid_argument);
  EXPECT_THROW(Trajectory(TrajectoryMode::kLoop, kSquare, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(Trajectory(TrajectoryMode::kCurve, kSquare, {1.0, 1.0, 1.0, 1.0}),
               std::invalid_argument);
  EXPECT_THROW(Trajectory(TrajectoryMode::kLoop, kSquare, {0.0}), std::invalid_argument);
}

TEST(WorldFile, MoversParse) {
  const World w = parse_world(
      "start 0 0 0\ngoal 10 0\ncircle 5 5 0.2\nobstacle_count 1\n"
      "mover cart box 1.0 0.5 pingpong speeds 0.5 1.0 phase 2 points 3 -2 3 2 4 2\n"
      "mover ped disc 0.3 curve speed 1.2 points 6 -3 7 0 6 3 5 0\n",
      "m.txt");
  ASSERT_EQ(w.movers.size(), 2U);
  const Mover& cart = w.movers[0];
  EXPECT_EQ(cart.name, "cart");
  EXPECT_EQ(cart.shape, MoverShape::kBox);
  EXPECT_DOUBLE_EQ(cart.half_size_m.x(), 0.5);
  EXPECT_DOUBLE_EQ(cart.half_size_m.y(), 0.25);
  EXPECT_EQ(cart.line, 5U);
  EXPECT_EQ(cart.trajectory.mode(), TrajectoryMode::kPingPong);
  // phase 2 s: at t = 0 the cart is 1 m up the first leg (0.5 m/s).
  EXPECT_NEAR(cart.center_at(0.0).y(), -1.0, 1e-12);
  // 4 m up at 0.5 m/s (8 s), 1 m across at 1 m/s (1 s), then back.
  EXPECT_NEAR(cart.center_at(6.0).y(), 2.0, 1e-12);
  EXPECT_NEAR(cart.center_at(6.5).x(), 3.5, 1e-12);
  EXPECT_NEAR(cart.center_at(7.0).x(), 4.0, 1e-12);
  EXPECT_NEAR(cart.center_at(8.0).x(), 3.0, 1e-12);
  EXPECT_NEAR(cart.center_at(8.0).y(), 2.0, 1e-12);
  EXPECT_NEAR(cart.center_at(10.0).y(), 1.0, 1e-12);
  const Mover& ped = w.movers[1];
  EXPECT_EQ(ped.shape, MoverShape::kDisc);
  EXPECT_DOUBLE_EQ(ped.radius_m, 0.3);
  EXPECT_EQ(ped.trajectory.mode(), TrajectoryMode::kCurve);
  EXPECT_EQ(ped.trajectory.points().size(), 4U);
}

TEST(WorldFile, BarnWorldHasNoMovers) {
  const World w = load_world(testing::barn_dir() + "/world_100.txt");
  EXPECT_TRUE(w.movers.empty());
  EXPECT_FALSE(w.circles.empty());
}

TEST(WorldFile, ShippedMoverScenariosAreAsDescribed) {
  const std::string dir = testing::config_dir() + "/worlds/scenarios/";
  const World head_on = load_world(dir + "head_on.txt");
  ASSERT_EQ(head_on.movers.size(), 1U);
  EXPECT_EQ(head_on.movers[0].name, "walker");
  EXPECT_NEAR(head_on.movers[0].center_at(0.0).x(), 9.0, 1e-12);
  EXPECT_NEAR(head_on.movers[0].center_at(4.0).x(), 7.0, 1e-12);  // 0.5 m/s towards the start
  const World crossing = load_world(dir + "crossing.txt");
  ASSERT_EQ(crossing.movers.size(), 1U);
  EXPECT_NEAR(crossing.movers[0].center_at(0.0).y(), -4.5, 1e-12);
  const Eigen::Vector2d on_course = crossing.movers[0].center_at(7.5);
  EXPECT_NEAR(on_course.x(), 5.0, 1e-12);
  EXPECT_NEAR(on_course.y(), 0.0, 1e-12);
}

struct BadMover {
  const char* line;
  const char* expected;  // start of the message
};

class MoverErrors : public ::testing::TestWithParam<BadMover> {};

TEST_P(MoverErrors, ReportFileAndLine) {
  const std::string text = std::string("start 0 0 0\ngoal 1 1\n# movers\n") + GetParam().line;
  try {
    (void)parse_world(text, "bad.txt");
    FAIL() << "no error for: " << GetParam().line;
  } catch (const WorldError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(GetParam().expected, 0), 0U) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, MoverErrors,
    ::testing::Values(
        BadMover{"mover\n", "bad.txt:4: mover expects a name"},
        BadMover{"mover 3 disc 1 loop speed 1 points 0 0 1 1\n", "bad.txt:4: mover expects a name"},
        BadMover{"mover a blob 1 loop speed 1 points 0 0 1 1\n",
                 "bad.txt:4: mover a: unknown shape"},
        BadMover{"mover a disc -1 loop speed 1 points 0 0 1 1\n", "bad.txt:4: mover must be > 0"},
        BadMover{"mover a disc 1 zigzag speed 1 points 0 0 1 1\n",
                 "bad.txt:4: mover a: unknown mode 'zigzag'"},
        BadMover{"mover a disc 1 loop points 0 0 1 1\n", "bad.txt:4: mover a: missing 'speed V'"},
        BadMover{"mover a disc 1 loop speed 1\n", "bad.txt:4: mover a: missing 'points"},
        BadMover{"mover a disc 1 loop speed 1 points 0 0 1\n",
                 "bad.txt:4: mover a: points expects x y pairs"},
        BadMover{"mover a disc 1 loop speed 1 points 0 0 1 x\n", "bad.txt:4: mover: 'x' is not"},
        BadMover{"mover a disc 1 loop speed 1 points 0 0\n",
                 "bad.txt:4: mover a: loop needs at least 2 points"},
        BadMover{"mover a disc 1 curve speed 1 points 0 0 1 1\n",
                 "bad.txt:4: mover a: curve needs at least 3 points"},
        BadMover{"mover a disc 1 pingpong speed 1 points 0 0 0 0\n",
                 "bad.txt:4: mover a: points 1 and 2 coincide"},
        BadMover{"mover a disc 1 loop speeds 1 2 points 0 0 1 0 1 1\n",
                 "bad.txt:4: mover a: expected 1 speed or one per leg (3)"},
        BadMover{"mover a disc 1 loop speed 1 wobble 3 points 0 0 1 1\n",
                 "bad.txt:4: mover a: unknown field 'wobble'"},
        BadMover{"mover a disc 1 loop speed 1 points 0 0 1 1\nmover a disc 1 loop speed 1 points "
                 "0 0 1 1\n",
                 "bad.txt:5: mover a: name already used on line 4"}));

// A mover at the sensing time: pingpong up and down the line x = 2 at 1 m/s, centre at
// (2, -5) at t = 0 and (2, 0) at t = 5.
World crossing_world() {
  return parse_world(
      "start 0 0 0\ngoal 10 0\nmover ped disc 0.5 pingpong speed 1 points 2 -5 2 5\n"
      "mover cart box 1 1 pingpong speed 1 points -3 -8 -3 8\n",
      "crossing.txt");
}

TEST(MovingObstacles, QueriesAtTheirTime) {
  MovingObstacles movers(crossing_world());
  ASSERT_EQ(movers.size(), 2U);
  movers.set_time(5.0);
  EXPECT_NEAR(movers.center(0).y(), 0.0, 1e-12);
  std::ptrdiff_t nearest = -1;
  EXPECT_NEAR(movers.distance({0, 0}, 5.0, &nearest), 1.5, 1e-12);
  EXPECT_EQ(nearest, 0);
  EXPECT_NEAR(movers.distance({2, 0.2}, 5.0), -0.3, 1e-12);  // inside the disc
  EXPECT_NEAR(movers.ray_cast({0, 0}, {1, 0}, 5.0), 1.5, 1e-12);
  EXPECT_NEAR(movers.cone_cast({0, 0}, 0.0, 0.2, 5.0), 1.5, 1e-12);
  // The box (1 x 1, centre x = -3) crosses y = 0 at t = 8.
  movers.set_time(8.0);
  EXPECT_NEAR(movers.ray_cast({0, 0}, {-1, 0}, 5.0), 2.5, 1e-12);
  EXPECT_NEAR(movers.distance({-1, 0}, 5.0, &nearest), 1.5, 1e-12);
  EXPECT_EQ(nearest, 1);
  EXPECT_NEAR(movers.cone_cast({0, 0}, std::numbers::pi, 0.2, 5.0), 2.5, 1e-12);
  // At t = 0 both are far below the x axis: nothing ahead.
  movers.set_time(0.0);
  EXPECT_DOUBLE_EQ(movers.ray_cast({0, 0}, {1, 0}, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(movers.cone_cast({0, 0}, 0.0, 0.2, 5.0), 5.0);
}

SensorLayout noise_free(std::size_t beams, double cone_width_rad) {
  SensorLayout l = make_beam_ring("ring", beams, 2.0 * std::numbers::pi);
  l.cone_width_rad = cone_width_rad;
  l.noise = {};
  return l;
}

TEST(MovingObstacles, SensorsSeeAMoverWhereItIsAtTheSensingTime) {
  const World world = crossing_world();
  const ObstacleMap map(world);
  MovingObstacles movers(world);
  // 8 beams / 8 cones all round; index 4 points straight ahead (bearing 0).
  for (const double cone : {0.0, 0.4}) {
    RangeSensor sensor(noise_free(8, cone), 1);
    ASSERT_NEAR(sensor.layout().sensors[3].bearing_rad, 0.0, 1e-12);
    std::array<core::RangeReading, 8> out{};
    movers.set_time(5.0);
    sensor.sense(map, &movers, {0, 0, 0}, out);
    EXPECT_NEAR(out[3].range_m, 1.5, 1e-12) << "cone " << cone;
    EXPECT_NEAR(sensor.true_range(map, &movers, {0, 0, 0}, 3), 1.5, 1e-12);
    // Half a second later it has moved 0.5 m on: the beam misses it, the cone (±0.2 rad)
    // still sees its edge.
    movers.set_time(5.6);
    sensor.sense(map, &movers, {0, 0, 0}, out);
    if (cone == 0.0) {
      EXPECT_DOUBLE_EQ(out[3].range_m, 5.0);
    } else {
      const double d = std::hypot(2.0, 0.6);
      EXPECT_GT(out[3].range_m, d - 0.5);
      EXPECT_LT(out[3].range_m, 5.0);
    }
    // Without movers the sensor sees nothing there.
    sensor.sense(map, nullptr, {0, 0, 0}, out);
    EXPECT_DOUBLE_EQ(out[3].range_m, 5.0);
  }
  // Sensing among movers does not allocate.
  RangeSensor sonar(noise_free(8, 0.4), 1);
  std::array<core::RangeReading, 8> out{};
  sonar.sense(map, &movers, {0, 0, 0}, out);
  const fuzzynav::testing::AllocationScope scope;
  for (int i = 0; i < 20; ++i) {
    movers.set_time(0.25 * i);
    sonar.sense(map, &movers, {0, 0, 0}, out);
  }
  EXPECT_EQ(scope.allocations(), 0U);
}

}  // namespace
}  // namespace fuzzynav::sim
