#pragma once
// The one sonar-ring builder of the tests: `count` readings evenly spaced around the robot (a
// Pioneer-like ring for 16), each seeing a wall `range_m` away; stamp_ns = seq * 1000.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "server/transport/samples.hpp"

namespace fuzzynav::testing {

inline server::transport::SonarSample sonar_ring(std::string_view id, std::uint64_t seq,
                                                 double range_m, std::size_t count = 16) {
  server::transport::SonarSample s;
  s.robot_id.assign(id);
  s.seq = seq;
  s.stamp_ns = static_cast<std::int64_t>(seq) * 1000;
  s.reading_count = static_cast<std::uint32_t>(count);
  s.received_count = static_cast<std::uint32_t>(count);
  for (std::size_t i = 0; i < count; ++i) {
    core::RangeReading& r = s.readings[i];
    r.bearing_rad = -M_PI + 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(count);
    r.range_m = range_m;
    r.min_range_m = 0.1;
    r.max_range_m = 5.0;
    r.cone_width_rad = 0.26;
    r.valid = true;
  }
  return s;
}

}  // namespace fuzzynav::testing
