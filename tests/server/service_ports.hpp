#pragma once
// The service's real ports without DDS, for driving the control loop in tests: the test
// delivers samples into the inbox (as a listener thread would) and drains the outbox
// synchronously into fixed arrays by robot slot (no allocation).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "server/realtime/counters.hpp"
#include "server/transport/inbox.hpp"
#include "server/transport/outbox.hpp"

namespace fuzzynav::server::testing {

// Records what the outbox writes: the newest command, status and debug sample of each robot
// slot (slot 7: an unknown robot).
class RecordingWriter final : public transport::OutboxWriter {
 public:
  explicit RecordingWriter(const realtime::RobotDirectory& robots) : robots_(robots) {}

  bool write(const transport::SonarSample& /*s*/) override { return true; }
  bool write(const transport::PoseSample& /*s*/) override { return true; }
  bool write(const transport::GoalSample& /*s*/) override { return true; }
  bool write(const transport::CommandSample& s) override {
    const std::size_t slot = slot_of(s.robot_id.view());
    last_command[slot] = s;
    ++command_count[slot];
    return true;
  }
  bool write(const transport::StatusSample& s) override {
    const std::size_t slot = slot_of(s.robot_id.view());
    last_status[slot] = s;
    ++status_count[slot];
    return true;
  }
  bool write(const transport::DebugSample& s) override {
    const std::size_t slot = slot_of(s.robot_id.view());
    (*last_debug)[slot] = s;
    ++debug_count[slot];
    ++debug_total;
    return true;
  }

  std::array<transport::CommandSample, 8> last_command{};
  std::array<std::size_t, 8> command_count{};
  std::array<transport::StatusSample, 8> last_status{};
  std::array<std::size_t, 8> status_count{};
  // 17 kB each: on the heap, since tests keep their ports on the stack.
  std::unique_ptr<std::array<transport::DebugSample, 8>> last_debug =
      std::make_unique<std::array<transport::DebugSample, 8>>();
  std::array<std::size_t, 8> debug_count{};
  std::size_t debug_total = 0;

 private:
  [[nodiscard]] std::size_t slot_of(std::string_view id) const {
    const auto slot = robots_.find(id);
    return slot && *slot < 7 ? *slot : 7;
  }
  const realtime::RobotDirectory& robots_;
};

struct ServicePorts {
  explicit ServicePorts(std::size_t max_robots = 4)
      : inbox(transport::Role::kService, max_robots, counters),
        outbox(options(max_robots), counters),
        writer(inbox.robots()) {}

  // Delivered as a DDS listener would, received at `receive_ns` of the test's clock.
  template <class Sample>
  void send(const Sample& s, std::int64_t receive_ns) {
    (void)inbox.deliver<Sample>(s.robot_id.view(), [&s, receive_ns](Sample& out) {
      out = s;
      out.receive_ns = receive_ns;
      return true;
    });
  }
  // The publisher thread's work: everything queued into writer.
  void drain() { (void)outbox.drain(writer); }

  realtime::Counters<transport::EventCounters> counters;
  transport::Inbox inbox;
  transport::Outbox outbox;
  RecordingWriter writer;

 private:
  static transport::OutboxOptions options(std::size_t max_robots) {
    transport::OutboxOptions o;
    o.role = transport::Role::kService;
    o.max_robots = max_robots;
    return o;
  }
};

}  // namespace fuzzynav::server::testing
