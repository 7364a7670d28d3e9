#pragma once
// A Transport without DDS for unit tests: the test delivers samples (as a listener thread
// would) and drains the outbox synchronously into fixed arrays (no allocation).
#include <array>
#include <cstddef>

#include "server/transport/transport.hpp"

namespace fuzzynav::server::testing {

class FakeTransport final : public transport::Transport {
 public:
  explicit FakeTransport(std::size_t max_robots = 4) : Transport(make_options(max_robots)) {}

  void start() override {}
  void stop() noexcept override {}
  [[nodiscard]] std::string_view backend_name() const noexcept override { return "fake"; }
  [[nodiscard]] std::size_t matched(transport::Topic /*topic*/) const noexcept override {
    return 1;
  }

  template <class Sample>
  static auto copy_of(const Sample& s, std::int64_t receive_ns) {
    return [&s, receive_ns](Sample& out) {
      out = s;
      out.receive_ns = receive_ns;
      return true;
    };
  }

  // Deliver as a DDS listener would, received at `receive_ns` of the test's clock.
  void send(const transport::SonarSample& s, std::int64_t receive_ns) {
    deliver_sonar(s.robot_id.view(), copy_of(s, receive_ns));
  }
  void send(const transport::PoseSample& s, std::int64_t receive_ns) {
    deliver_pose(s.robot_id.view(), copy_of(s, receive_ns));
  }
  void send(const transport::GoalSample& s, std::int64_t receive_ns) {
    deliver_goal(s.robot_id.view(), copy_of(s, receive_ns));
  }

  // Writes everything queued into last_command / last_status.
  void drain() { (void)drain_outbox(); }

  std::array<transport::CommandSample, 8> last_command{};
  std::array<std::size_t, 8> command_count{};
  std::array<transport::StatusSample, 8> last_status{};
  std::array<std::size_t, 8> status_count{};

 protected:
  bool write(const transport::SonarSample& /*s*/) override { return true; }
  bool write(const transport::PoseSample& /*s*/) override { return true; }
  bool write(const transport::GoalSample& /*s*/) override { return true; }
  bool write(const transport::CommandSample& s) override {
    const auto slot = robots().find(s.robot_id.view()).value_or(7);
    last_command[slot] = s;
    ++command_count[slot];
    return true;
  }
  bool write(const transport::StatusSample& s) override {
    const auto slot = robots().find(s.robot_id.view()).value_or(7);
    last_status[slot] = s;
    ++status_count[slot];
    return true;
  }

 private:
  static transport::TransportOptions make_options(std::size_t max_robots) {
    transport::TransportOptions o;
    o.backend = "fake";
    o.role = transport::Role::kService;
    o.max_robots = max_robots;
    return o;
  }
};

}  // namespace fuzzynav::server::testing
