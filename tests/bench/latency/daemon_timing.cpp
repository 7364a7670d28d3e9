#include "tests/bench/latency/daemon_timing.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fuzzynav::bench {

namespace {

// JSON is YAML's flow syntax: yaml-cpp (already a dependency of the config loader) reads it.
Distribution histogram_from(const YAML::Node& h, const std::string& path, const char* name) {
  if (!h.IsMap() || !h["buckets"].IsSequence()) {
    throw std::runtime_error(path + ": not a fuzzynavd timing report (no " + name + ".buckets)");
  }
  const auto max_ns = h["max_ns"].as<std::int64_t>();
  Distribution d;
  for (const YAML::Node& b : h["buckets"]) {
    d.add(std::min(b[0].as<std::int64_t>(), max_ns), b[1].as<std::uint64_t>());
  }
  if (d.count() != h["count"].as<std::uint64_t>()) {
    throw std::runtime_error(path + ": " + name + ": bucket counts do not add up to count");
  }
  return d;
}

}  // namespace

std::optional<DaemonTiming> read_timing_report(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    return std::nullopt;
  }
  try {
    const YAML::Node root = YAML::LoadFile(path);
    DaemonTiming t;
    t.cycles = root["cycles"].as<std::uint64_t>();
    t.event_cycles = root["event_cycles"].as<std::uint64_t>();
    t.overruns = root["overruns"].as<std::uint64_t>();
    t.skipped_slots = root["skipped_slots"].as<std::uint64_t>();
    t.lateness = histogram_from(root["lateness"], path, "lateness");
    t.compute = histogram_from(root["compute"], path, "compute");
    t.reaction = histogram_from(root["reaction"], path, "reaction");
    if (const YAML::Node w = root["window"]; w && !w["open"].as<bool>()) {
      DaemonTiming::Window win;
      win.cycles = w["cycles"].as<std::uint64_t>();
      win.overruns = w["overruns"].as<std::uint64_t>();
      win.lateness = histogram_from(w["lateness"], path, "window.lateness");
      win.compute = histogram_from(w["compute"], path, "window.compute");
      t.window = std::move(win);
    }
    return t;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not a fuzzynavd timing report: " + e.what());
  }
}

std::map<std::string, double> thread_cpu_s(pid_t pid) {
  std::map<std::string, double> out;
  const std::string task_dir = "/proc/" + std::to_string(pid) + "/task";
  std::error_code ec;
  const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
  for (const auto& entry : std::filesystem::directory_iterator(task_dir, ec)) {
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) {
      continue;  // the thread ended meanwhile
    }
    const auto open = line.find('(');
    const auto close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos || close < open) {
      continue;
    }
    const std::string name = line.substr(open + 1, close - open - 1);
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    std::uint64_t ticks = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
      if (i == 14 || i == 15) {  // utime, stime
        ticks += std::stoull(field);
      }
    }
    out[name] += static_cast<double>(ticks) / tick;
  }
  return out;
}

}  // namespace fuzzynav::bench
