#include "sim_client/app/sim_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/params/config_error.hpp"
#include "tests/sim/test_paths.hpp"

namespace fuzzynav::sim {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("fuzzynav_sim_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(SimConfig, ShippedConfigIsThePioneerRing) {
  const SimConfig c = load_sim_config(testing::config_dir() + "/sim.yaml");
  EXPECT_EQ(c.sonar_ring.name, "ring16");
  ASSERT_EQ(c.sonar_ring.sensors.size(), 16U);
  // 8 in front at +-10, 30, 50, 90 deg and 8 behind.
  int front = 0;
  for (const SensorSpec& s : c.sonar_ring.sensors) {
    front += s.mount_x_m > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(front, 8);
  EXPECT_NEAR(c.sonar_ring.sensors[3].bearing_rad, 10.0 * std::numbers::pi / 180.0, 1e-4);
  EXPECT_TRUE(std::filesystem::exists(c.planner_config_path)) << c.planner_config_path;
  EXPECT_EQ(sensor_layout(c, "lidar72").sensors.size(), 72U);
  EXPECT_EQ(sensor_layout(c, "ring16").cone_width_rad, c.sonar_ring.cone_width_rad);
  EXPECT_THROW((void)sensor_layout(c, "ring12"), std::invalid_argument);
  EXPECT_THROW((void)sensor_layout(c, "lidar0"), std::invalid_argument);
  EXPECT_THROW((void)sensor_layout(c, "lidar300"), std::invalid_argument);
}

TEST(SimConfig, ErrorsNameFileLineAndKey) {
  const std::string path =
      write_temp("bad.yaml", "episode:\n  stuck_time_s: 30\n  physics_step_s: -1\n");
  try {
    (void)load_sim_config(path);
    FAIL();
  } catch (const core::params::ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "episode.physics_step_s");
    EXPECT_EQ(std::string(e.what()).rfind(path + ":3:", 0), 0U) << e.what();
  }
  const std::string sonar =
      write_temp("sonar.yaml", "sonar:\n  sonars:\n    - [0, 0.1, 0]\n    - [0.5, 0.1]\n");
  try {
    (void)load_sim_config(sonar);
    FAIL();
  } catch (const core::params::ConfigError& e) {
    EXPECT_EQ(e.line(), 4);
  }
  const std::string sensor = write_temp("sensor.yaml", "\nsensor: sonar9\n");
  try {
    (void)load_sim_config(sensor);
    FAIL();
  } catch (const core::params::ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "sensor");
  }
}

TEST(SimConfig, PlannerChoices) {
  EXPECT_EQ(parse_planner_choice("fuzzy/paper").label, "fuzzy/paper");
  EXPECT_EQ(parse_planner_choice("fuzzy", core::TrapMode::kEscape).label, "fuzzy/escape");
  const PlannerChoice apf = parse_planner_choice("apf");
  EXPECT_EQ(apf.kind, core::PlannerKind::kApf);
  EXPECT_EQ(apf.mode, core::TrapMode::kPaper);
  EXPECT_EQ(apf.label, "apf");
  EXPECT_EQ(parse_planner_choice("vfh/escape").label, "vfh/escape");
  EXPECT_THROW((void)parse_planner_choice("dwa"), std::invalid_argument);
  EXPECT_THROW((void)parse_planner_choice("fuzzy/fast"), std::invalid_argument);
  EXPECT_EQ(split_list("a, b,,c"), (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace fuzzynav::sim
