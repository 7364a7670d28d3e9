#include "server/transport/inbox.hpp"

#include <utility>

#include "server/transport/outbox.hpp"

namespace fuzzynav::server::transport {

namespace {
std::size_t capacity_of(Role role, Topic topic, std::size_t max_robots) {
  return subscribes(role, topic) ? max_robots : 0;
}
}  // namespace

Inbox::Inbox(Role role, std::size_t max_robots, realtime::Counters<EventCounters>& counters,
             RobotShare share)
    : counters_(counters),
      share_(std::move(share)),
      robots_(max_robots),
      sonar_bell_(capacity_of(role, Topic::kSonar, max_robots)),
      sonar_(capacity_of(role, Topic::kSonar, max_robots)),
      pose_(capacity_of(role, Topic::kPose, max_robots)),
      goal_(capacity_of(role, Topic::kGoal, max_robots)),
      command_(capacity_of(role, Topic::kCommand, max_robots)),
      status_(capacity_of(role, Topic::kStatus, max_robots)),
      debug_(capacity_of(role, Topic::kDebug, max_robots)) {}

void Inbox::ring(std::size_t slot) noexcept {
  if (reply_through_ != nullptr) {
    reply_through_->ring_and_reply(sonar_bell_, slot);
  } else {
    (void)sonar_bell_.ring(slot, realtime::monotonic_now_ns());
  }
}

}  // namespace fuzzynav::server::transport
