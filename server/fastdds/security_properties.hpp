#pragma once
// DDS Security for a Fast DDS participant: the builtin plugins of Fast DDS 2.9 as participant
// properties, every document as a file:// URI of an absolute path. Throws TransportError when
// a document cannot be read.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "server/transport/security_options.hpp"

namespace fuzzynav::server::fastdds {

void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos,
                             const transport::SecurityOptions& s);

}  // namespace fuzzynav::server::fastdds
