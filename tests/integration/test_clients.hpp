#pragma once
// Test-owned DDS endpoints for the daemon's integration tests: a robot, an operator, sample
// makers on the test's monotonic clock, and a NOTIFY_SOCKET listener.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/transport/transport.hpp"
#include "tests/integration/daemon_fixture.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/sonar_ring.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::testing {

using namespace std::chrono_literals;  // NOLINT: test helpers only
using server::transport::CommandSample;
using server::transport::GoalSample;
using server::transport::PoseSample;
using server::transport::RobotState;
using server::transport::Role;
using server::transport::SonarSample;
using server::transport::StatusSample;
using server::transport::Topic;
using server::transport::Transport;

inline std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// A ring stamped by the sender's clock now.
inline SonarSample ring(const std::string& id, std::uint64_t seq, double range_m) {
  SonarSample s = sonar_ring(id, seq, range_m);
  s.stamp_ns = now_ns();
  return s;
}

inline PoseSample pose(const std::string& id, std::uint64_t seq) {
  PoseSample p;
  p.robot_id.assign(id);
  p.seq = seq;
  p.stamp_ns = now_ns();
  return p;
}

inline GoalSample goal(const std::string& id, double x_m, double y_m) {
  GoalSample g;
  g.robot_id.assign(id);
  g.seq = 1;
  g.goal = {x_m, y_m, 0.3, true};
  return g;
}

// A test-owned robot: publishes at 10 Hz from its own thread until told otherwise.
class FakeRobot {
 public:
  FakeRobot(int domain, std::string id) : id_(std::move(id)) {
    transport_ =
        server::transport::make_transport(client_options(Role::kRobot, domain, "it_robot_" + id_));
    transport_->start();
  }
  ~FakeRobot() { transport_->stop(); }
  bool wait_for_daemon() {
    return wait_until(
        [&] {
          return transport_->matched(Topic::kSonar) > 0 &&
                 transport_->matched(Topic::kCommand) > 0 && transport_->matched(Topic::kGoal) > 0;
        },
        15s);
  }
  // Each call is a new sample of a live sensor: the scan goes out with the next seq (the
  // daemon does not take in a sample repeating its stream's seq).
  void send(const SonarSample* scan, bool with_pose = true) {
    ++seq_;
    if (with_pose) {
      (void)transport_->outbox().publish(pose(id_, seq_));
    }
    if (scan != nullptr) {
      SonarSample s = *scan;
      s.seq = seq_;
      (void)transport_->outbox().publish(s);
    }
  }
  void send_ring(double range_m = 3.0) {
    const SonarSample s = ring(id_, seq_ + 1, range_m);
    send(&s);
  }
  void send_goal(double x_m, double y_m) {
    (void)transport_->outbox().publish(goal(id_, x_m, y_m));
  }
  const CommandSample* command() {
    const auto slot = transport_->inbox().robots().find(id_);
    return slot ? transport_->inbox().latest_command(*slot) : nullptr;
  }
  // Publishes valid inputs every 100 ms until a command in `state` arrives (bounded).
  bool drive_until(RobotState state, std::chrono::milliseconds timeout) {
    return wait_until(
        [&] {
          send_ring();
          std::this_thread::sleep_for(90ms);
          const CommandSample* c = command();
          return c != nullptr && c->state == state;
        },
        timeout);
  }
  Transport& transport() { return *transport_; }
  // The seq of the newest inputs sent.
  [[nodiscard]] std::uint64_t seq() const { return seq_; }

 private:
  std::string id_;
  std::unique_ptr<Transport> transport_;
  std::uint64_t seq_ = 0;
};

// A test-owned operator: reads fuzzynav/status.
// The robot finds `daemon`, gets a goal `goal_x_m` ahead and is planned on; call it inside
// ASSERT_NO_FATAL_FAILURE.
inline void drive_to_active(FakeRobot& robot, const ChildProcess& daemon, double goal_x_m = 5.0) {
  ASSERT_TRUE(robot.wait_for_daemon()) << daemon.err();
  robot.send_goal(goal_x_m, 0.0);
  ASSERT_TRUE(robot.drive_until(RobotState::kActive, 10s)) << daemon.err();
}

class Operator {
 public:
  explicit Operator(int domain) {
    transport_ =
        server::transport::make_transport(client_options(Role::kOperator, domain, "it_operator"));
    transport_->start();
  }
  ~Operator() { transport_->stop(); }
  // The newest status of `id` (copied), waiting up to `timeout` for one newer than `after_seq`.
  std::optional<StatusSample> status(const std::string& id, std::uint64_t after_seq = 0,
                                     std::chrono::milliseconds timeout = 3s) {
    std::optional<StatusSample> out;
    wait_until(
        [&] {
          const auto slot = transport_->inbox().robots().find(id);
          const StatusSample* s = slot ? transport_->inbox().latest_status(*slot) : nullptr;
          if (s != nullptr && s->seq > after_seq) {
            out = *s;
          }
          return out.has_value();
        },
        timeout);
    return out;
  }

 private:
  std::unique_ptr<Transport> transport_;
};

// sd_notify over a test-owned NOTIFY_SOCKET.
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path) : path_(path) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", path.c_str());
    ::unlink(path.c_str());
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      throw std::runtime_error("bind " + path);
    }
    timeval tv{0, 100'000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  ~NotifySocket() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  struct Message {
    std::int64_t at_ns;
    std::string text;
  };
  // Collects messages for `duration`.
  std::vector<Message> collect(std::chrono::milliseconds duration) const {
    std::vector<Message> out;
    const auto end = std::chrono::steady_clock::now() + duration;
    char buf[4096];
    while (std::chrono::steady_clock::now() < end) {
      const ssize_t n = recv(fd_, buf, sizeof(buf), 0);
      if (n > 0) {
        out.push_back({now_ns(), std::string(buf, static_cast<std::size_t>(n))});
      }
    }
    return out;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

// The newest "NAME N" figure of the daemon's STATUS= lines; -1 when none.
inline long status_figure(const std::vector<NotifySocket::Message>& messages,
                          const std::string& name) {
  // Plain string search rather than std::regex: GCC 12 with -fsanitize=address warns
  // (maybe-uninitialized, a false positive inside <regex>'s std::function) and warnings are
  // errors.
  long value = -1;
  const std::string key = name + " ";
  for (const auto& m : messages) {
    if (m.text.find("STATUS=") == std::string::npos) continue;
    for (std::size_t at = m.text.find(key); at != std::string::npos;
         at = m.text.find(key, at + 1)) {
      const std::size_t digits = at + key.size();
      if (digits < m.text.size() && m.text[digits] >= '0' && m.text[digits] <= '9') {
        value = std::stol(m.text.substr(digits));
        break;
      }
    }
  }
  return value;
}

}  // namespace fuzzynav::testing
