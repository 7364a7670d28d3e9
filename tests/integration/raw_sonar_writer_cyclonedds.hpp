#pragma once
// A raw Cyclone DDS writer of fuzzynav/sonar (C API) that can put more readings on the wire
// than the IDL bound: the type is fuzzynav::msg::SonarScan by name, keys and type information,
// but its serialiser allows `wire_bound` readings (a misbehaving or foreign robot whose IDL
// says 512, or none). See the .cpp for how the descriptor is made.
#include <cstddef>
#include <cstdint>
#include <string>

namespace fuzzynav::testing {

class RawCycloneSonarWriter {
 public:
  // `cyclone_config`: config/qos/cyclonedds.xml (network settings and the sonar writer QoS,
  // as the project's Cyclone transport uses them).
  RawCycloneSonarWriter(int domain, const std::string& cyclone_config, std::uint32_t wire_bound);
  ~RawCycloneSonarWriter();
  RawCycloneSonarWriter(const RawCycloneSonarWriter&) = delete;
  RawCycloneSonarWriter& operator=(const RawCycloneSonarWriter&) = delete;
  // Matched readers of fuzzynav/sonar (the daemon's).
  [[nodiscard]] std::uint32_t matched() const;
  // A ring of `count` valid 3 m readings with the next seq; true when dds_write succeeded.
  bool write_ring(const std::string& robot_id, std::size_t count);
  // The seq of the newest scan written.
  [[nodiscard]] std::uint64_t last_seq() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace fuzzynav::testing
