// Configuration loading from arbitrary YAML: the planner file (config/planner.yaml, through
// core/params and the planner config loader) and the daemon file (config/fuzzynavd.yaml,
// through server/config, which needs no DDS). Every input is tried as both.
//
// Properties: loading throws nothing but params::ConfigError or fuzzy::LoadError, whose text
// names the file; every value the params loader accepts satisfies its schema (finite, within
// bounds, one of the choices); a configuration that loads builds a planner whose first steps
// on a fixed scene give a finite command within the configured limits.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "core/fuzzy/load_error.hpp"
#include "core/params/config_error.hpp"
#include "core/params/yaml_loader.hpp"
#include "core/planner/planner_factory.hpp"
#include "server/config/daemon_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;
using fuzzynav::core::params::ParamType;
using fuzzynav::fuzz::number;

constexpr std::size_t kMaxText = 16 * 1024;

// The files a config may name by relative path: planner.yaml, rules/ and qos/ beside it.
void stage_config_tree() {
  const fs::path source = fs::path(FUZZYNAV_SOURCE_DIR) / "config";
  const fs::path& dir = fuzzynav::fuzz::scratch_dir();
  fs::copy_file(source / "planner.yaml", dir / "planner.yaml");
  fs::copy(source / "rules", dir / "rules", fs::copy_options::recursive);
  fs::copy(source / "qos", dir / "qos", fs::copy_options::recursive);
}

void check_schema_values(const fuzzynav::core::params::Schema& schema, const std::string& path) {
  fuzzynav::core::params::ParamValues values;
  try {
    values = fuzzynav::core::params::load_params_file(schema, path);
  } catch (const fuzzynav::core::params::ConfigError&) {
    return;  // the typed loaders below check the message
  }
  for (const fuzzynav::core::params::ParamSpec& spec : schema.specs()) {
    switch (spec.type) {
      case ParamType::kReal: {
        const double v = values.real(spec.key);
        FUZZ_CHECK(std::isfinite(v) && v >= spec.min && v <= spec.max,
                   spec.key + " = " + number(v) + " accepted outside [" + number(spec.min) + ", " +
                       number(spec.max) + "]");
        break;
      }
      case ParamType::kInteger: {
        const auto v = static_cast<double>(values.integer(spec.key));
        FUZZ_CHECK(v >= spec.min && v <= spec.max,
                   spec.key + " = " + number(v) + " accepted outside its bounds");
        break;
      }
      case ParamType::kChoice: {
        const std::string& v = values.text(spec.key);
        FUZZ_CHECK(std::find(spec.choices.begin(), spec.choices.end(), v) != spec.choices.end(),
                   spec.key + " = '" + v + "' is not one of its choices");
        break;
      }
      default:
        break;
    }
  }
}

// A corridor with an obstacle ahead and the goal beyond it.
void drive_planner(const fuzzynav::core::PlannerConfig& config) {
  using namespace fuzzynav::core;
  const std::unique_ptr<Planner> planner = make_planner(config);
  std::array<RangeReading, 16> readings{};
  for (std::size_t i = 0; i < readings.size(); ++i) {
    RangeReading& r = readings[i];
    r.bearing_rad = -M_PI + (static_cast<double>(i) + 0.5) * (2.0 * M_PI / readings.size());
    r.range_m = std::abs(r.bearing_rad) < 0.5 ? 0.8 : 3.0;
    r.max_range_m = 5.0;
    r.cone_width_rad = 0.26;
    r.valid = true;
  }
  PlannerInput input;
  input.readings = readings;
  input.goal = Goal{.x_m = 6.0, .y_m = 0.5, .tolerance_m = 0.3, .active = true};
  input.limits = config.limits;
  const std::unique_ptr<PlannerState> state = planner->make_state();
  for (int k = 0; k < 3; ++k) {
    const PlannerOutput out = planner->step(input, *state, std::int64_t{k} * 50'000'000);
    const Command& c = out.command;
    FUZZ_CHECK(
        std::isfinite(c.linear_mps) && std::isfinite(c.angular_radps) && std::isfinite(c.steering),
        "non-finite command from a loaded configuration");
    FUZZ_CHECK(std::abs(c.linear_mps) <= config.limits.max_linear_mps &&
                   std::abs(c.angular_radps) <= config.limits.max_angular_radps,
               "command " + number(c.linear_mps) + " m/s, " + number(c.angular_radps) +
                   " rad/s beyond the configured limits");
    input.linear_mps = c.linear_mps;
    input.angular_radps = c.angular_radps;
  }
}

// "FILE:LINE: key: what" or "FILE: what", FILE being the file at fault: the YAML given or one
// it names (the daemon's planner file, a rule base), by absolute path (it may not exist).
bool names_a_file(std::string_view what) {
  const std::string_view file = what.substr(0, what.find(':'));
  return !file.empty() && file.size() < what.size() && fs::path(file).is_absolute();
}

template <typename Step>
bool expected_errors_only(Step step) {
  try {
    step();
    return true;
  } catch (const fuzzynav::core::params::ConfigError& e) {
    FUZZ_CHECK(names_a_file(e.what()), std::string("ConfigError names no file: ") + e.what());
  } catch (const fuzzynav::core::fuzzy::LoadError& e) {
    FUZZ_CHECK(names_a_file(e.what()), std::string("LoadError names no file: ") + e.what());
  } catch (const std::exception& e) {
    fuzzynav::fuzz::fail(
        __FILE__, __LINE__,
        std::string("threw something else than ConfigError or LoadError: ") + e.what());
  } catch (...) {
    fuzzynav::fuzz::fail(__FILE__, __LINE__, "threw a non-std exception");
  }
  return false;
}

template <typename Load>
void load_and_drive(Load load) {
  fuzzynav::core::PlannerConfig config;
  if (expected_errors_only([&] { config = load(); })) {
    expected_errors_only([&] { drive_planner(config); });
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  stage_config_tree();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxText) return -1;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string path = fuzzynav::fuzz::write_scratch("fuzz.yaml", text);

  check_schema_values(fuzzynav::core::planner_schema(), path);
  load_and_drive([&] { return fuzzynav::core::load_planner_config(path); });

  check_schema_values(fuzzynav::server::config::daemon_schema(), path);
  load_and_drive([&] { return fuzzynav::server::config::load_daemon_config(path).planner; });
  return 0;
}
