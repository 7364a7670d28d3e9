// make_transport(): the backends compiled into this build are announced by the build
// (FUZZYNAV_HAVE_FASTDDS, FUZZYNAV_HAVE_CYCLONEDDS) when their library targets exist.
#include <string>
#include <vector>

#include "server/transport/backends.hpp"
#include "server/transport/transport.hpp"

namespace fuzzynav::server::transport {

std::vector<std::string> available_backends() {
  std::vector<std::string> names;
#ifdef FUZZYNAV_HAVE_FASTDDS
  names.emplace_back("fastdds");
#endif
#ifdef FUZZYNAV_HAVE_CYCLONEDDS
  names.emplace_back("cyclonedds");
#endif
  return names;
}

std::unique_ptr<Transport> make_transport(const TransportOptions& options) {
#ifdef FUZZYNAV_HAVE_FASTDDS
  if (options.backend == "fastdds") {
    return fastdds::make_fastdds_transport(options);
  }
#endif
#ifdef FUZZYNAV_HAVE_CYCLONEDDS
  if (options.backend == "cyclonedds") {
    return cyclonedds::make_cyclonedds_transport(options);
  }
#endif
  std::string built;
  for (const auto& name : available_backends()) {
    built += (built.empty() ? "" : ", ") + name;
  }
  if (options.backend == "fastdds" || options.backend == "cyclonedds") {
    throw TransportError("transport backend '" + options.backend +
                         "' is not built in; this build has: " + (built.empty() ? "none" : built));
  }
  throw TransportError("unknown transport backend '" + options.backend +
                       "'; this build has: " + (built.empty() ? "none" : built));
}

}  // namespace fuzzynav::server::transport
