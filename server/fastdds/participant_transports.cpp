#include "server/fastdds/participant_transports.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <algorithm>
#include <memory>

#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::fastdds {

void drop_shared_memory(eprosima::fastdds::dds::DomainParticipantQos& qos,
                        const std::string& profiles) {
  namespace rtps = eprosima::fastdds::rtps;
  auto& t = qos.transport();
  if (t.use_builtin_transports) {
    t.use_builtin_transports = false;
    t.user_transports.push_back(std::make_shared<rtps::UDPv4TransportDescriptor>());
  }
  auto& user = t.user_transports;
  user.erase(std::remove_if(user.begin(), user.end(),
                            [](const auto& d) {
                              return std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(
                                         d) != nullptr;
                            }),
             user.end());
  if (user.empty()) {
    throw transport::TransportError(
        (profiles.empty() ? std::string("the built-in QoS") : profiles) +
        ": the participant has no transport but shared memory, and dds.shared_memory is false");
  }
}

}  // namespace fuzzynav::server::fastdds
