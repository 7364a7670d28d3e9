#pragma once
// A raw Fast DDS writer of fuzzynav/sonar, for what the Transport cannot express: scans with
// more readings than the IDL bound (a misbehaving or foreign robot).
#include <string>

namespace fuzzynav::testing {

class RawSonarWriter {
 public:
  RawSonarWriter(int domain, const std::string& profiles_file);
  ~RawSonarWriter();
  RawSonarWriter(const RawSonarWriter&) = delete;
  RawSonarWriter& operator=(const RawSonarWriter&) = delete;
  [[nodiscard]] bool matched() const;
  // A ring of `count` valid 3 m readings; true when the DDS write succeeded.
  // With unregister, the instance is unregistered right after (a robot that came and went).
  bool write_ring(const std::string& robot_id, std::size_t count, bool unregister = false);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace fuzzynav::testing
