#pragma once
// DDS Security settings of one participant (the `dds.security` section of a config file).
// Both backends map them onto the OMG DDS Security builtin plugins: PKI-DH authentication,
// signed governance and permissions for access control, AES-GCM-GMAC cryptography.
#include <array>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>

namespace fuzzynav::server::transport {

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
};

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

}  // namespace fuzzynav::server::transport
