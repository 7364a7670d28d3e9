// fuzzynav-replay FILE.mcap... [--planner-config FILE] [--rules DIR] [--svg OUT] [--report OUT.md]
// (issue 20): steps core's planner through a recording of fuzzynav-sim --record (fuzzynav_msgs/
// msg/PlannerCycle messages) with the recorded now_ns values.
//  - With the recorded configuration: exit 0 and a one-line summary when every command (and
//    status) is bit-identical; otherwise the first divergence (cycle, stamp, recorded and
//    replayed values) and exit 1.
//  - With --planner-config and/or --rules: how the commands differ (differing cycles, max
//    |delta linear|, max |delta angular|), exit 0.
// Exit 2: the file is malformed or truncated inside a record ("FILE: what"); a file cut at a
// record boundary (a killed writer) replays what it holds. Exit 3: the configuration cannot be
// rebuilt or loaded. Exit 4: --svg or --report cannot be written.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/planner/planner_factory.hpp"
#include "core/util/temp_folder.hpp"
#include "server/record/cdr_reader.hpp"
#include "server/record/mcap_reader.hpp"
#include "server/record/planner_cycle.hpp"
#include "server/record/recorded_config.hpp"
#include "sim_client/replay/replay.hpp"

namespace fs = std::filesystem;
using namespace fuzzynav;

namespace {

constexpr int kExitDiverged = 1;
constexpr int kExitFile = 2;
constexpr int kExitConfig = 3;
constexpr int kExitOutput = 4;

template <typename Write>
bool write_output(const std::string& path, Write&& write) {
  std::ofstream out(path);
  if (out) {
    write(out);
  }
  if (!out) {
    std::cerr << path << ": cannot write\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fuzzynav-replay: step the planner through a recording and compare its commands"};
  std::vector<std::string> files;
  std::string planner_config, rules_dir, svg, report;
  app.add_option("FILE", files,
                 "MCAP files of fuzzynav-sim run --record or fuzzynavd's record: section; the "
                 "files of one rotation in order continue every robot's planner state")
      ->required();
  app.add_option(
      "--planner-config", planner_config,
      "replay with this planner.yaml (its kind, mode, rules) instead of the recorded one");
  app.add_option("--rules", rules_dir,
                 "replay with the rule files of this folder (named as the recorded ones)");
  app.add_option("--svg", svg, "draw both command traces over time and the robot's path");
  app.add_option("--report", report, "write a Markdown summary");
  CLI11_PARSE(app, argc, argv);

  const bool recorded_config = planner_config.empty() && rules_dir.empty();
  std::vector<record::RecordedCycles> recs(files.size());
  std::vector<std::unique_ptr<core::Planner>> planners;
  std::vector<replay::ReplayPart> parts;
  std::string holds;
  std::string config_label = "the recorded configuration";
  std::size_t cycles = 0;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string& file = files[k];
    record::RecordedCycles& rec = recs[k];
    try {
      rec = record::read_planner_cycles(file);
    } catch (const std::exception& e) {  // McapReadError, CdrError, bad_alloc of a huge claim
      std::cerr << file << ": " << e.what() << '\n';
      return kExitFile;
    }
    cycles += rec.cycles.size();
    if (!rec.complete) {
      holds += " (" + (files.size() == 1 ? std::string("the file") : file) +
               " ends early: " + std::to_string(rec.chunks) + " complete chunk(s), no summary)";
    }
    if (rec.config.empty() && planner_config.empty()) {
      std::cerr << file << ": no recorded planner configuration (Metadata "
                << record::kConfigMetadataName << "); give --planner-config\n";
      return kExitFile;
    }
    // Files of one configuration share a planner; a configuration swap starts a new file.
    if (k == 0 || rec.config != recs[k - 1].config) {
      try {
        const util::TempFolder work("fuzzynav-replay");
        record::RebuildOptions opts;
        opts.planner_config = planner_config;
        opts.rules_dir = rules_dir;
        opts.work_dir = work.path();
        planners.push_back(core::make_planner(record::rebuild_planner_config(rec.config, opts)));
      } catch (const std::exception& e) {
        std::cerr << "fuzzynav-replay: " << file << ": configuration: " << e.what() << '\n';
        return kExitConfig;
      }
    }
    parts.push_back({&rec.cycles, planners.back().get()});
  }
  if (cycles == 0) {
    std::cerr << files.front() << (files.size() > 1 ? " ...: " : ": ") << "no "
              << record::kPlannerCycleType << " message" << holds << '\n';
    return kExitFile;
  }
  if (!recorded_config) {
    config_label = (planner_config.empty() ? "the recorded planner.yaml" : planner_config) +
                   (rules_dir.empty() ? std::string() : " with the rules of " + rules_dir);
  }
  const std::string name =
      files.size() == 1 ? files.front()
                        : files.front() + " (+" + std::to_string(files.size() - 1) + " file(s))";

  const replay::ReplayResult r = replay::replay(parts);
  if (!report.empty() && !write_output(report, [&](std::ostream& o) {
        replay::write_markdown(o, name, config_label, r);
      })) {
    return kExitOutput;
  }
  if (!svg.empty() && !write_output(svg, [&](std::ostream& o) { replay::write_svg(o, name, r); })) {
    return kExitOutput;
  }
  std::string mid_run;
  if (!r.mid_run_robots.empty()) {
    mid_run = "; recorded from mid-run (state at the start unknown, not compared bit for bit):";
    for (const std::string& id : r.mid_run_robots) {
      mid_run += " " + id;
    }
    mid_run += ", " + std::to_string(r.differing_mid_run) + " of their cycles differ";
  }
  const std::string stops =
      r.stops > 0 ? ", " + std::to_string(r.stops) + " safe-stop cycle(s)" : std::string();
  if (recorded_config) {
    if (r.first_divergence) {
      std::cout << name << ": DIVERGED, " << r.differing << " of " << r.cycles.size()
                << " cycles differ; first at "
                << replay::describe_divergence(r.cycles[*r.first_divergence]) << mid_run << '\n';
      return kExitDiverged;
    }
    std::cout << name << ": " << r.cycles.size() << " cycles of " << r.robots
              << " robot(s) replayed with the recorded configuration, every command "
                 "bit-identical"
              << stops << mid_run << holds << '\n';
    return 0;
  }
  std::printf(
      "%s: %zu cycles replayed with %s: %zu differ, max |delta linear| %.6g m/s, "
      "max |delta angular| %.6g rad/s%s%s%s\n",
      name.c_str(), r.cycles.size(), config_label.c_str(), r.differing + r.differing_mid_run,
      r.max_abs_delta_linear, r.max_abs_delta_angular, stops.c_str(), mid_run.c_str(),
      holds.c_str());
  return 0;
}
