// Built instead of dds_link.cpp when fuzzynav-sim has no middleware (e.g. the asan preset).
#include <stdexcept>

#include "sim_client/link/link.hpp"

namespace fuzzynav::sim {

std::unique_ptr<PlannerLink> make_dds_link(const DdsLinkOptions& /*options*/) {
  throw std::runtime_error("fuzzynav-sim was built without DDS (FUZZYNAV_WITH_MIDDLEWARE=OFF)");
}

}  // namespace fuzzynav::sim
