#pragma once
// The six topics of fuzzynav and which role publishes or reads each.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fuzzynav::server::transport {

// kService: fuzzynavd. kRobot: a robot or fuzzynav-sim (sonar, pose and goal out; commands
// in). kOperator: fuzzynav-ctl (goals out; statuses in). kViewer: fuzzynav-viz (every topic in,
// nothing out).
enum class Role : std::uint8_t { kService, kRobot, kOperator, kViewer };
// kDebug: planner_debug, the planner's internals (service -> viewers, low rate).
enum class Topic : std::uint8_t { kSonar, kPose, kGoal, kCommand, kStatus, kDebug };
inline constexpr std::size_t kTopicCount = 6;
inline constexpr std::array<Topic, kTopicCount> kTopics = {
    Topic::kSonar, Topic::kPose, Topic::kGoal, Topic::kCommand, Topic::kStatus, Topic::kDebug};

[[nodiscard]] constexpr std::size_t index(Topic t) noexcept {
  return static_cast<std::size_t>(t);
}

std::string_view to_string(Role r) noexcept;
std::string_view to_string(Topic t) noexcept;
// Whether `role` publishes / subscribes `topic`.
bool publishes(Role role, Topic topic) noexcept;
bool subscribes(Role role, Topic topic) noexcept;

// Event counters of one process's transport; each is monotonic (realtime::Counters).
struct EventCounters {
  std::uint64_t received[kTopicCount] = {};
  std::uint64_t published[kTopicCount] = {};
  std::uint64_t outbox_dropped[kTopicCount] = {};   // publish() found the outbox full
  std::uint64_t write_failed[kTopicCount] = {};     // the DDS write returned an error
  std::uint64_t deadline_missed[kTopicCount] = {};  // requested (reader) or offered (writer)
  std::uint64_t liveliness_lost = 0;                // our writers lost liveliness
  std::uint64_t liveliness_changed = 0;             // a matched remote writer stopped being alive
  std::uint64_t samples_lost = 0;
  std::uint64_t robots_rejected = 0;  // samples of robots with no free slot or a bad id
  std::uint64_t invalid_wire = 0;     // samples the backend could not convert
  // Samples that a robot's partition carried under another robot's id, refused before any table
  // saw them (DDS Security with dds.security.bind_robots).
  std::uint64_t identity_mismatches = 0;
  // Samples of robots outside this daemon's share of a split fleet (robots.serve, robots.shard),
  // dropped before they could claim a slot: another daemon serves them.
  std::uint64_t outside_share = 0;
};

}  // namespace fuzzynav::server::transport
