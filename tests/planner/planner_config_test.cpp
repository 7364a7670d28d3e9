// config/planner.yaml and the planner schema: the shipped file loads, paths resolve against
// the file's folder, bad values are refused with FILE:LINE: key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/params/config_error.hpp"
#include "core/planner/planner_factory.hpp"

namespace fuzzynav::core {
namespace {

const std::string kConfig = std::string(FUZZYNAV_SOURCE_DIR) + "/config/planner.yaml";

TEST(PlannerConfig, ShippedConfigLoads) {
  const PlannerConfig c = load_planner_config(kConfig);
  EXPECT_EQ(c.kind, PlannerKind::kFuzzy);
  EXPECT_DOUBLE_EQ(c.limits.radius_m, 0.309);
  EXPECT_GE(c.limits.max_linear_mps, 0.5);
  EXPECT_LE(c.limits.max_linear_mps, 1.0);
  const std::filesystem::path rules = std::filesystem::path(FUZZYNAV_SOURCE_DIR) / "config/rules";
  EXPECT_EQ(c.fuzzy.level1_rules, (rules / "obstacle_level1.fll").string());
  EXPECT_EQ(c.source_file, kConfig);
}

TEST(PlannerConfig, EmbeddedNodeResolvesAgainstBaseDir) {
  const PlannerConfig c =
      parse_planner_config(YAML::Load("kind: vfh\nmode: paper\n"), "daemon.yaml", "/opt/fn");
  EXPECT_EQ(c.kind, PlannerKind::kVfh);
  EXPECT_EQ(c.mode, TrapMode::kPaper);
  EXPECT_EQ(c.fuzzy.goal_level2_rules, "/opt/fn/rules/goal_level2.fll");
}

TEST(PlannerConfig, RefusesWithFileLineKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"kind: fuzzy\nrobot:\n  radius_m: 0\n", "p.yaml:3: robot.radius_m: 0 m is out of range"},
      {"vfh:\n  threshold_low: 2\n  threshold_high: 1\n",
       "p.yaml:2: vfh.threshold_low: must not exceed vfh.threshold_high"},
      {"mode: clever\n", "p.yaml:1: mode: 'clever' is not one of paper|escape|navigator"},
      {"apf:\n  rho0: 1\n", "p.yaml:2: apf.rho0: unknown key"},
      // a subnormal limit (fuzz finding 8cfbe593) is a config error, not a robot
      {"robot:\n  max_angular_radps: 4.9406564584124654e-324\n",
       "p.yaml:2: robot.max_angular_radps: "},
      {"robot:\n  max_linear_mps: 1e-9\n", "p.yaml:2: robot.max_linear_mps: "},
  };
  for (const auto& [yaml, expected] : cases) {
    try {
      (void)parse_planner_config(YAML::Load(yaml), "p.yaml", ".");
      ADD_FAILURE() << "no error for " << yaml;
    } catch (const params::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0U) << e.what();
    }
  }
}

TEST(PlannerConfig, EmptyFileGivesTheStructDefaults) {
  const PlannerConfig d;
  const PlannerConfig c = parse_planner_config(YAML::Node(), "empty.yaml", "/cfg");
  EXPECT_EQ(c.kind, d.kind);
  EXPECT_EQ(c.mode, d.mode);
  EXPECT_EQ(c.limits.radius_m, d.limits.radius_m);
  EXPECT_EQ(c.limits.max_linear_mps, d.limits.max_linear_mps);
  EXPECT_EQ(c.fuzzy.danger_weight_exponent, d.fuzzy.danger_weight_exponent);
  EXPECT_EQ(c.vfh.sector_count, d.vfh.sector_count);
  EXPECT_EQ(c.trap.stall_time_s, d.trap.stall_time_s);
  EXPECT_EQ(c.fuzzy.level1_rules, "/cfg/" + d.fuzzy.level1_rules);
  // Every key of the schema is documented with a unit column and a one-line doc.
  for (const params::ParamSpec& spec : planner_schema().specs()) {
    EXPECT_FALSE(spec.doc.empty()) << spec.key;
  }
}

TEST(PlannerConfig, StringsAreStable) {
  EXPECT_EQ(to_string(PlannerStatus::kNoRuleFired), "no_rule_fired");
  EXPECT_EQ(to_string(PlannerStatus::kGoalReached), "goal_reached");
  EXPECT_EQ(to_string(PlannerMode::kEscaping), "escaping");
  EXPECT_EQ(to_string(PlannerKind::kVfh), "vfh");
  EXPECT_EQ(to_string(TrapMode::kPaper), "paper");
}

TEST(PlannerConfig, ApfPlannerIsMade) {
  PlannerConfig c = load_planner_config(kConfig);
  c.kind = PlannerKind::kApf;
  const std::unique_ptr<Planner> p = make_planner(c);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->name(), "apf");
}

}  // namespace
}  // namespace fuzzynav::core
