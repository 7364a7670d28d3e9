#pragma once
// Where the tests find data: the BARN worlds (beside the repository; FUZZYNAV_BARN_DIR
// overrides) and the source tree's config/.
#include <cstdlib>
#include <string>

namespace fuzzynav::sim::testing {

inline std::string barn_dir() {
  const char* env = std::getenv("FUZZYNAV_BARN_DIR");  // NOLINT(concurrency-mt-unsafe)
  return env != nullptr ? env : FUZZYNAV_BARN_DIR;
}

inline std::string config_dir() {
  return std::string(FUZZYNAV_SOURCE_DIR) + "/config";
}

}  // namespace fuzzynav::sim::testing
