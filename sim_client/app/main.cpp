// fuzzynav-sim: run one episode, or bench many, against the planners of core/.
//   fuzzynav-sim run --world FILE [--planner fuzzy|apf|vfh] [--mode paper|escape|navigator]
//                    [--sensor ring16|lidarN] [--link inproc|dds] [--seed N] [--json OUT] [--svg
//                    OUT] [--record OUT.mcap]
//   fuzzynav-sim bench --worlds DIR|FILE... [--planners fuzzy,apf,vfh] [--sensors ...]
//                      [--jobs N] [--out DIR]
//   fuzzynav-sim worlds dynamic --difficulty easy|medium|hard --count N --seed S --out DIR
//                               [--over-barn DIR]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "core/params/config_error.hpp"
#include "core/planner/planner_factory.hpp"
#include "sim_client/app/bench.hpp"
#include "sim_client/app/sim_config.hpp"
#include "sim_client/link/link.hpp"
#include "sim_client/link/recording_link.hpp"
#include "sim_client/report/episode_report.hpp"
#include "sim_client/report/svg.hpp"
#include "sim_client/world/dynamic_worlds.hpp"

namespace fs = std::filesystem;
using namespace fuzzynav;
using namespace fuzzynav::sim;

namespace {

// Exit codes: 0 ran (whatever the outcome), 64 usage, 65 bad input data, 78 bad configuration.
constexpr int kExitData = 65;
constexpr int kExitConfig = 78;

struct Common {
  std::string config_path;
  std::string planner_config_path;
};

struct Loaded {
  SimConfig sim;
  core::PlannerConfig planner;
};

Loaded load_configs(const Common& common) {
  Loaded l;
  l.sim = load_sim_config(find_sim_config(common.config_path));
  const std::string planner_path =
      common.planner_config_path.empty() ? l.sim.planner_config_path : common.planner_config_path;
  l.planner = core::load_planner_config(planner_path);
  return l;
}

std::ofstream open_out(const std::string& path) {
  if (const fs::path parent = fs::path(path).parent_path(); !parent.empty()) {
    fs::create_directories(parent);
  }
  std::ofstream out(path);
  if (!out) {
    throw std::runtime_error(path + ": cannot write");
  }
  return out;
}

PathColour parse_colour(const std::string& s) {
  return s == "danger" ? PathColour::kDanger : PathColour::kSpeed;
}

struct RunOptions {
  std::string world;
  std::string planner;
  std::string mode;
  std::string sensor;
  std::string link = "inproc";
  std::string backend;  // empty: the config's dds.backend (fastdds without a config)
  std::string robot_id = "robot1";
  bool no_goal = false;
  std::string daemon_config;
  std::uint64_t seed = 0;
  bool seed_set = false;
  std::string json;
  std::string svg;
  std::string colour = "speed";
  std::string record;  // MCAP file of every planner cycle (inproc only)
};

int run_command(const Common& common, const RunOptions& o) {
  const Loaded cfg = load_configs(common);
  const World world = load_world(o.world);
  const ObstacleMap map(world);
  const std::string planner_name =
      o.planner.empty() ? std::string(core::to_string(cfg.planner.kind)) : o.planner;
  const PlannerChoice choice =
      parse_planner_choice(planner_name + (o.mode.empty() ? "" : "/" + o.mode), cfg.planner.mode);
  const SensorLayout layout =
      sensor_layout(cfg.sim, o.sensor.empty() ? cfg.sim.default_sensor : o.sensor);

  core::PlannerConfig pc = cfg.planner;
  pc.kind = choice.kind;
  pc.mode = choice.mode;
  if (world.robot_radius_m) {
    pc.limits.radius_m = *world.robot_radius_m;
  }

  std::unique_ptr<core::Planner> planner;
  std::unique_ptr<PlannerLink> link;
  if (o.link == "inproc") {
    planner = core::make_planner(pc);
    link = o.record.empty() ? make_inproc_link(*planner)
                            : make_recording_inproc_link(*planner, pc, o.record, o.robot_id);
  } else {
    if (!o.record.empty()) {
      throw std::invalid_argument("--record needs --link inproc (the daemon records DDS runs)");
    }
    DdsLinkOptions d;
    d.backend = o.backend;
    d.robot_id = o.robot_id;
    d.publish_goal = !o.no_goal;
    d.config_path = o.daemon_config;
    d.sonar_ring = layout.name.rfind("lidar", 0) != 0;
    link = make_dds_link(d);
  }
  EpisodeSpec spec;
  spec.world = &world;
  spec.map = &map;
  spec.sensor = &layout;
  spec.limits = pc.limits;
  spec.config = cfg.sim.episode;
  spec.planner_label = o.link == "inproc" ? choice.label : "daemon";
  spec.seed = o.seed_set ? o.seed : episode_seed(cfg.sim.seed, 0, 0);
  const EpisodeResult r = run_episode(spec, *link);
  std::cout << summary_line(r) << '\n';
  if (!o.json.empty()) {
    auto out = open_out(o.json);
    write_episode_json(out, r, true);
  }
  if (!o.svg.empty()) {
    auto out = open_out(o.svg);
    write_episode_svg(out, world, r, parse_colour(o.colour), pc.limits.max_linear_mps);
  }
  return 0;
}

struct BenchOptions {
  std::vector<std::string> worlds;
  std::string planners;
  std::string sensors;
  int jobs = 2;
  int runs = 1;
  std::uint64_t seed = 0;
  bool seed_set = false;
  std::string out = "fuzzynav-sim-bench";
  bool svg = true;
  std::string colour = "speed";
};

int bench_command(const Common& common, const BenchOptions& o) {
  const Loaded cfg = load_configs(common);
  BenchPlan plan;
  plan.worlds = load_worlds(o.worlds);
  // A bare "fuzzy" in the list means all of its modes: the paper's method, the escape and the
  // navigator.
  for (const std::string& label :
       o.planners.empty() ? cfg.sim.bench_planners : split_list(o.planners)) {
    if (label == "fuzzy") {
      plan.planners.push_back(parse_planner_choice("fuzzy/paper"));
      plan.planners.push_back(parse_planner_choice("fuzzy/escape"));
      plan.planners.push_back(parse_planner_choice("fuzzy/navigator"));
    } else {
      plan.planners.push_back(parse_planner_choice(label));
    }
  }
  for (const std::string& s : o.sensors.empty() ? cfg.sim.bench_sensors : split_list(o.sensors)) {
    plan.sensors.push_back(sensor_layout(cfg.sim, s));
  }
  plan.planner_base = cfg.planner;
  plan.episode = cfg.sim.episode;
  plan.seed = o.seed_set ? o.seed : cfg.sim.seed;
  plan.runs = o.runs;
  plan.jobs = o.jobs;

  const fs::path out_dir(o.out);
  fs::create_directories(out_dir);
  if (o.svg) {
    fs::create_directories(out_dir / "svg");
  }
  const PathColour colour = parse_colour(o.colour);
  const double v_max = cfg.planner.limits.max_linear_mps;
  EpisodeSink sink;
  if (o.svg) {
    sink = [&](const World& world, const EpisodeResult& r) {
      std::string label = r.planner;
      std::replace(label.begin(), label.end(), '/', '-');
      std::ofstream svg(
          out_dir / "svg" /
          (r.world + "_" + label + "_" + r.sensor + "_" + std::to_string(r.seed) + ".svg"));
      write_episode_svg(svg, world, r, colour, v_max);
    };
  }
  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto progress = [tty](std::size_t done, std::size_t total) {
    if (!tty) {
      return;
    }
    std::fprintf(
        stderr, "\r%zu/%zu episodes (%.0f %%)", done, total,
        total == 0 ? 100.0 : 100.0 * static_cast<double>(done) / static_cast<double>(total));
    if (done == total) {
      std::fputc('\n', stderr);
    }
  };
  const BenchResult result = run_bench(plan, sink, progress);

  const auto summaries = summarize(result.episodes);
  std::cout << markdown_table(summaries);
  {
    std::ofstream csv(out_dir / "episodes.csv");
    write_csv_header(csv);
    for (const EpisodeResult& r : result.episodes) {
      write_csv_row(csv, r);
    }
  }
  {
    std::ofstream json(out_dir / "summary.json");
    write_summary_json(json, summaries, result.episodes);
  }
  {
    std::ofstream svg(out_dir / "overview.svg");
    write_overview_svg(svg, summaries);
  }
  std::printf(
      "\n%zu episodes (%zu worlds x %zu planners x %zu sensors x %d runs) on %d jobs: "
      "%.1f s simulated in %.2f s wall = %.0f simulated s per wall-clock s\n"
      "wrote %s/episodes.csv, summary.json, overview.svg%s\n",
      result.episodes.size(), plan.worlds.size(), plan.planners.size(), plan.sensors.size(),
      plan.runs, plan.jobs, result.sim_time_s, result.wall_time_s,
      result.wall_time_s > 0.0 ? result.sim_time_s / result.wall_time_s : 0.0,
      out_dir.string().c_str(), o.svg ? ", svg/" : "");
  return 0;
}

struct WorldsOptions {
  std::string difficulty = "easy";
  std::size_t count = 20;
  std::uint64_t seed = 1;
  std::string out;
  std::string over_barn;
};

// Writes the generated worlds: DIFFICULTY_NNN.txt, or DIFFICULTY_STEM.txt over the first
// `count` *.txt files (in name order) of the --over-barn folder.
int worlds_dynamic_command(const WorldsOptions& o) {
  GeneratorRun run;
  run.difficulty = *parse_difficulty(o.difficulty);
  run.seed = o.seed;
  run.command = "fuzzynav-sim worlds dynamic --difficulty " + o.difficulty + " --count " +
                std::to_string(o.count) + " --seed " + std::to_string(o.seed) +
                (o.over_barn.empty() ? std::string() : " --over-barn " + o.over_barn) + " --out " +
                o.out;
  fs::create_directories(o.out);
  const auto write = [&](const std::string& name, const std::string& text) {
    auto out = open_out((fs::path(o.out) / name).string());
    out << text;
  };
  std::size_t written = 0;
  if (o.over_barn.empty()) {
    for (std::size_t i = 0; i < o.count; ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "%s_%03zu.txt", o.difficulty.c_str(), i);
      write(name, make_dynamic_world(run, i));
      ++written;
    }
  } else {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(o.over_barn)) {
      if (entry.is_regular_file() && entry.path().extension() == ".txt") {
        files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
      throw WorldError(o.over_barn + ":0: no *.txt world files in this folder");
    }
    for (std::size_t i = 0; i < files.size() && i < o.count; ++i) {
      std::ifstream in(files[i], std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      write(o.difficulty + "_" + files[i].stem().string() + ".txt",
            make_dynamic_over(run, i, text.str(), files[i].string()));
      ++written;
    }
  }
  std::printf("wrote %zu %s worlds to %s\n", written, o.difficulty.c_str(), o.out.c_str());
  return 0;
}

// The mounts of a sensor layout as the dds.ros2.frames list of a fuzzynavd.yaml in the ROS 2
// profile: sonar_<i> per sonar of a ring (sent as Range), base_scan for a lidar (LaserScan).
int ros2_frames_command(const Common& common, const std::string& sensor) {
  const Loaded cfg = load_configs(common);
  const SensorLayout layout =
      sensor_layout(cfg.sim, sensor.empty() ? cfg.sim.default_sensor : sensor);
  std::printf(
      "# fuzzynav-sim ros2-frames --sensor %s: the simulated robot's sensor mounts in\n"
      "# base_link (REP-103), for dds.ros2.frames of fuzzynavd.yaml\n"
      "frames:\n",
      layout.name.c_str());
  if (layout.name.rfind("lidar", 0) == 0) {
    const SensorSpec& s = layout.sensors.front();
    std::printf("  - {frame: base_scan, x_m: %.9g, y_m: %.9g, yaw_rad: 0}\n", s.mount_x_m,
                s.mount_y_m);
    return 0;
  }
  for (std::size_t i = 0; i < layout.sensors.size(); ++i) {
    const SensorSpec& s = layout.sensors[i];
    std::printf("  - {frame: sonar_%zu, x_m: %.9g, y_m: %.9g, yaw_rad: %.9g}\n", i, s.mount_x_m,
                s.mount_y_m, s.bearing_rad);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fuzzynav-sim: simulated robot, BARN worlds and planner benchmarks"};
  app.require_subcommand(1);
  Common common;
  app.add_option("--config", common.config_path,
                 "sim.yaml (default: /etc/fuzzynav/sim.yaml, else the source tree's config/)");
  app.add_option("--planner-config", common.planner_config_path,
                 "planner.yaml (default: sim.yaml's planner_config)");

  RunOptions ro;
  CLI::App* run = app.add_subcommand("run", "one episode; prints a one-line summary");
  run->add_option("--world", ro.world, "world file")->required();
  run->add_option("--planner", ro.planner, "fuzzy | apf | vfh (default: planner.yaml's kind)")
      ->check(CLI::IsMember({"fuzzy", "apf", "vfh"}));
  run->add_option("--mode", ro.mode,
                  "paper | escape | navigator (default: planner.yaml's mode for fuzzy, "
                  "paper for apf and vfh)")
      ->check(CLI::IsMember({"paper", "escape", "navigator"}));
  run->add_option("--sensor", ro.sensor, "ring16 | lidarN (default: sim.yaml's sensor)");
  run->add_option("--link", ro.link, "inproc | dds")->check(CLI::IsMember({"inproc", "dds"}));
  run->add_option("--backend", ro.backend,
                  "DDS backend: fastdds | cyclonedds (default: the config's dds.backend)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  run->add_option("--robot-id", ro.robot_id, "robot id on DDS");
  run->add_flag("--no-goal", ro.no_goal, "DDS: do not publish the goal (fuzzynav-ctl goal does)");
  run->add_option("--daemon-config,--dds-config", ro.daemon_config,
                  "DDS: a fuzzynavd.yaml whose dds section gives the domain, topics, QoS and "
                  "this robot's dds.security identity (default: $FUZZYNAV_DAEMON_CONFIG, else "
                  "the installed or source-tree config)");
  run->add_option("--seed", ro.seed, "sensor noise seed")->each([&](const std::string&) {
    ro.seed_set = true;
  });
  run->add_option("--json", ro.json, "write the episode (with its path) as JSON");
  run->add_option("--svg", ro.svg, "draw the episode as SVG");
  run->add_option(
      "--record", ro.record,
      "record every planner cycle to this MCAP file (inproc; fuzzynav-replay reads it)");
  run->add_option("--svg-colour", ro.colour, "path colour: speed | danger")
      ->check(CLI::IsMember({"speed", "danger"}));

  BenchOptions bo;
  CLI::App* bench =
      app.add_subcommand("bench", "many episodes in parallel; Markdown table, CSV, JSON");
  bench->add_option("--worlds", bo.worlds, "world folders (every *.txt) or files")->required();
  bench->add_option("--planners", bo.planners,
                    "comma list of fuzzy[/paper|/escape|/navigator], apf, vfh; bare fuzzy = "
                    "paper, escape and navigator "
                    "(default: sim.yaml's bench.planners)");
  bench->add_option("--sensors", bo.sensors, "comma list of ring16, lidarN (default: sim.yaml)");
  bench->add_option("--jobs", bo.jobs, "parallel episodes")->check(CLI::Range(1, 256));
  bench->add_option("--runs", bo.runs, "episodes per world and configuration (seeds differ)")
      ->check(CLI::Range(1, 1000));
  bench->add_option("--seed", bo.seed, "base seed")->each([&](const std::string&) {
    bo.seed_set = true;
  });
  bench->add_option("--out", bo.out, "output folder");
  bench->add_flag("!--no-svg", bo.svg, "skip the per-episode SVGs");
  bench->add_option("--svg-colour", bo.colour, "path colour: speed | danger")
      ->check(CLI::IsMember({"speed", "danger"}));

  std::string frames_sensor;
  CLI::App* frames = app.add_subcommand(
      "ros2-frames",
      "print the sensor mounts as dds.ros2.frames for a fuzzynavd in the ROS 2 profile");
  frames->add_option("--sensor", frames_sensor, "ring16 | lidarN (default: sim.yaml's sensor)");

  WorldsOptions wo;
  CLI::App* worlds = app.add_subcommand("worlds", "generate world files");
  worlds->require_subcommand(1);
  CLI::App* dynamic = worlds->add_subcommand(
      "dynamic",
      "DynaBARN-like moving-obstacle worlds. Each world: start (0, 0) and goal (20, 0), 20 m "
      "apart, timeout 100 s, and 2 to 5 moving cylinders of radius 0.5 m; each cylinder runs "
      "round a closed Catmull-Rom curve through 4-6 points on a jittered ellipse (3.5-6 m to "
      "each side of the course, 0.6-2.5 m along it, tilted up to 34 degrees), crossing the "
      "start-goal line twice, at one constant speed drawn uniformly from the difficulty's "
      "band: easy 0.2-0.5, medium 0.5-1.0, hard 1.0-1.5 m/s; random phase. No curve comes "
      "within 1.5 m of the start or the goal (at any time). Same options and seed, same "
      "files.");
  dynamic->add_option("--difficulty", wo.difficulty, "easy | medium | hard (speed band)")
      ->check(CLI::IsMember({"easy", "medium", "hard"}));
  dynamic->add_option("--count", wo.count, "worlds to write (with --over-barn: the first N)")
      ->check(CLI::Range(1, 100000));
  dynamic->add_option("--seed", wo.seed, "seed of the run (each world derives its own)");
  dynamic->add_option("--out", wo.out, "output folder")->required();
  dynamic->add_option("--over-barn", wo.over_barn,
                      "layer movers over the static worlds of this folder (BARN: keeps their "
                      "obstacles, start and goal; curves 2.5-4 m to each side of the "
                      "start-goal corridor; no mover starts inside an obstacle)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (run->parsed()) {
      return run_command(common, ro);
    }
    if (frames->parsed()) {
      return ros2_frames_command(common, frames_sensor);
    }
    if (dynamic->parsed()) {
      return worlds_dynamic_command(wo);
    }
    return bench_command(common, bo);
  } catch (const core::params::ConfigError& e) {
    std::cerr << "fuzzynav-sim: " << e.what() << '\n';
    return kExitConfig;
  } catch (const WorldError& e) {
    std::cerr << "fuzzynav-sim: " << e.what() << '\n';
    return kExitData;
  } catch (const std::exception& e) {
    std::cerr << "fuzzynav-sim: " << e.what() << '\n';
    return 1;
  }
}
