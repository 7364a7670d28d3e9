#include "server/record/recorded_config.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/planner/planner_factory.hpp"

namespace fuzzynav::record {
namespace {

namespace fs = std::filesystem;

using RulePath = std::string core::FuzzyParams::*;
constexpr std::array<std::pair<const char*, RulePath>, 4> kRules = {{
    {"fuzzy.level1_rules", &core::FuzzyParams::level1_rules},
    {"fuzzy.level2_rules", &core::FuzzyParams::level2_rules},
    {"fuzzy.goal_level1_rules", &core::FuzzyParams::goal_level1_rules},
    {"fuzzy.goal_level2_rules", &core::FuzzyParams::goal_level2_rules},
}};

using LimitField = double core::RobotLimits::*;
constexpr std::array<std::pair<const char*, LimitField>, 7> kLimits = {{
    {"limits.radius_m", &core::RobotLimits::radius_m},
    {"limits.max_linear_mps", &core::RobotLimits::max_linear_mps},
    {"limits.max_angular_radps", &core::RobotLimits::max_angular_radps},
    {"limits.max_linear_accel_mps2", &core::RobotLimits::max_linear_accel_mps2},
    {"limits.max_angular_accel_radps2", &core::RobotLimits::max_angular_accel_radps2},
    {"limits.wheelbase_m", &core::RobotLimits::wheelbase_m},
    {"limits.max_steer_rad", &core::RobotLimits::max_steer_rad},
}};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ": cannot read");
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) {
    throw std::runtime_error(path.string() + ": cannot write");
  }
}

std::string hex(double v) {
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%a", v);
  return buf.data();
}

const std::string& need(const ConfigMetadata& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end()) {
    throw std::runtime_error("the recorded configuration has no '" + key + "'");
  }
  return it->second;
}

double parse_hex(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw std::runtime_error("the recorded " + key + " '" + text + "' is not a number");
  }
  return v;
}

core::PlannerKind parse_kind(const std::string& s) {
  for (auto k : {core::PlannerKind::kFuzzy, core::PlannerKind::kApf, core::PlannerKind::kVfh}) {
    if (core::to_string(k) == s) {
      return k;
    }
  }
  throw std::runtime_error("the recorded kind '" + s + "' is unknown");
}

core::TrapMode parse_mode(const std::string& s) {
  for (auto m : {core::TrapMode::kPaper, core::TrapMode::kEscape, core::TrapMode::kNavigator}) {
    if (core::to_string(m) == s) {
      return m;
    }
  }
  throw std::runtime_error("the recorded mode '" + s + "' is unknown");
}

}  // namespace

ConfigMetadata planner_config_metadata(const core::PlannerConfig& used) {
  ConfigMetadata m;
  m["planner.yaml.path"] = used.source_file;
  m["planner.yaml"] = used.source_file.empty() ? std::string() : read_text(used.source_file);
  for (const auto& [key, member] : kRules) {
    const std::string& path = used.fuzzy.*member;
    m[std::string("rules.") + key + ".path"] = path;
    m[std::string("rules.") + key] = read_text(path);
  }
  m["kind"] = std::string(core::to_string(used.kind));
  m["mode"] = std::string(core::to_string(used.mode));
  for (const auto& [key, member] : kLimits) {
    m[key] = hex(used.limits.*member);
  }
  m["limits.drive"] =
      used.limits.drive == core::DriveType::kAckermann ? "ackermann" : "differential";
  return m;
}

core::PlannerConfig rebuild_planner_config(const ConfigMetadata& recorded,
                                           const RebuildOptions& opts) {
  core::PlannerConfig pc;
  if (!opts.planner_config.empty()) {
    pc = core::load_planner_config(opts.planner_config);
  } else {
    YAML::Node node = YAML::Load(need(recorded, "planner.yaml"));
    if (node.IsNull()) {
      node = YAML::Node(YAML::NodeType::Map);
    }
    // The rule files as recorded, written out and named in the node (the recorded paths may
    // no longer exist).
    for (const auto& [key, member] : kRules) {
      (void)member;
      const fs::path file = fs::path(opts.work_dir) / (std::string(key) + ".fll");
      write_text(file, need(recorded, std::string("rules.") + key));
      const std::string k(key);
      node["fuzzy"][k.substr(k.find('.') + 1)] = fs::absolute(file).string();
    }
    pc = core::parse_planner_config(node, "recorded " + need(recorded, "planner.yaml.path"),
                                    opts.work_dir);
    pc.kind = parse_kind(need(recorded, "kind"));
    pc.mode = parse_mode(need(recorded, "mode"));
  }
  if (!opts.rules_dir.empty()) {
    for (const auto& [key, member] : kRules) {
      const fs::path name =
          fs::path(need(recorded, std::string("rules.") + key + ".path")).filename();
      const fs::path file = fs::path(opts.rules_dir) / name;
      if (!fs::is_regular_file(file)) {
        throw std::runtime_error(file.string() + ": no such rule file (--rules names the " +
                                 std::string(key) + " file as recorded)");
      }
      pc.fuzzy.*member = file.string();
    }
  }
  for (const auto& [key, member] : kLimits) {
    pc.limits.*member = parse_hex(key, need(recorded, key));
  }
  pc.limits.drive = need(recorded, "limits.drive") == "ackermann" ? core::DriveType::kAckermann
                                                                  : core::DriveType::kDifferential;
  return pc;
}

}  // namespace fuzzynav::record
