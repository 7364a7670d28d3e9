#include "server/transport/config_search.hpp"

#include <filesystem>

namespace fuzzynav::server::transport {

std::vector<std::string> default_config_dirs() {
  return {"/etc/fuzzynav", FUZZYNAV_SOURCE_CONFIG_DIR};
}

std::string find_default_config_file(std::string_view relative) {
  for (const auto& dir : default_config_dirs()) {
    std::filesystem::path candidate = std::filesystem::path(dir) / relative;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) {
      return candidate.string();
    }
  }
  return {};
}

std::string default_qos_file(std::string_view backend) {
  if (backend == "cyclonedds") {
    return find_default_config_file("qos/cyclonedds.xml");
  }
  return find_default_config_file("qos/fastdds_profiles.xml");
}

}  // namespace fuzzynav::server::transport
