#include "sim_client/app/sim_config.hpp"

#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "core/params/yaml_loader.hpp"

namespace fuzzynav::sim {
namespace {

using core::params::ParamValues;

struct RangeDefaults {
  double min_range_m;
  double max_range_m;
  SensorNoise noise;
};

// Range and noise keys shared by the sonar ring and the beams, under `prefix`.
void add_range_keys(core::params::Schema& s, const std::string& prefix, const RangeDefaults& d) {
  using core::params::real;
  s.add(real(prefix + ".min_range_m", "m", 0.0, 10.0, d.min_range_m, "below: blind"));
  s.add(real(prefix + ".max_range_m", "m", 0.1, 100.0, d.max_range_m, "at or above: no echo"));
  s.add(real(prefix + ".noise.range_stddev_m", "m", 0.0, 1.0, d.noise.range_stddev_m,
             "constant range noise"));
  s.add(real(prefix + ".noise.range_stddev_fraction", "", 0.0, 1.0, d.noise.range_stddev_fraction,
             "range noise proportional to the range"));
  s.add(real(prefix + ".noise.dropout_probability", "", 0.0, 1.0, d.noise.dropout_probability,
             "probability that a reading has no echo (flagged invalid)"));
}

void read_range_keys(const ParamValues& v, const std::string& prefix, SensorLayout& layout) {
  layout.min_range_m = v.real(prefix + ".min_range_m");
  layout.max_range_m = v.real(prefix + ".max_range_m");
  layout.noise = {v.real(prefix + ".noise.range_stddev_m"),
                  v.real(prefix + ".noise.range_stddev_fraction"),
                  v.real(prefix + ".noise.dropout_probability")};
  if (layout.min_range_m >= layout.max_range_m) {
    v.fail(prefix + ".min_range_m", "must be below " + prefix + ".max_range_m");
  }
}

core::params::Schema build_schema() {
  using namespace core::params;
  constexpr double kPi = std::numbers::pi;
  const EpisodeConfig e;
  Schema s;
  s.add(path("planner_config", "planner.yaml", "planner configuration (and robot limits)"));
  s.add(real("episode.control_period_s", "s", 0.005, 1.0, e.control_period_s,
             "sensing and planner period"));
  s.add(real("episode.physics_step_s", "s", 0.0005, 0.1, e.physics_step_s,
             "kinematics step; collision is checked after every step"));
  s.add(real("episode.trap_progress_m", "m", 0.01, 10.0, e.trap_progress_m,
             "progress = the best goal distance so far drops by this"));
  s.add(real("episode.trap_window_s", "s", 0.5, 600.0, e.trap_window_s,
             "no progress for this long counts one trap event"));
  s.add(real("episode.stuck_time_s", "s", 1.0, 3600.0, e.stuck_time_s,
             "no progress for this long ends the episode as stuck"));
  s.add(real("episode.clock_start_distance_m", "m", 0.0, 5.0, e.clock_start_distance_m,
             "BARN: the clock starts once the robot has moved this far"));
  s.add(section("sonar.sonars",
                "list of [bearing_rad, mount_x_m, mount_y_m], robot frame (default: Pioneer "
                "3-DX ring)"));
  s.add(real("sonar.cone_width_rad", "rad", 0.0, kPi - 1e-3, 0.4363, "full opening of a cone"));
  add_range_keys(s, "sonar", {0.1, 5.0, {0.02, 0.01, 0.01}});
  s.add(real("beams.fov_rad", "rad", 0.01, 6.2832, 2.0 * kPi, "field of view of lidar<N>"));
  add_range_keys(s, "beams", {0.05, 5.0, {0.01, 0.0, 0.0}});
  s.add(text("sensor", "ring16", "sensor layout of `run`: ring<N> or lidar<N>"));
  s.add(text("bench.sensors", "ring16,lidar72", "sensor layouts of `bench`"));
  s.add(text("bench.planners", "fuzzy/navigator,fuzzy/paper,fuzzy/escape,apf,vfh",
             "planner configurations of `bench`"));
  s.add(integer("seed", "", 0, 1'000'000'000, 1, "base seed of the sensor noise"));
  return s;
}

// Pioneer 3-DX sonar ring (ARIA p3dx.p, mm -> m): 8 front at +-10, 30, 50, 90 deg and 8 rear.
std::vector<SensorSpec> pioneer_ring() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double table[16][3] = {
      {0.069, 0.136, 90},    {0.114, 0.119, 50},     {0.148, 0.078, 30},     {0.166, 0.027, 10},
      {0.166, -0.027, -10},  {0.148, -0.078, -30},   {0.114, -0.119, -50},   {0.069, -0.136, -90},
      {-0.157, -0.136, -90}, {-0.203, -0.119, -130}, {-0.237, -0.078, -150}, {-0.255, -0.027, -170},
      {-0.255, 0.027, 170},  {-0.237, 0.078, 150},   {-0.203, 0.119, 130},   {-0.157, 0.136, 90}};
  std::vector<SensorSpec> out;
  for (const auto& row : table) {
    out.push_back({row[2] * kDeg, row[0], row[1]});
  }
  return out;
}

std::vector<SensorSpec> parse_sonars(const ParamValues& v) {
  const YAML::Node node = v.section("sonar.sonars");
  if (!node || node.IsNull()) {
    return pioneer_ring();
  }
  if (!node.IsSequence() || node.size() == 0) {
    v.fail("sonar.sonars", "must be a non-empty list of [bearing_rad, mount_x_m, mount_y_m]");
  }
  std::vector<SensorSpec> out;
  for (const YAML::Node& item : node) {
    const auto bad = [&](const std::string& why) {
      throw core::params::ConfigError(v.file(), core::params::line_of(item), "sonar.sonars", why);
    };
    if (!item.IsSequence() || item.size() != 3) {
      bad("each sonar is [bearing_rad, mount_x_m, mount_y_m]");
    }
    SensorSpec s;
    try {
      s = {item[0].as<double>(), item[1].as<double>(), item[2].as<double>()};
    } catch (const YAML::Exception&) {
      bad("sonar entries must be numbers");
    }
    if (!std::isfinite(s.bearing_rad) || !std::isfinite(s.mount_x_m) ||
        !std::isfinite(s.mount_y_m) || std::abs(s.bearing_rad) > std::numbers::pi + 1e-9) {
      bad("bearing must be in [-pi, pi] and mounts finite");
    }
    out.push_back(s);
  }
  if (out.size() > core::kMaxReadings) {
    v.fail("sonar.sonars", "more than 256 sonars");
  }
  return out;
}

}  // namespace

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  for (const char c : text + ",") {
    if (c == ',') {
      if (!item.empty()) {
        out.push_back(item);
      }
      item.clear();
    } else if (c != ' ') {
      item += c;
    }
  }
  return out;
}

SimConfig load_sim_config(const std::string& path) {
  static const core::params::Schema schema = build_schema();
  const ParamValues v = core::params::load_params_file(schema, path);
  SimConfig c;
  c.source_file = path;
  c.planner_config_path = v.text("planner_config");
  EpisodeConfig& e = c.episode;
  e.control_period_s = v.real("episode.control_period_s");
  e.physics_step_s = v.real("episode.physics_step_s");
  e.trap_progress_m = v.real("episode.trap_progress_m");
  e.trap_window_s = v.real("episode.trap_window_s");
  e.stuck_time_s = v.real("episode.stuck_time_s");
  e.clock_start_distance_m = v.real("episode.clock_start_distance_m");
  if (e.physics_step_s > e.control_period_s) {
    v.fail("episode.physics_step_s", "must not exceed episode.control_period_s");
  }
  if (e.trap_window_s > e.stuck_time_s) {
    v.fail("episode.trap_window_s", "must not exceed episode.stuck_time_s");
  }

  SensorLayout& sonar = c.sonar_ring;
  sonar.sensors = parse_sonars(v);
  sonar.name = "ring" + std::to_string(sonar.sensors.size());
  sonar.cone_width_rad = v.real("sonar.cone_width_rad");
  read_range_keys(v, "sonar", sonar);
  c.beam_fov_rad = v.real("beams.fov_rad");
  read_range_keys(v, "beams", c.beam_ring);
  c.default_sensor = v.text("sensor");
  c.bench_sensors = split_list(v.text("bench.sensors"));
  c.bench_planners = split_list(v.text("bench.planners"));
  c.seed = static_cast<std::uint64_t>(v.integer("seed"));
  // Names are checked now, so a typo fails at load time with its line.
  const auto check = [&](const char* key, auto&& fn) {
    try {
      fn();
    } catch (const std::invalid_argument& err) {
      v.fail(key, err.what());
    }
  };
  check("sensor", [&] { (void)sensor_layout(c, c.default_sensor); });
  check("bench.sensors", [&] {
    for (const auto& s : c.bench_sensors) {
      (void)sensor_layout(c, s);
    }
  });
  check("bench.planners", [&] {
    for (const auto& p : c.bench_planners) {
      (void)parse_planner_choice(p);
    }
  });
  return c;
}

std::string find_sim_config(const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    return explicit_path;
  }
  for (const std::string& candidate : {std::string("/etc/fuzzynav/sim.yaml"),
                                       std::string(FUZZYNAV_SOURCE_DIR) + "/config/sim.yaml"}) {
    if (std::filesystem::exists(candidate)) {
      return candidate;
    }
  }
  throw std::runtime_error(
      "no sim.yaml found (tried /etc/fuzzynav/sim.yaml and " FUZZYNAV_SOURCE_DIR
      "/config/sim.yaml); pass --config FILE");
}

SensorLayout sensor_layout(const SimConfig& config, const std::string& name) {
  if (name == config.sonar_ring.name) {
    return config.sonar_ring;
  }
  if (name.rfind("lidar", 0) == 0 && name.size() > 5 &&
      name.find_first_not_of("0123456789", 5) == std::string::npos && name.size() <= 8) {
    const std::size_t n = std::stoul(name.substr(5));
    if (n >= 1 && n <= core::kMaxReadings) {
      SensorLayout l = make_beam_ring(name, n, config.beam_fov_rad);
      l.min_range_m = config.beam_ring.min_range_m;
      l.max_range_m = config.beam_ring.max_range_m;
      l.noise = config.beam_ring.noise;
      return l;
    }
  }
  throw std::invalid_argument("unknown sensor '" + name + "': use " + config.sonar_ring.name +
                              " (the configured sonar ring) or lidar<N> with 1 <= N <= 256");
}

PlannerChoice parse_planner_choice(const std::string& label, core::TrapMode fuzzy_default) {
  PlannerChoice c;
  const std::size_t slash = label.find('/');
  const std::string kind = label.substr(0, slash);
  const std::string mode = slash == std::string::npos ? "" : label.substr(slash + 1);
  if (kind == "fuzzy") {
    c.kind = core::PlannerKind::kFuzzy;
  } else if (kind == "apf") {
    c.kind = core::PlannerKind::kApf;
  } else if (kind == "vfh") {
    c.kind = core::PlannerKind::kVfh;
  } else {
    throw std::invalid_argument("unknown planner '" + label +
                                "': use fuzzy, apf or vfh, "
                                "optionally with /paper, /escape or /navigator");
  }
  if (mode.empty()) {
    c.mode = c.kind == core::PlannerKind::kFuzzy ? fuzzy_default : core::TrapMode::kPaper;
  } else if (mode == "paper") {
    c.mode = core::TrapMode::kPaper;
  } else if (mode == "escape") {
    c.mode = core::TrapMode::kEscape;
  } else if (mode == "navigator") {
    c.mode = core::TrapMode::kNavigator;
  } else {
    throw std::invalid_argument("unknown mode in '" + label + "': use paper, escape or navigator");
  }
  // The label names the mode whenever it is not the published method of a baseline.
  c.label = kind;
  if (c.kind == core::PlannerKind::kFuzzy || c.mode != core::TrapMode::kPaper) {
    c.label.append("/").append(core::to_string(c.mode));
  }
  return c;
}

}  // namespace fuzzynav::sim
