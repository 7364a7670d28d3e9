#pragma once
// The transports of a Fast DDS participant, as dds.shared_memory asks: false drops the
// profile's shared-memory transports (Fast DDS 2.9 creates the segments 0644: only processes of
// the same user can use them), and the built-in set (UDPv4 and SHM) becomes UDPv4 alone.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>

namespace fuzzynav::server::fastdds {

// Throws TransportError naming `profiles` when no transport is left.
void drop_shared_memory(eprosima::fastdds::dds::DomainParticipantQos& qos,
                        const std::string& profiles);

}  // namespace fuzzynav::server::fastdds
