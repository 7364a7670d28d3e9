#pragma once
// A fuzzynavd per test: its own temporary config folder (own DDS domain, the source tree's
// planner, rules and QoS by absolute path unless copied), started and always stopped.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "server/transport/transport.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::testing {

inline std::string bin(const std::string& name) {
  return std::string(FUZZYNAV_BINARY_DIR) + "/bin/" + name;
}
inline std::string src(const std::string& relative) {
  return std::string(FUZZYNAV_SOURCE_DIR) + "/" + relative;
}

class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("fuzzynav_it_" + tag + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    if (!::testing::Test::HasFailure()) {
      std::filesystem::remove_all(path_);  // kept on failure, for the logs
    }
  }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// fuzzynavd.yaml for `domain`, with `extra` YAML sections appended (they must not repeat dds:
// or planner:). With copy_planner the planner YAML and rules are copied next to it.
inline std::string write_daemon_config(const TempDir& dir, int domain,
                                       const std::string& extra = "", bool copy_planner = false) {
  std::string planner = src("config/planner.yaml");
  if (copy_planner) {
    std::filesystem::copy(src("config/rules"), dir.path() / "rules",
                          std::filesystem::copy_options::recursive);
    std::filesystem::copy_file(src("config/planner.yaml"), dir.path() / "planner.yaml");
    planner = "planner.yaml";
  }
  const std::string path = dir.file("fuzzynavd.yaml");
  // Written beside and renamed over: a daemon reloading meanwhile reads the old file or the new
  // one, never half of one.
  const std::string part = path + ".part";
  std::ofstream(part) << "planner:\n  config: " << planner << "\n"
                      << "dds:\n  domain_id: " << domain
                      << "\n  fastdds_profiles: " << src("config/qos/fastdds_profiles.xml") << "\n"
                      << extra;
  std::filesystem::rename(part, path);
  return path;
}

inline server::transport::TransportOptions client_options(server::transport::Role role, int domain,
                                                          const std::string& name) {
  server::transport::TransportOptions o;
  o.backend = "fastdds";
  o.domain_id = domain;
  o.role = role;
  o.qos_file = src("config/qos/fastdds_profiles.xml");
  o.participant_name = name;
  o.max_robots = 8;
  return o;
}

inline std::unique_ptr<ChildProcess> start_daemon(const TempDir& dir, const std::string& config,
                                                  std::vector<std::string> env = {}) {
  return std::make_unique<ChildProcess>(
      std::vector<std::string>{bin("fuzzynavd"), "--config", config},
      logs_at(dir.file("fuzzynavd")), std::move(env));
}

}  // namespace fuzzynav::testing
