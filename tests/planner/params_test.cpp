// fuzzynav::params: schema defaults, YAML values, and refusals with FILE:LINE: key: what.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/params/yaml_loader.hpp"

namespace fuzzynav::core::params {
namespace {

Schema test_schema() {
  Schema s;
  s.add(real("robot.radius_m", "m", 0.01, 5.0, 0.3, "disc radius"));
  s.add(integer("count", "", 1, 10, 4, "a count"));
  s.add(boolean("enabled", true, "a switch"));
  s.add(choice("kind", {"fuzzy", "apf"}, "fuzzy", "which"));
  s.add(path("rules", "rules/a.fll", "rule file"));
  s.add(text("name", "robot", "a name"));
  s.add(section("robots", "free-form list"));
  return s;
}

ParamValues load(const std::string& yaml) {
  return load_params(test_schema(), YAML::Load(yaml), "cfg.yaml", "/etc/fuzzynav");
}

// Loads `yaml`, expects a ConfigError, returns its what().
std::string error_of(const std::string& yaml) {
  try {
    (void)load(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Params, DefaultsWhenEmpty) {
  const ParamValues v = load("");
  EXPECT_DOUBLE_EQ(v.real("robot.radius_m"), 0.3);
  EXPECT_EQ(v.integer("count"), 4);
  EXPECT_TRUE(v.boolean("enabled"));
  EXPECT_EQ(v.text("kind"), "fuzzy");
  EXPECT_EQ(v.text("rules"), "/etc/fuzzynav/rules/a.fll");
  EXPECT_EQ(v.text("name"), "robot");
  EXPECT_FALSE(v.is_set("count"));
  EXPECT_EQ(v.line("count"), 0);
  EXPECT_TRUE(v.section("robots").IsNull() || !v.section("robots").IsDefined());
}

TEST(Params, ValuesAndLines) {
  const ParamValues v = load(
      "robot:\n"
      "  radius_m: 0.5\n"
      "count: 7\n"
      "enabled: false\n"
      "kind: apf\n"
      "rules: /abs/b.fll\n"
      "robots:\n"
      "  - id: 1\n");
  EXPECT_DOUBLE_EQ(v.real("robot.radius_m"), 0.5);
  EXPECT_EQ(v.line("robot.radius_m"), 2);
  EXPECT_EQ(v.integer("count"), 7);
  EXPECT_DOUBLE_EQ(v.real("count"), 7.0);
  EXPECT_FALSE(v.boolean("enabled"));
  EXPECT_EQ(v.text("kind"), "apf");
  EXPECT_EQ(v.text("rules"), "/abs/b.fll");
  EXPECT_TRUE(v.section("robots").IsSequence());
  EXPECT_TRUE(v.is_set("kind"));
}

struct BadCase {
  const char* yaml;
  const char* expected_what;
};

TEST(Params, RefusesWithFileLineKey) {
  const BadCase cases[] = {
      {"robot:\n  radius_m: 9\n", "cfg.yaml:2: robot.radius_m: 9 m is out of range [0.01, 5]"},
      {"robot:\n  radius_m: -0.1\n", "cfg.yaml:2: robot.radius_m: -0.1 m is out of range"},
      {"robot:\n  radius_m: abc\n", "cfg.yaml:2: robot.radius_m: expected a number, got 'abc'"},
      {"robot:\n  radius_m: .nan\n", "cfg.yaml:2: robot.radius_m: must be finite"},
      {"robot:\n  radius_m: [1, 2]\n", "cfg.yaml:2: robot.radius_m: expected a real, got a list"},
      {"robot:\n  radius_m:\n", "cfg.yaml:2: robot.radius_m: expected a real, got nothing"},
      {"\n\ncount: 2.5\n", "cfg.yaml:3: count: expected an integer, got '2.5'"},
      {"count: 11\n", "cfg.yaml:1: count: 11 is out of range [1, 10]"},
      {"enabled: maybe\n", "cfg.yaml:1: enabled: expected true or false, got 'maybe'"},
      {"kind: vfh\n", "cfg.yaml:1: kind: 'vfh' is not one of fuzzy|apf"},
      {"robot:\n  radius: 0.3\n",
       "cfg.yaml:2: robot.radius: unknown key (did you mean 'robot.radius_m'?)"},
      {"colour: red\n", "cfg.yaml:1: colour: unknown key"},
      {"robot: 3\n", "cfg.yaml:1: robot: expected a mapping, got '3'"},
      {"rules: ''\n", "cfg.yaml:1: rules: empty path"},
      {"count: 2\ncount: 3\n", "cfg.yaml:"},  // duplicate keys: refused, whatever yaml-cpp says
  };
  for (const BadCase& c : cases) {
    const std::string what = error_of(c.yaml);
    EXPECT_EQ(what.rfind(c.expected_what, 0), 0U) << "yaml:\n" << c.yaml << "what: " << what;
  }
}

TEST(Params, YamlSyntaxErrorHasLine) {
  const std::string file = std::string(FUZZYNAV_BINARY_DIR) + "/params_syntax_error.yaml";
  std::ofstream(file) << "count: 2\nrobot: {radius_m: 0.3\n\n";
  try {
    (void)load_params_file(test_schema(), file);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_GT(e.line(), 0);
    EXPECT_EQ(std::string(e.what()).rfind(file + ":", 0), 0U) << e.what();
  }
}

TEST(Params, MissingFile) {
  try {
    (void)load_params_file(test_schema(), "/nonexistent/x.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: cannot open file");
  }
}

TEST(Params, SchemaRefusesBadDefaultsAndClashes) {
  Schema s;
  EXPECT_THROW(s.add(real("a", "m", 0.0, 1.0, 2.0, "default out of bounds")), std::logic_error);
  s.add(real("a.b", "m", 0.0, 1.0, 0.5, "ok"));
  EXPECT_THROW(s.add(real("a", "m", 0.0, 1.0, 0.5, "prefix clash")), std::logic_error);
  EXPECT_THROW(s.add(real("a.b", "m", 0.0, 1.0, 0.5, "duplicate")), std::logic_error);
  EXPECT_THROW(s.add(choice("c", {"x"}, "y", "default not a choice")), std::logic_error);
}

TEST(Params, MarkdownListsEveryKey) {
  const auto schema = test_schema();  // range-for over a temporary's member would dangle
  const std::string md = schema.markdown();
  for (const ParamSpec& spec : schema.specs()) {
    EXPECT_NE(md.find("`" + spec.key + "`"), std::string::npos) << spec.key;
  }
  EXPECT_NE(md.find("[0.01, 5]"), std::string::npos);
}

TEST(Params, WrongAccessIsALogicError) {
  const ParamValues v = load("");
  EXPECT_THROW((void)v.boolean("count"), std::logic_error);
  EXPECT_THROW((void)v.real("nope"), std::logic_error);
}

}  // namespace
}  // namespace fuzzynav::core::params
