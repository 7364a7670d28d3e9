#include "server/transport/endpoint_plan.hpp"

#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::transport {

namespace {

bool per_robot(Topic topic) {
  return topic == Topic::kSonar || topic == Topic::kPose || topic == Topic::kCommand;
}

void check_partition(const std::string& id) {
  const std::string problem = robot_partition_problem(id);
  if (!problem.empty()) {
    throw TransportError("DDS Security robot binding: " + problem);
  }
}

void add(EndpointPlan& plan, Endpoint e) {
  const std::size_t at = plan.endpoints.size();
  plan.topics[index(e.topic)] = true;
  if (e.direction == Direction::kWriter) {
    if (e.robot) {
      plan.command_writer.push_back(at);
    } else {
      plan.writer[index(e.topic)] = at;
    }
  }
  plan.endpoints.push_back(std::move(e));
}

}  // namespace

EndpointPlan plan_endpoints(Role role, const SecurityOptions& security) {
  EndpointPlan plan;
  const bool bound = robot_binding(security);
  const bool by_robot = bound && role == Role::kService;
  std::string partition;
  if (bound && role == Role::kRobot) {
    check_partition(security.partition);
    partition = security.partition;
  }
  for (const Topic topic : kTopics) {
    if (by_robot && per_robot(topic)) {
      plan.topics[index(topic)] = true;
      continue;  // below, one per robot
    }
    if (publishes(role, topic)) {
      add(plan, {topic, Direction::kWriter, partition, std::nullopt});
    }
    if (subscribes(role, topic)) {
      add(plan, {topic, Direction::kReader, partition, std::nullopt});
    }
  }
  if (by_robot) {
    for (const std::string& id : security.robots) {
      check_partition(id);
      const std::size_t r = plan.robots.size();
      plan.robots.push_back(id);
      add(plan, {Topic::kCommand, Direction::kWriter, id, r});
      add(plan, {Topic::kSonar, Direction::kReader, id, r});
      add(plan, {Topic::kPose, Direction::kReader, id, r});
    }
  }
  return plan;
}

}  // namespace fuzzynav::server::transport
