#pragma once
// The development PKI of the tests (deploy/pki/make-dev-pki.sh, run at build time into the
// build folder) and transports that carry one of its identities. Each test binary has its own
// DDS domain and ctest resource lock (tests/security/CMakeLists.txt says why).
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "server/transport/transport.hpp"
#include "tests/integration/daemon_fixture.hpp"
#include "tests/support/domain_ids.hpp"

namespace fuzzynav::testing {

inline constexpr int kTransportDomain = domains::kSecurityTransport[0];
inline constexpr int kEpisodeDomain = domains::kSecurityEpisode[0];

inline std::string pki(const std::string& relative) {
  return std::string(FUZZYNAV_TEST_PKI_DIR) + "/" + relative;
}

// The identity `name` of the PKI: fuzzynavd, robot1, robot2, operator (bound to robot1 and
// robot2), operator2 (bound to robot2 only) or intruder (permitted nothing).
inline server::transport::SecurityOptions identity(const std::string& name) {
  server::transport::SecurityOptions s;
  s.enabled = true;
  s.identity_ca = pki("identity_ca.pem");
  s.identity_certificate = pki(name + "/cert.pem");
  s.private_key = pki(name + "/key.pem");
  s.permissions_ca = pki("permissions_ca.pem");
  s.governance = pki("governance.p7s");
  s.permissions = pki(name + "/permissions.p7s");
  return s;
}

// The intruder's genuine certificate with "everything allowed" permissions that it signed
// itself (its own permissions CA and governance): it passes its own local checks, so whatever
// stops it happens at the remote side.
inline server::transport::SecurityOptions rogue_identity() {
  server::transport::SecurityOptions s = identity("intruder");
  s.permissions_ca = pki("rogue/permissions_ca.pem");
  s.governance = pki("rogue/governance.p7s");
  s.permissions = pki("intruder/permissions_rogue.p7s");
  return s;
}

inline server::transport::TransportOptions secure_options(
    server::transport::Role role, const std::string& backend, const std::string& name,
    const std::optional<server::transport::SecurityOptions>& security, int domain) {
  server::transport::TransportOptions o;
  o.backend = backend;
  o.domain_id = domain;
  o.role = role;
  o.qos_file = src(backend == "cyclonedds" ? "config/qos/cyclonedds.xml"
                                           : "config/qos/fastdds_profiles.xml");
  o.participant_name = name;
  o.max_robots = 8;
  if (security) {
    o.security = *security;
    // The per-robot binding (on by default): the service serves robot1 and robot2, an
    // operator or viewer is bound to both (the `operator` identity's permissions), a robot
    // lives in the partition of its name unless the test says otherwise.
    if (role != server::transport::Role::kRobot && o.security.robots.empty()) {
      o.security.robots = {"robot1", "robot2"};
    }
    if (role == server::transport::Role::kRobot && o.security.partition.empty()) {
      o.security.partition = name;
    }
  }
  return o;
}

// A dds section for `backend` on `domain` with the identity `name` of the test PKI (absolute
// paths); `extra` goes at the end, inside dds.security (4 spaces of indent).
inline std::string secure_dds_section(const std::string& backend, int domain,
                                      const std::string& name, const std::string& extra = "") {
  return "dds:\n  backend: " + backend + "\n  domain_id: " + std::to_string(domain) +
         "\n  fastdds_profiles: " + src("config/qos/fastdds_profiles.xml") +
         "\n  cyclonedds_config: " + src("config/qos/cyclonedds.xml") +
         "\n  security:\n    enabled: true" + "\n    identity_ca: " + pki("identity_ca.pem") +
         "\n    identity_certificate: " + pki(name + "/cert.pem") +
         "\n    private_key: " + pki(name + "/key.pem") +
         "\n    permissions_ca: " + pki("permissions_ca.pem") +
         "\n    governance: " + pki("governance.p7s") +
         "\n    permissions: " + pki(name + "/permissions.p7s") + "\n" + extra;
}

inline std::string write_file(const TempDir& dir, const std::string& name,
                              const std::string& text) {
  const std::string path = dir.file(name);
  std::ofstream(path) << text;
  return path;
}

// A one-reading sonar scan of `robot`.
inline server::transport::SonarSample sonar_of(const std::string& robot, std::uint64_t seq) {
  server::transport::SonarSample s;
  s.robot_id.assign(robot);
  s.seq = seq;
  s.reading_count = 1;
  s.received_count = 1;
  s.readings[0] = {0.0, 0.0, 0.0, 1.0, 0.05, 5.0, 0.3, true};
  return s;
}

inline std::unique_ptr<server::transport::Transport> start_transport(
    server::transport::Role role, const std::string& backend, const std::string& name,
    const std::optional<server::transport::SecurityOptions>& security, int domain) {
  auto t = server::transport::make_transport(secure_options(role, backend, name, security, domain));
  t->start();
  return t;
}

}  // namespace fuzzynav::testing
