#pragma once
// Fast DDS wire types (fastddsgen, idl/fuzzynav_msgs.idl) <-> the plain samples. to_wire fills
// a reused message (the sonar and debug sequences keep their capacity); from_wire fills every field
// but receive_ns (the inbox's clock) and returns false when the sample is unusable.
#include <string_view>

#include "fuzzynav_msgs.h"
#include "server/transport/samples.hpp"

namespace fuzzynav::server::fastdds {

template <std::size_t N>
std::string_view robot_id_of(const eprosima::fastrtps::fixed_string<N>& s) {
  return {s.c_str(), s.size()};
}

void to_wire(const transport::SonarSample& s, msg::SonarScan& m);
void to_wire(const transport::PoseSample& s, msg::Pose2D& m);
void to_wire(const transport::GoalSample& s, msg::Goal& m);
void to_wire(const transport::CommandSample& s, msg::SteeringCommand& m);
void to_wire(const transport::StatusSample& s, msg::PlannerStatus& m);
void to_wire(const transport::DebugSample& s, msg::PlannerDebug& m);

bool from_wire(const msg::SonarScan& m, transport::SonarSample& s);
bool from_wire(const msg::Pose2D& m, transport::PoseSample& s);
bool from_wire(const msg::Goal& m, transport::GoalSample& s);
bool from_wire(const msg::SteeringCommand& m, transport::CommandSample& s);
bool from_wire(const msg::PlannerStatus& m, transport::StatusSample& s);
// Points and cells beyond the bounds are dropped; an enum octet that names no value makes the
// sample unusable.
bool from_wire(const msg::PlannerDebug& m, transport::DebugSample& s);

}  // namespace fuzzynav::server::fastdds
