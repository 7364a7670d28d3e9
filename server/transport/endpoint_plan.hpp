#pragma once
// Which DDS endpoints a participant has, decided once from its role and security settings,
// for every backend alike: each endpoint is a topic, a direction, a partition and, for the
// service with the per-robot binding, the robot it serves. A backend creates exactly these.
//   service:  sonar, pose, goal readers; cmd, status writers (default partition), or with
//             dds.security.bind_robots per listed robot: a cmd writer and sonar and pose
//             readers in the partition named after it (goal and status stay in the default)
//   robot:    sonar, pose, goal writers; cmd reader (its own partition with the binding)
//   operator: goal writer; status reader
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "server/transport/security_options.hpp"
#include "server/transport/topics.hpp"

namespace fuzzynav::server::transport {

enum class Direction : std::uint8_t { kWriter, kReader };

struct Endpoint {
  Topic topic = Topic::kSonar;
  Direction direction = Direction::kReader;
  std::string partition;             // empty: the default partition
  std::optional<std::size_t> robot;  // index into EndpointPlan::robots: serves that robot only
};

struct EndpointPlan {
  std::vector<std::string> robots;  // the robots served one partition each (service, binding)
  std::vector<Endpoint> endpoints;
  std::array<bool, kTopicCount> topics{};  // topics with at least one endpoint
  // The one writer of a topic (not per robot), by topic.
  std::array<std::optional<std::size_t>, kTopicCount> writer{};
  // The command writer of each of `robots` (service, binding).
  std::vector<std::size_t> command_writer;
};

// Throws TransportError when a partition name cannot name a robot (robot_partition_problem).
EndpointPlan plan_endpoints(Role role, const SecurityOptions& security);

}  // namespace fuzzynav::server::transport
