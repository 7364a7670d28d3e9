#pragma once
// Entry points of the backends, one per folder under server/ (fastdds/, cyclonedds/). Each
// backend library defines its function; make_transport() picks one by name.
#include <memory>

#include "server/transport/transport.hpp"

namespace fuzzynav::server::fastdds {
std::unique_ptr<transport::Transport> make_fastdds_transport(
    const transport::TransportOptions& options);
}  // namespace fuzzynav::server::fastdds

namespace fuzzynav::server::cyclonedds {
std::unique_ptr<transport::Transport> make_cyclonedds_transport(
    const transport::TransportOptions& options);
}  // namespace fuzzynav::server::cyclonedds
