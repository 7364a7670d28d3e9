#pragma once
// Shared by the interop tests: bounded waits and transport options for either backend, with
// the shipped QoS files of the source tree.
#include <unistd.h>

#include <chrono>
#include <functional>
#include <ostream>
#include <string>
#include <thread>

#include "server/transport/transport.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::interop {

using server::transport::Role;
using server::transport::TransportOptions;

using fuzzynav::testing::wait_until;

inline std::string qos_file_of(const std::string& backend) {
  return std::string(FUZZYNAV_SOURCE_DIR) + (backend == "cyclonedds"
                                                 ? "/config/qos/cyclonedds.xml"
                                                 : "/config/qos/fastdds_profiles.xml");
}

inline TransportOptions options_for(const std::string& backend, Role role, int domain) {
  TransportOptions o;
  o.backend = backend;
  o.domain_id = domain;
  o.role = role;
  o.qos_file = qos_file_of(backend);
  o.participant_name = "interop_" + backend + "_" + std::string(to_string(role));
  o.max_robots = 4;
  return o;
}

// Robot ids carry the pid: another process on the same domain cannot be mistaken for ours.
inline std::string unique_robot_id(const std::string& base) {
  return base + "-" + std::to_string(::getpid());
}

// Robot side (robot and operator roles) on one backend, service on another; `domain` is the
// first of the DDS domain ids the test may use.
struct Pairing {
  std::string robot_backend;
  std::string service_backend;
  int domain = 0;
};

inline void PrintTo(const Pairing& p, std::ostream* os) {
  *os << p.robot_backend << " robot, " << p.service_backend << " service, domain " << p.domain;
}

// gtest parameter names: <robot>_robot_to_<service>_service.
template <class Info>
std::string pairing_name(const Info& info) {
  return info.param.robot_backend + "_robot_to_" + info.param.service_backend + "_service";
}

}  // namespace fuzzynav::interop
