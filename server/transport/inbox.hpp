#pragma once
// The receiving port: what DDS listener threads deliver and the reader thread (the control
// loop, or a tool's main thread) reads.
//   listener ──deliver<Sample>(robot_id, fill)──▶ share? ──▶ directory slot ──▶ LatestTable[slot]
//                                                 │              └─ sonar: doorbell.ring(slot)
//                                                 └─ another daemon's robot: counted, dropped
//   reader ──robots(), latest_*(slot), sonar_doorbell(), release_robot(slot)
// Only the tables of the topics the role reads are allocated. Delivering locks (listener
// threads are not real-time); reading never locks, waits or allocates.
#include <cstddef>
#include <optional>
#include <string_view>

#include "server/realtime/counters.hpp"
#include "server/realtime/doorbell.hpp"
#include "server/realtime/latest_value.hpp"
#include "server/realtime/robot_directory.hpp"
#include "server/transport/robot_share.hpp"
#include "server/transport/samples.hpp"
#include "server/transport/topics.hpp"

namespace fuzzynav::server::transport {

class Outbox;

class Inbox {
 public:
  // `share`: the robots this process serves (a daemon of a split fleet); a sample of any other
  // robot is counted (outside_share) and dropped before it can claim a slot.
  Inbox(Role role, std::size_t max_robots, realtime::Counters<EventCounters>& counters,
        RobotShare share = {});

  // A scan delivered while the control thread is parked is answered by the delivering
  // thread through this outbox (Outbox::ring_and_reply); without one, delivery only rings.
  void reply_through(Outbox* outbox) noexcept { reply_through_ = outbox; }

  // --- listener threads ---
  // Claims or finds the robot's slot, then fill(Sample&) converts the wire sample in place
  // (false: unusable, counted as invalid wire). The receive time is stamped before fill, which
  // may refine it. The slot written, or nullopt (robot outside the share or refused, or sample
  // discarded).
  template <class Sample, class Fill>
  std::optional<std::size_t> deliver(std::string_view robot_id, Fill&& fill);

  // --- the reader thread ---
  [[nodiscard]] const realtime::RobotDirectory& robots() const noexcept { return robots_; }
  [[nodiscard]] const RobotShare& share() const noexcept { return share_; }
  // The transport's event counters (any thread).
  [[nodiscard]] const realtime::Counters<EventCounters>& counters() const noexcept {
    return counters_;
  }
  // Frees an expired or evicted robot's slot for the next new robot.
  void release_robot(std::size_t slot) noexcept { robots_.release(slot); }
  // Rung by every delivered scan (the event-triggered loop waits on it).
  [[nodiscard]] realtime::Doorbell& sonar_doorbell() noexcept { return sonar_bell_; }
  [[nodiscard]] const SonarSample* latest_sonar(std::size_t slot) noexcept {
    return sonar_.latest(slot);
  }
  [[nodiscard]] const PoseSample* latest_pose(std::size_t slot) noexcept {
    return pose_.latest(slot);
  }
  [[nodiscard]] const GoalSample* latest_goal(std::size_t slot) noexcept {
    return goal_.latest(slot);
  }
  [[nodiscard]] const CommandSample* latest_command(std::size_t slot) noexcept {
    return command_.latest(slot);
  }
  [[nodiscard]] const StatusSample* latest_status(std::size_t slot) noexcept {
    return status_.latest(slot);
  }
  [[nodiscard]] const DebugSample* latest_debug(std::size_t slot) noexcept {
    return debug_.latest(slot);
  }

 private:
  template <class Sample>
  realtime::LatestTable<Sample>& table() noexcept;
  void ring(std::size_t slot) noexcept;

  realtime::Counters<EventCounters>& counters_;
  const RobotShare share_;
  realtime::RobotDirectory robots_;
  realtime::Doorbell sonar_bell_;
  realtime::LatestTable<SonarSample> sonar_;
  realtime::LatestTable<PoseSample> pose_;
  realtime::LatestTable<GoalSample> goal_;
  realtime::LatestTable<CommandSample> command_;
  realtime::LatestTable<StatusSample> status_;
  realtime::LatestTable<DebugSample> debug_;
  Outbox* reply_through_ = nullptr;
};

template <class Sample>
realtime::LatestTable<Sample>& Inbox::table() noexcept {
  if constexpr (kTopicOf<Sample> == Topic::kSonar) {
    return sonar_;
  } else if constexpr (kTopicOf<Sample> == Topic::kPose) {
    return pose_;
  } else if constexpr (kTopicOf<Sample> == Topic::kGoal) {
    return goal_;
  } else if constexpr (kTopicOf<Sample> == Topic::kCommand) {
    return command_;
  } else if constexpr (kTopicOf<Sample> == Topic::kStatus) {
    return status_;
  } else {
    return debug_;
  }
}

template <class Sample, class Fill>
std::optional<std::size_t> Inbox::deliver(std::string_view robot_id, Fill&& fill) {
  if (!share_.serves(robot_id)) {
    counters_.add(&EventCounters::outside_share);
    return std::nullopt;
  }
  const auto slot = robots_.find_or_claim(robot_id);
  if (!slot) {
    counters_.add(&EventCounters::robots_rejected);
    return std::nullopt;
  }
  const std::int64_t now_ns = realtime::monotonic_now_ns();
  const bool converted = table<Sample>().write(*slot, [&](Sample& s) {
    s.robot_id.assign(robot_id);
    s.receive_ns = now_ns;
    return fill(s);
  });
  counters_.add(&EventCounters::received, index(kTopicOf<Sample>));
  if (!converted) {
    counters_.add(&EventCounters::invalid_wire);
    return std::nullopt;
  }
  if constexpr (kTopicOf<Sample> == Topic::kSonar) {
    ring(*slot);
  }
  return slot;
}

}  // namespace fuzzynav::server::transport
