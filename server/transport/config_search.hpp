#pragma once
// Where the tools find the shipped configuration when none is named: the installed one
// (/etc/fuzzynav) first, then the source tree's config/ (so a build runs in place).
#include <string>
#include <string_view>
#include <vector>

namespace fuzzynav::server::transport {

std::vector<std::string> default_config_dirs();
// First existing <dir>/<relative> over default_config_dirs(); empty when none exists.
std::string find_default_config_file(std::string_view relative);
// The QoS file of a backend ("fastdds" -> qos/fastdds_profiles.xml), found as above.
std::string default_qos_file(std::string_view backend);

}  // namespace fuzzynav::server::transport
