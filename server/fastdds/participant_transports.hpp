#pragma once
// The transports and discovery of a Fast DDS participant, as the dds section asks: beside the
// XML profile's, these are the settings that come from fuzzynavd.yaml.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>
#include <vector>

#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::fastdds {

// dds.shared_memory false: drops the profile's shared-memory transports (Fast DDS 2.9 creates
// the segments 0644: only processes of the same user can use them), and the built-in set
// (UDPv4 and SHM) becomes UDPv4 alone.

// Throws TransportError naming `profiles` when no transport is left.
void drop_shared_memory(eprosima::fastdds::dds::DomainParticipantQos& qos,
                        const std::string& profiles);

// dds.fastdds_discovery_servers: makes the participant a Discovery Server CLIENT of `servers`
// (the n-th has the GUID prefix of `fastdds discovery -i n`) and drops the profile's initial
// peers, so that it discovers through the servers only. No servers: leaves `qos` alone.
void use_discovery_servers(eprosima::fastdds::dds::DomainParticipantQos& qos,
                           const std::vector<transport::DiscoveryServer>& servers);

}  // namespace fuzzynav::server::fastdds
