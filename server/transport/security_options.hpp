#pragma once
// DDS Security settings of one participant (the `dds.security` section of a config file).
// Both backends map them onto the OMG DDS Security builtin plugins: PKI-DH authentication,
// signed governance and permissions for access control, AES-GCM-GMAC cryptography.
#include <array>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/realtime/id_index.hpp"

namespace fuzzynav::server::transport {

using realtime::kMaxRobotIdLength;

struct SecurityOptions {
  bool enabled = false;
  // Absolute paths (the config loader resolves them against the config file's folder).
  std::string identity_ca;           // PEM certificate of the identity CA
  std::string identity_certificate;  // PEM certificate of this participant, signed by it
  std::string private_key;           // PEM private key of this participant
  std::string permissions_ca;        // PEM certificate of the permissions CA
  std::string governance;            // S/MIME-signed governance document (.p7s)
  std::string permissions;           // S/MIME-signed permissions document (.p7s)
  // Writers that this participant's permissions refuse are left out (one warning each, and
  // their writes count as failed) instead of failing start(). Readers never are. For
  // fuzzynav-sim --no-goal on a robot identity, whose permissions rightly forbid goals.
  bool skip_denied_writers = false;

  // Per-robot binding (with `enabled` only): every robot's sonar, pose, commands, goals and
  // status travel in a DDS partition named after its robot id, which the permissions grant only
  // to that robot's identity, the daemon and the operators bound to that robot. The service
  // reads and writes each listed robot's partition with endpoints of their own and drops
  // samples keyed with another id; an operator has a goal writer and a status reader in the
  // partition of each robot it is bound to. planner_debug stays in the default partition.
  // Off: topic-level permissions only, everything in the default partition.
  bool bind_robots = true;
  // Service: the robot ids served (one partition each). Operator and viewer: the robots this
  // identity is bound to (its permissions grant their partitions).
  std::vector<std::string> robots;
  std::string partition;  // robot role: this robot's id
};

// Whether the per-robot binding applies to a participant with these options.
inline bool robot_binding(const SecurityOptions& s) noexcept {
  return s.enabled && s.bind_robots;
}

// Empty when `id` can name a robot's partition, else why not. DDS partition names are
// fnmatch patterns, so wildcard characters would widen the partition to other robots.
inline std::string robot_partition_problem(std::string_view id) {
  if (id.empty()) {
    return "a robot id must not be empty";
  }
  if (id.size() > kMaxRobotIdLength) {
    return "robot id '" + std::string(id) + "' is longer than " +
           std::to_string(kMaxRobotIdLength) + " characters";
  }
  if (id.find_first_of("*?[]\\") != std::string_view::npos) {
    return "robot id '" + std::string(id) + "' contains a partition wildcard (* ? [ ] \\)";
  }
  return {};
}

// The six documents with their config key names, for checks and messages.
inline std::array<std::pair<std::string_view, const std::string*>, 6> security_files(
    const SecurityOptions& s) {
  return {{{"identity_ca", &s.identity_ca},
           {"identity_certificate", &s.identity_certificate},
           {"private_key", &s.private_key},
           {"permissions_ca", &s.permissions_ca},
           {"governance", &s.governance},
           {"permissions", &s.permissions}}};
}

// Empty when security is off or every document is a readable file, else what is wrong with
// the first one that is not ("private_key: cannot read /etc/fuzzynav/pki/...").
inline std::string security_files_problem(const SecurityOptions& s) {
  if (!s.enabled) {
    return {};
  }
  for (const auto& [name, path] : security_files(s)) {
    if (path->empty()) {
      return std::string(name) + ": no file given";
    }
    const std::ifstream in(*path);
    if (!in.good()) {
      return std::string(name) + ": cannot read " + *path;
    }
  }
  return {};
}

// Appended to a participant creation error: with security on, the documents that DDS Security
// may have refused (the vendor's log says which).
inline std::string security_refusal_text(const SecurityOptions& s) {
  if (!s.enabled) {
    return {};
  }
  return ": DDS Security refused the identity (" + s.identity_certificate + "), governance (" +
         s.governance + ") or permissions (" + s.permissions + "); the DDS log above says which";
}

}  // namespace fuzzynav::server::transport
