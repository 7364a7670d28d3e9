// fuzzynav-replay FILE.mcap [--planner-config FILE] [--rules DIR] [--svg OUT] [--report OUT.md]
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

#include "core/planner/planner_factory.hpp"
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

// A private folder for the recorded rule texts, removed at exit.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "fuzzynav-replay-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary folder in " +
                               fs::temp_directory_path().string());
    }
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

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
  std::string file, planner_config, rules_dir, svg, report;
  app.add_option("FILE", file, "MCAP file of fuzzynav-sim run --record")->required();
  app.add_option(
      "--planner-config", planner_config,
      "replay with this planner.yaml (its kind, mode, rules) instead of the recorded one");
  app.add_option("--rules", rules_dir,
                 "replay with the rule files of this folder (named as the recorded ones)");
  app.add_option("--svg", svg, "draw both command traces over time and the robot's path");
  app.add_option("--report", report, "write a Markdown summary");
  CLI11_PARSE(app, argc, argv);

  record::RecordedCycles rec;
  try {
    rec = record::read_planner_cycles(file);
  } catch (const std::exception& e) {  // McapReadError, CdrError, bad_alloc of a huge claim
    std::cerr << file << ": " << e.what() << '\n';
    return kExitFile;
  }
  if (rec.cycles.empty()) {
    std::cerr << file << ": no " << record::kPlannerCycleType << " message"
              << (rec.complete ? "" : " (the file ends early)") << '\n';
    return kExitFile;
  }
  const bool recorded_config = planner_config.empty() && rules_dir.empty();
  if (rec.config.empty() && planner_config.empty()) {
    std::cerr << file << ": no recorded planner configuration (Metadata "
              << record::kConfigMetadataName << "); give --planner-config\n";
    return kExitFile;
  }

  std::unique_ptr<core::Planner> planner;
  std::string config_label = "the recorded configuration";
  try {
    const TempDir work;
    record::RebuildOptions opts;
    opts.planner_config = planner_config;
    opts.rules_dir = rules_dir;
    opts.work_dir = work.path();
    planner = core::make_planner(record::rebuild_planner_config(rec.config, opts));
    if (!recorded_config) {
      config_label = (planner_config.empty() ? "the recorded planner.yaml" : planner_config) +
                     (rules_dir.empty() ? std::string() : " with the rules of " + rules_dir);
    }
  } catch (const std::exception& e) {
    std::cerr << "fuzzynav-replay: configuration: " << e.what() << '\n';
    return kExitConfig;
  }

  const replay::ReplayResult r = replay::replay(rec.cycles, *planner);
  const std::string holds = rec.complete ? std::string()
                                         : " (the file ends early: " + std::to_string(rec.chunks) +
                                               " complete chunk(s), no summary)";
  if (!report.empty() && !write_output(report, [&](std::ostream& o) {
        replay::write_markdown(o, file, config_label, r);
      })) {
    return kExitOutput;
  }
  if (!svg.empty() && !write_output(svg, [&](std::ostream& o) { replay::write_svg(o, file, r); })) {
    return kExitOutput;
  }
  if (recorded_config) {
    if (r.first_divergence) {
      std::cout << file << ": DIVERGED, " << r.differing << " of " << r.cycles.size()
                << " cycles differ; first at "
                << replay::describe_divergence(r.cycles[*r.first_divergence]) << '\n';
      return kExitDiverged;
    }
    std::cout << file << ": " << r.cycles.size() << " cycles of " << r.robots
              << " robot(s) replayed with the recorded configuration, every command "
                 "bit-identical"
              << holds << '\n';
    return 0;
  }
  std::printf(
      "%s: %zu cycles replayed with %s: %zu differ, max |delta linear| %.6g m/s, "
      "max |delta angular| %.6g rad/s%s\n",
      file.c_str(), r.cycles.size(), config_label.c_str(), r.differing, r.max_abs_delta_linear,
      r.max_abs_delta_angular, holds.c_str());
  return 0;
}
