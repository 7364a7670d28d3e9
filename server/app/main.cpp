// fuzzynavd — the fuzzynav planning service.
//   fuzzynavd [--config FILE] [--backend fastdds|cyclonedds] [--check] [--help-config]
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "server/config/daemon_config.hpp"
#include "server/lifecycle/service.hpp"

int main(int argc, char** argv) {
  using namespace fuzzynav::server;  // NOLINT: a small main
  CLI::App app{"fuzzynavd: fuzzy local path planning service (DDS)"};
  lifecycle::ServiceOptions options;
  bool check = false;
  bool help_config = false;
  app.add_option(
      "--config", options.config_path,
      "fuzzynavd.yaml (default: /etc/fuzzynav/fuzzynavd.yaml, then the source tree's config/)");
  app.add_option("--backend", options.backend_override, "override dds.backend")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_flag("--check", check, "validate the configuration and rule bases, then exit (0, or 78)");
  app.add_flag("--help-config", help_config, "print every configuration key (Markdown) and exit");
  CLI11_PARSE(app, argc, argv);

  if (help_config) {
    std::cout << config::daemon_schema().markdown();
    return 0;
  }
  if (check) {
    const std::string path =
        options.config_path.empty() ? config::default_daemon_config_path() : options.config_path;
    if (path.empty()) {
      std::cerr << "fuzzynavd: no --config and no default fuzzynavd.yaml found\n";
      return lifecycle::kExitConfig;
    }
    try {
      const config::LoadedConfig loaded = config::load_daemon(path, options.backend_override);
      std::cout << path << ": ok (planner " << loaded.planner->name() << ", backend "
                << loaded.config.transport.backend << ", domain "
                << loaded.config.transport.domain_id << ", serving "
                << loaded.config.robots.share.describe() << ")\n";
      return 0;
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      return lifecycle::kExitConfig;
    }
  }
  return lifecycle::run_service(options);
}
