#include "sim_client/link/dds_link.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "server/transport/transport_config.hpp"

namespace fuzzynav::sim {

namespace transport = server::transport;
using transport::Topic;

namespace {

// How long an exchange waits for the command that echoes its scan: a little more than one
// period of the daemon's default 20 Hz loop. Past it, the newest command is used.
constexpr auto kEchoWait = std::chrono::milliseconds(70);
constexpr auto kPoll = std::chrono::microseconds(500);
constexpr std::int64_t kGoalRepeatNs = 250'000'000;

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

DdsLink::DdsLink(DdsLinkOptions options) : options_(std::move(options)) {
  if (options_.robot_id.empty() || options_.robot_id.size() > transport::RobotId::kCapacity) {
    throw std::runtime_error("dds link: robot id must have 1 to " +
                             std::to_string(transport::RobotId::kCapacity) + " characters");
  }
}

DdsLink::~DdsLink() {
  if (transport_) {
    transport_->stop();
  }
}

void DdsLink::start(const EpisodeSetup& setup) {
  if (!transport_) {
    // FUZZYNAV_DAEMON_CONFIG names the daemon's config when the caller gives none (tests run
    // each daemon on its own domain this way).
    const char* env = std::getenv("FUZZYNAV_DAEMON_CONFIG");  // NOLINT(concurrency-mt-unsafe)
    const std::string config =
        !options_.config_path.empty() ? options_.config_path : (env != nullptr ? env : "");
    transport::TransportOptions o =
        transport::load_transport_options(config, transport::Role::kRobot, options_.backend);
    o.participant_name = "fuzzynav_sim_" + options_.robot_id;
    // A robot identity may not publish goals: with --no-goal the goal writer it would be
    // refused is left out rather than failing the link.
    o.security.skip_denied_writers = !options_.publish_goal;
    // With DDS Security the robot's endpoints live in its own partition, which only its
    // identity's permissions grant (SecurityOptions::bind_robots).
    o.security.partition = options_.robot_id;
    // Every robot's commands arrive on the keyed command topic; the inbox admits only ours, so
    // a fleet on one domain cannot fill its few slots with other robots' ids first.
    o.share = transport::RobotShare::listed({options_.robot_id});
    o.max_robots = 4;
    if (o.profile == transport::Profile::kRos2) {
      // As a ROS 2 robot: its namespace is the robot id, Range per sonar or a LaserScan in,
      // Odometry and goal_pose out, Twist back.
      o.ros2.namespaces = {options_.robot_id};
      o.ros2.robot_sends_range = options_.sonar_ring;
    }
    transport_ = transport::make_transport(o);
    transport_->start();
    std::cerr << "fuzzynav-sim: dds link: " << o.backend << " on domain " << o.domain_id
              << ", robot " << options_.robot_id << (o.security.enabled ? ", secured" : "")
              << (o.profile == transport::Profile::kRos2 ? ", ROS 2 profile" : "") << '\n';
  }
  // The clock starts only once the daemon is there: its sonar/pose readers and command writer,
  // and its goal reader when we publish the goal.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(options_.discovery_timeout_s);
  auto discovered = [&] {
    return transport_->matched(Topic::kSonar) > 0 && transport_->matched(Topic::kPose) > 0 &&
           transport_->matched(Topic::kCommand) > 0 &&
           (!options_.publish_goal || transport_->matched(Topic::kGoal) > 0);
  };
  while (!discovered() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!discovered()) {
    throw std::runtime_error("dds link (" + transport_->options().backend +
                             "): no fuzzynavd discovered within " +
                             std::to_string(options_.discovery_timeout_s) + " s on domain " +
                             std::to_string(transport_->options().domain_id) + " (topics " +
                             (transport_->options().profile == transport::Profile::kRos2
                                  ? "rt/" + options_.robot_id
                                  : transport_->options().topic_prefix) +
                             "/*)");
  }
  goal_ = setup.goal;
  goal_acted_on_ = false;
  transport_->reset_command_arrivals();
  if (options_.publish_goal) {
    publish_goal(setup.goal, true);
  }
}

void DdsLink::publish_goal(const core::Goal& goal, bool active) {
  transport::GoalSample g;
  g.robot_id.assign(options_.robot_id);
  g.seq = ++goal_seq_;
  g.stamp_ns = monotonic_ns();
  g.goal = goal;
  g.goal.active = active;
  goal_published_ = transport_->outbox().publish(g) && active;
  goal_sent_ns_ = g.stamp_ns;
}

LinkCommand DdsLink::exchange(const SensorFrame& frame, const RobotSnapshot& robot,
                              const core::Goal& /*goal*/, std::int64_t /*sim_time_ns*/) {
  const std::int64_t now = monotonic_ns();
  ++seq_;
  scan_.robot_id.assign(options_.robot_id);
  scan_.seq = seq_;
  scan_.stamp_ns = now;
  const std::size_t n =
      frame.readings.size() < core::kMaxReadings ? frame.readings.size() : core::kMaxReadings;
  for (std::size_t i = 0; i < n; ++i) {
    scan_.readings[i] = frame.readings[i];
  }
  scan_.reading_count = static_cast<std::uint32_t>(n);
  scan_.received_count = static_cast<std::uint32_t>(n);
  transport::PoseSample pose;
  pose.robot_id.assign(options_.robot_id);
  pose.seq = seq_;
  pose.stamp_ns = now;
  pose.pose = robot.pose;
  pose.linear_mps = robot.linear_mps;
  pose.angular_radps = robot.angular_radps;
  (void)transport_->outbox().publish(
      pose);  // pose first: the daemon plans on a scan with a fresh pose
  (void)transport_->outbox().publish(scan_);

  // fuzzynav's commands echo the scan they answer; a ROS Twist echoes nothing, so there the
  // first command received after this scan left counts as its answer.
  const bool echoes = transport_->options().profile == transport::Profile::kFuzzynav;
  const auto echo_deadline = std::chrono::steady_clock::now() + kEchoWait;
  while (std::chrono::steady_clock::now() < echo_deadline) {
    const auto slot = transport_->inbox().robots().find(options_.robot_id);
    const transport::CommandSample* c = slot ? transport_->inbox().latest_command(*slot) : nullptr;
    if (c != nullptr && (echoes ? c->sonar_seq >= seq_ : c->receive_ns > now)) {
      break;
    }
    std::this_thread::sleep_for(kPoll);
  }
  return newest_command(monotonic_ns());
}

LinkCommand DdsLink::newest_command(std::int64_t now_ns) {
  LinkCommand out = newest_received(now_ns);
  if (transport_->options().profile == transport::Profile::kRos2 && options_.publish_goal &&
      !goal_acted_on_) {
    goal_acted_on_ =
        out.received && (out.command.linear_mps != 0.0 || out.command.angular_radps != 0.0);
    if (!goal_acted_on_ && now_ns - goal_sent_ns_ > kGoalRepeatNs) {
      publish_goal(goal_, true);
    }
  }
  return out;
}

LinkCommand DdsLink::newest_received(std::int64_t now_ns) {
  LinkCommand out;
  const auto slot = transport_->inbox().robots().find(options_.robot_id);
  const transport::CommandSample* c = slot ? transport_->inbox().latest_command(*slot) : nullptr;
  const auto timeout_ns = static_cast<std::int64_t>(options_.command_timeout_s * 1e9);
  if (c == nullptr || now_ns - c->receive_ns > timeout_ns) {
    return out;  // nothing (recent) arrived: received = false, the loop applies a stop
  }
  out.command = c->command;
  out.status = c->planner_status;
  out.mode = c->safe_stop ? core::PlannerMode::kStopped : core::PlannerMode::kGoalSeeking;
  out.received = true;
  return out;
}

std::optional<CommandStream> DdsLink::command_stream() const noexcept {
  if (!transport_) {
    return std::nullopt;
  }
  const transport::CommandArrivals a = transport_->command_arrivals();
  // The gap still open counts too: a robot whose daemons all died has one long gap.
  const std::int64_t open_since = a.last_ns > 0 ? a.last_ns : a.since_ns;
  const std::int64_t longest = std::max(a.longest_gap_ns, monotonic_ns() - open_since);
  return CommandStream{static_cast<double>(longest) * 1e-9, static_cast<std::uint32_t>(a.stale)};
}

void DdsLink::finish() noexcept {
  if (const auto stream = command_stream()) {
    std::cerr << "fuzzynav-sim: dds link: " << transport_->command_arrivals().received
              << " commands received, longest gap " << stream->longest_gap_s * 1e3 << " ms, "
              << stream->stale_stops << " stale stops\n";
  }
  if (transport_ && goal_published_) {
    publish_goal(goal_, false);
    // Let the reliable cancel leave before a next episode (or exit) tears things down.
    for (int i = 0; i < 100 && !transport_->outbox().empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

std::unique_ptr<PlannerLink> make_dds_link(const DdsLinkOptions& options) {
  return std::make_unique<DdsLink>(options);
}

}  // namespace fuzzynav::sim
