#pragma once
// Cyclone DDS wire types (idlc, idl/fuzzynav_msgs.idl) <-> the plain samples. to_wire fills a
// reused message; from_wire fills every field but receive_ns (the inbox's clock) and returns
// false when the sample is unusable. A SonarScanBuffer lends its message a sequence buffer of
// the IDL bound, so Cyclone deserialises into it in place and nothing allocates.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "fuzzynav_msgs.h"
#include "server/transport/samples.hpp"

namespace fuzzynav::server::cyclonedds {

static_assert(fuzzynav_msg_kMaxReadings == core::kMaxReadings);
static_assert(sizeof(fuzzynav_msg_SonarScan::robot_id) == transport::kMaxRobotIdLength + 1);
static_assert(sizeof(fuzzynav_msg_PlannerStatus::state) == transport::kMaxLabelLength + 1);
static_assert(sizeof(fuzzynav_msg_PlannerStatus::last_error) == transport::kMaxErrorLength + 1);

// The wire's char[N] is NUL-terminated by Cyclone; never read past it anyway.
template <std::size_t N>
std::string_view view(const char (&chars)[N]) {
  return {chars, strnlen(chars, N)};
}

struct SonarScanBuffer {
  SonarScanBuffer() noexcept {
    msg.readings._buffer = readings.data();
    msg.readings._maximum = fuzzynav_msg_kMaxReadings;
    msg.readings._length = 0;
    msg.readings._release = false;
  }
  SonarScanBuffer(const SonarScanBuffer&) = delete;
  SonarScanBuffer& operator=(const SonarScanBuffer&) = delete;
  fuzzynav_msg_SonarScan msg{};
  std::array<fuzzynav_msg_RangeReading, fuzzynav_msg_kMaxReadings> readings{};
};

// The same for a debug message's points and memory cells.
struct PlannerDebugBuffer {
  PlannerDebugBuffer() noexcept {
    msg.points._buffer = points.data();
    msg.points._maximum = static_cast<std::uint32_t>(points.size());
    msg.points._length = 0;
    msg.points._release = false;
    msg.memory._buffer = memory.data();
    msg.memory._maximum = static_cast<std::uint32_t>(memory.size());
    msg.memory._length = 0;
    msg.memory._release = false;
  }
  PlannerDebugBuffer(const PlannerDebugBuffer&) = delete;
  PlannerDebugBuffer& operator=(const PlannerDebugBuffer&) = delete;
  fuzzynav_msg_PlannerDebug msg{};
  std::array<fuzzynav_msg_DebugPoint, core::kMaxReadings> points{};
  std::array<fuzzynav_msg_MemoryCell, transport::kMaxDebugMemoryCells> memory{};
};

void to_wire(const transport::SonarSample& s, SonarScanBuffer& m);
void to_wire(const transport::PoseSample& s, fuzzynav_msg_Pose2D& m);
void to_wire(const transport::GoalSample& s, fuzzynav_msg_Goal& m);
void to_wire(const transport::CommandSample& s, fuzzynav_msg_SteeringCommand& m);
void to_wire(const transport::StatusSample& s, fuzzynav_msg_PlannerStatus& m);
void to_wire(const transport::DebugSample& s, PlannerDebugBuffer& m);

bool from_wire(const fuzzynav_msg_SonarScan& m, transport::SonarSample& s);
bool from_wire(const fuzzynav_msg_Pose2D& m, transport::PoseSample& s);
bool from_wire(const fuzzynav_msg_Goal& m, transport::GoalSample& s);
bool from_wire(const fuzzynav_msg_SteeringCommand& m, transport::CommandSample& s);
bool from_wire(const fuzzynav_msg_PlannerStatus& m, transport::StatusSample& s);
// Points and cells beyond the bounds are dropped; an enum octet that names no value makes the
// sample unusable.
bool from_wire(const fuzzynav_msg_PlannerDebug& m, transport::DebugSample& s);

}  // namespace fuzzynav::server::cyclonedds
