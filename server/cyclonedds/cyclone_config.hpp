#pragma once
// config/qos/cyclonedds.xml: Cyclone DDS' own configuration (handed to dds_create_domain)
// and fuzzynav's per-topic QoS, which Cyclone DDS 0.10 cannot express in its XML.
#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "server/transport/transport.hpp"

namespace fuzzynav::server::cyclonedds {

inline constexpr double kInfinite_s = std::numeric_limits<double>::infinity();

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
enum class Liveliness : std::uint8_t { kAutomatic, kManualByParticipant, kManualByTopic };

struct EndpointQos {
  bool present = false;
  int line = 0;  // where it was declared, for messages
  Reliability reliability = Reliability::kReliable;
  double max_blocking_s = 0.1;  // reliable writers only; Cyclone's default
  Durability durability = Durability::kVolatile;
  std::int32_t history_depth = 1;  // keep last N
  double deadline_s = kInfinite_s;
  Liveliness liveliness = Liveliness::kAutomatic;
  double lease_s = kInfinite_s;
  bool exclusive = false;  // ownership="exclusive" (the cmd topic's hot-standby variant)
};

struct CycloneConfig {
  std::string path;
  std::string domain_xml;  // the <CycloneDDS> element as text
  std::array<EndpointQos, transport::kTopicCount> writers{};
  std::array<EndpointQos, transport::kTopicCount> readers{};
  // ownership="exclusive" variants (only the cmd topic has them; optional in the file).
  std::array<EndpointQos, transport::kTopicCount> exclusive_writers{};
  std::array<EndpointQos, transport::kTopicCount> exclusive_readers{};

  [[nodiscard]] const EndpointQos& writer(transport::Topic t) const {
    return writers[static_cast<std::size_t>(t)];
  }
  [[nodiscard]] const EndpointQos& reader(transport::Topic t) const {
    return readers[static_cast<std::size_t>(t)];
  }
  // The endpoint of `t` for these options (the exclusive variant of cmd with
  // exclusive_commands); throws TransportError when the file has no such variant.
  [[nodiscard]] const EndpointQos& endpoint(transport::Topic t, bool writer,
                                            const transport::TransportOptions& options) const;
};

// Parses and validates the whole file; throws transport::TransportError "path:line: what".
// Every topic needs a <writer> and a <reader>, so any role can be built from the file.
CycloneConfig load_cyclone_config(const std::string& path);

}  // namespace fuzzynav::server::cyclonedds
