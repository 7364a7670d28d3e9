#pragma once
// DDS Security settings of one participant (the `dds.security` section of a config file).
// Both backends map them onto the OMG DDS Security builtin plugins: PKI-DH authentication,
// signed governance and permissions for access control, AES-GCM-GMAC cryptography.
#include <string>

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
};

}  // namespace fuzzynav::server::transport
