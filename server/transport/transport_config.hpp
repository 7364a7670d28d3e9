#pragma once
// The `dds:` section of fuzzynavd.yaml, shared by the daemon, fuzzynav-sim's DDS link and
// fuzzynav-ctl so that all three talk on the same domain, topics and QoS profiles.
#include <string>

#include "core/params/schema.hpp"
#include "core/params/yaml_loader.hpp"
#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::transport {

// Adds dds.backend, dds.domain_id, dds.fastdds_profiles, dds.cyclonedds_config,
// dds.topic_prefix, dds.participant_name, dds.reply_on_receive, dds.hop_trace,
// dds.ownership_strength, dds.command_ownership, dds.fastdds_discovery_servers and dds.security.*
// (enabled, identity_ca, identity_certificate, private_key, permissions_ca, governance,
// permissions, bind_robots, robots).
void add_transport_params(core::params::Schema& schema);

// Options for `role` from validated values; the QoS file of the chosen backend must exist
// (ConfigError naming file, line and key otherwise); with dds.security.enabled, so must every
// security document, and with bind_robots (fuzzynav profile) every role but the robot needs a
// robots list. `backend_override` replaces dds.backend when not empty (the --backend flag).
TransportOptions transport_options_from(const core::params::ParamValues& values, Role role,
                                        const std::string& backend_override = "");

// Reads only the dds section of a fuzzynavd.yaml (other sections are the daemon's business).
// An empty path means the default config (config_search.hpp); none found: built-in defaults
// with the default QoS file.
TransportOptions load_transport_options(const std::string& config_path, Role role,
                                        const std::string& backend_override = "");

}  // namespace fuzzynav::server::transport
