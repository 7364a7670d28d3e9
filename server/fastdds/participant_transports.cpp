#include "server/fastdds/participant_transports.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <memory>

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

void use_discovery_servers(eprosima::fastdds::dds::DomainParticipantQos& qos,
                           const std::vector<transport::DiscoveryServer>& servers) {
  namespace rtps = eprosima::fastrtps::rtps;
  if (servers.empty()) {
    return;
  }
  rtps::BuiltinAttributes& builtin = qos.wire_protocol().builtin;
  builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  builtin.discovery_config.m_DiscoveryServers.clear();
  builtin.initialPeersList.clear();
  for (std::size_t id = 0; id < servers.size(); ++id) {
    const transport::DiscoveryServer& s = servers[id];
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    rtps::Locator_t locator;
    locator.kind = LOCATOR_KIND_UDPv4;
    if (!rtps::get_server_client_default_guidPrefix(static_cast<int>(id), server.guidPrefix) ||
        !rtps::IPLocator::setIPv4(locator, s.address)) {
      throw transport::TransportError("fastdds: Discovery Server " + std::to_string(id) + " (" +
                                      s.address + ":" + std::to_string(s.port) +
                                      "): no GUID prefix or address for it");
    }
    locator.port = s.port;
    server.metatrafficUnicastLocatorList.push_back(locator);
    builtin.discovery_config.m_DiscoveryServers.push_back(server);
  }
}

}  // namespace fuzzynav::server::fastdds
