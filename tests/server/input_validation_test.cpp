// What reaches the planner (server/control/input_validation.hpp): each malformed field of a
// scan, pose or goal gets its own fault, and a faulty scan copies nothing.
#include "server/control/input_validation.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "tests/support/sonar_ring.hpp"

namespace fuzzynav::server::control {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxRangeM = 20.0;

InputFault check_scan(const transport::SonarSample& s, std::size_t& count) {
  std::array<core::RangeReading, core::kMaxReadings> out{};
  count = 99;
  return validate_sonar(s, kMaxRangeM, out, count);
}

TEST(InputValidation, AGoodScanIsCopiedWhole) {
  const transport::SonarSample s = testing::sonar_ring("r", 1, 2.0);
  std::array<core::RangeReading, core::kMaxReadings> out{};
  std::size_t count = 0;
  ASSERT_EQ(validate_sonar(s, kMaxRangeM, out, count), InputFault::kNone);
  ASSERT_EQ(count, 16U);
  EXPECT_EQ(out[15].bearing_rad, s.readings[15].bearing_rad);
  EXPECT_EQ(out[15].range_m, 2.0);
}

TEST(InputValidation, EachMalformedReadingFieldHasItsFault) {
  struct Case {
    std::string what;
    std::function<void(core::RangeReading&)> spoil;
    InputFault expected;
  };
  const std::vector<Case> cases = {
      {"NaN range", [](core::RangeReading& r) { r.range_m = kNan; }, InputFault::kNonFinite},
      {"inf range", [](core::RangeReading& r) { r.range_m = kInf; }, InputFault::kNonFinite},
      {"NaN bearing", [](core::RangeReading& r) { r.bearing_rad = kNan; }, InputFault::kNonFinite},
      {"NaN mount x", [](core::RangeReading& r) { r.mount_x_m = kNan; }, InputFault::kNonFinite},
      {"inf mount y", [](core::RangeReading& r) { r.mount_y_m = -kInf; }, InputFault::kNonFinite},
      {"NaN cone", [](core::RangeReading& r) { r.cone_width_rad = kNan; }, InputFault::kNonFinite},
      {"NaN min range", [](core::RangeReading& r) { r.min_range_m = kNan; },
       InputFault::kNonFinite},
      {"negative range", [](core::RangeReading& r) { r.range_m = -0.1; }, InputFault::kNegative},
      {"negative cone", [](core::RangeReading& r) { r.cone_width_rad = -0.1; },
       InputFault::kNegative},
      {"negative min range", [](core::RangeReading& r) { r.min_range_m = -1.0; },
       InputFault::kNegative},
      {"range beyond the bound", [](core::RangeReading& r) { r.range_m = kMaxRangeM + 1.0; },
       InputFault::kOutOfRange},
      {"max range beyond the bound",
       [](core::RangeReading& r) { r.max_range_m = kMaxRangeM + 1.0; }, InputFault::kOutOfRange},
      {"min range > max range",
       [](core::RangeReading& r) {
         r.min_range_m = 3.0;
         r.max_range_m = 2.0;
       },
       InputFault::kOutOfRange},
      {"|bearing| > 2 pi", [](core::RangeReading& r) { r.bearing_rad = -2.0 * M_PI - 0.01; },
       InputFault::kOutOfRange},
      {"cone > 2 pi", [](core::RangeReading& r) { r.cone_width_rad = 2.0 * M_PI + 0.01; },
       InputFault::kOutOfRange},
  };
  for (const Case& c : cases) {
    transport::SonarSample s = testing::sonar_ring("r", 1, 2.0);
    c.spoil(s.readings[7]);
    std::size_t count = 0;
    EXPECT_EQ(check_scan(s, count), c.expected) << c.what;
    EXPECT_EQ(count, 0U) << c.what << ": nothing copied";
  }
}

TEST(InputValidation, ScanSizesOutsideTheWireBoundAreRefused) {
  std::size_t count = 0;
  transport::SonarSample empty = testing::sonar_ring("r", 1, 2.0, 0);
  EXPECT_EQ(check_scan(empty, count), InputFault::kNoReadings);
  EXPECT_EQ(count, 0U);

  transport::SonarSample big = testing::sonar_ring("r", 1, 2.0, core::kMaxReadings);
  EXPECT_EQ(check_scan(big, count), InputFault::kNone);  // exactly the bound is fine
  EXPECT_EQ(count, core::kMaxReadings);
  big.received_count = core::kMaxReadings + 1;  // the wire carried more than it may
  EXPECT_EQ(check_scan(big, count), InputFault::kOversized);
  EXPECT_EQ(count, 0U);
  big.received_count = core::kMaxReadings;
  big.reading_count = core::kMaxReadings + 1;  // a count beyond the array
  EXPECT_EQ(check_scan(big, count), InputFault::kOversized);

  // More readings than the caller's buffer holds.
  transport::SonarSample s = testing::sonar_ring("r", 1, 2.0, 16);
  std::array<core::RangeReading, 8> small{};
  EXPECT_EQ(validate_sonar(s, kMaxRangeM, small, count), InputFault::kOversized);
  EXPECT_EQ(count, 0U);
}

TEST(InputValidation, PoseNeedsFiniteFields) {
  transport::PoseSample p;
  EXPECT_EQ(validate_pose(p), InputFault::kNone);
  for (int field = 0; field < 5; ++field) {
    transport::PoseSample bad;
    double* f[5] = {&bad.pose.x_m, &bad.pose.y_m, &bad.pose.theta_rad, &bad.linear_mps,
                    &bad.angular_radps};
    *f[field] = field % 2 == 0 ? kNan : kInf;
    EXPECT_EQ(validate_pose(bad), InputFault::kNonFinite) << "field " << field;
  }
}

TEST(InputValidation, GoalNeedsFiniteFieldsAndAPositiveTolerance) {
  transport::GoalSample g;
  g.goal = core::Goal{3.0, 4.0, 0.5, true};
  EXPECT_EQ(validate_goal(g), InputFault::kNone);
  for (double core::Goal::*field : {&core::Goal::x_m, &core::Goal::y_m, &core::Goal::tolerance_m}) {
    for (const double v : {kNan, kInf, -kInf}) {
      transport::GoalSample bad = g;
      bad.goal.*field = v;
      EXPECT_EQ(validate_goal(bad), InputFault::kNonFinite) << v;
    }
  }
  for (const double tol : {0.0, -0.5}) {
    transport::GoalSample bad = g;
    bad.goal.tolerance_m = tol;
    EXPECT_EQ(validate_goal(bad), InputFault::kBadTolerance) << tol;
    bad.goal.active = false;  // cancelling a goal: its tolerance does not matter
    EXPECT_EQ(validate_goal(bad), InputFault::kNone) << tol;
  }
}

TEST(InputValidation, EveryFaultHasAText) {
  for (const InputFault f :
       {InputFault::kNone, InputFault::kNoReadings, InputFault::kOversized, InputFault::kNonFinite,
        InputFault::kNegative, InputFault::kOutOfRange, InputFault::kBadTolerance}) {
    EXPECT_NE(to_string(f), "unknown");
    EXPECT_FALSE(to_string(f).empty());
  }
}

}  // namespace
}  // namespace fuzzynav::server::control
