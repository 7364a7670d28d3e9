#include "server/transport/endpoint_plan.hpp"

#include <algorithm>
#include <array>

#include "server/transport/ros2/ros2_profile.hpp"
#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::transport {

namespace {

// The topics that the binding puts in each robot's partition; planner_debug stays in the
// default partition.
constexpr std::array<Topic, 5> kRobotTopics = {Topic::kCommand, Topic::kSonar, Topic::kPose,
                                               Topic::kGoal, Topic::kStatus};

bool per_robot(Topic topic) {
  return std::find(kRobotTopics.begin(), kRobotTopics.end(), topic) != kRobotTopics.end();
}

void check_partition(const std::string& id) {
  const std::string problem = robot_partition_problem(id);
  if (!problem.empty()) {
    throw TransportError("DDS Security robot binding: " + problem);
  }
}

}  // namespace

void add_endpoint(EndpointPlan& plan, Endpoint e) {
  const std::size_t at = plan.endpoints.size();
  plan.topics[index(e.topic)] = true;
  if (e.direction == Direction::kWriter) {
    if (e.robot) {
      plan.robot_writer[index(e.topic)].push_back(at);
    } else {
      plan.writer[index(e.topic)] = at;
    }
  }
  plan.endpoints.push_back(std::move(e));
}

EndpointPlan plan_endpoints(Role role, const SecurityOptions& security) {
  EndpointPlan plan;
  const bool bound = robot_binding(security);
  // The operator and the viewer reach the robots' partitions as the service does (their
  // permissions grant the partitions of their robots), so they name the robots they serve.
  const bool by_robot = bound && role != Role::kRobot;
  if (by_robot && role != Role::kService && security.robots.empty()) {
    throw TransportError("DDS Security robot binding: the " + std::string(to_string(role)) +
                         " needs the robot ids it is bound to (dds.security.robots), or "
                         "dds.security.bind_robots: false");
  }
  std::string partition;
  if (bound && role == Role::kRobot) {
    check_partition(security.partition);
    partition = security.partition;
  }
  for (const Topic topic : kTopics) {
    if (by_robot && per_robot(topic)) {
      plan.topics[index(topic)] = publishes(role, topic) || subscribes(role, topic);
      continue;  // below, one per robot
    }
    if (publishes(role, topic)) {
      add_endpoint(plan, {topic, Direction::kWriter, partition, std::nullopt, Wire::kFuzzynav, {}});
    }
    if (subscribes(role, topic)) {
      add_endpoint(plan, {topic, Direction::kReader, partition, std::nullopt, Wire::kFuzzynav, {}});
    }
  }
  if (by_robot) {
    for (const std::string& id : security.robots) {
      check_partition(id);
      const std::size_t r = plan.robots.size();
      plan.robots.push_back(id);
      for (const Topic topic : kRobotTopics) {
        if (publishes(role, topic)) {
          add_endpoint(plan, {topic, Direction::kWriter, id, r, Wire::kFuzzynav, {}});
        }
        if (subscribes(role, topic)) {
          add_endpoint(plan, {topic, Direction::kReader, id, r, Wire::kFuzzynav, {}});
        }
      }
    }
  }
  return plan;
}

EndpointPlan plan_endpoints(const TransportOptions& options) {
  if (options.profile == Profile::kRos2) {
    return ros2::plan_ros2_endpoints(options);
  }
  EndpointPlan plan = plan_endpoints(options.role, options.security);
  for (Endpoint& e : plan.endpoints) {
    e.name = options.topic_prefix + "/" + std::string(to_string(e.topic));
  }
  return plan;
}

}  // namespace fuzzynav::server::transport
