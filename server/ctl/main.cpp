// fuzzynav-ctl — the operator's tool.
//   fuzzynav-ctl [--config FILE] [--backend B] goal ROBOT X Y [--tolerance M] [--clear]
//                [--ack-timeout S] [--no-wait]
//   fuzzynav-ctl [--config FILE] [--backend B] status [ROBOT] [--json] [--watch] [--timeout S]
// A goal counts as sent once a daemon's status for the robot echoes it (its seq and stamp);
// status shows one row per robot and daemon, and which daemon owns the robot's commands under
// a hot standby (server/README "Hot standby").
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "server/transport/samples.hpp"
#include "server/transport/transport.hpp"
#include "server/transport/transport_config.hpp"

namespace {

using namespace fuzzynav::server::transport;  // NOLINT: a small tool
using Clock = std::chrono::steady_clock;

constexpr int kExitUsage = 64;
constexpr int kExitUnavailable = 69;
constexpr int kExitNotAcknowledged = 75;  // EX_TEMPFAIL: the goal went out, no daemon echoed it
// A daemon whose status is older than this is not counted as live (status_rate_hz 2 sends one
// each 0.5 s; three missed ones).
constexpr auto kStatusLive = std::chrono::milliseconds(1500);
// The tool polls the latest status this often: two daemons' statuses of one robot share its
// slot, so a fast poll sees each of them.
constexpr auto kStatusPoll = std::chrono::milliseconds(5);
std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int /*sig*/) {
  g_interrupted.store(true);
}  // a flag, nothing more

std::string json_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
    }
    if (static_cast<unsigned char>(c) >= 0x20) {
      out += c;
    }
  }
  return out;
}

// `owner`: this daemon's role for the robot (ownership_role()).
std::string to_json(const StatusSample& s, std::string_view owner) {
  char buf[2560];
  std::snprintf(
      buf, sizeof(buf),
      "{\"robot_id\":\"%s\",\"seq\":%llu,\"state\":\"%s\",\"planner_status\":\"%s\",\"planner_"
      "mode\":\"%s\","
      "\"goal_active\":%s,\"goal_distance_m\":%.3f,\"sonar_stale\":%s,\"pose_stale\":%s,"
      "\"cycles\":%llu,\"overruns\":%llu,\"skipped_slots\":%llu,\"invalid_samples\":%llu,"
      "\"stale_events\":%llu,\"deadline_missed\":%llu,\"liveliness_lost\":%llu,\"commands\":%llu,"
      "\"records_dropped\":%llu,"
      "\"compute_us\":{\"p50\":%.1f,\"p99\":%.1f,\"max\":%.1f},"
      "\"lateness_us\":{\"p50\":%.1f,\"p99\":%.1f,\"max\":%.1f},"
      "\"latency_us\":{\"p50\":%.1f,\"p99\":%.1f,\"max\":%.1f},\"last_error\":\"%s\","
      "\"service_name\":\"%s\",\"ownership_strength\":%d,\"owner\":\"%s\","
      "\"goal_seq\":%llu,\"goal_stamp_ns\":%lld,\"goal_x_m\":%.3f,\"goal_y_m\":%.3f}",
      json_escape(s.robot_id.view()).c_str(), static_cast<unsigned long long>(s.seq),
      json_escape(s.state.view()).c_str(), json_escape(s.planner_status.view()).c_str(),
      json_escape(s.planner_mode.view()).c_str(), s.goal_active ? "true" : "false",
      s.goal_distance_m, s.sonar_stale ? "true" : "false", s.pose_stale ? "true" : "false",
      static_cast<unsigned long long>(s.cycles), static_cast<unsigned long long>(s.overruns),
      static_cast<unsigned long long>(s.skipped_slots),
      static_cast<unsigned long long>(s.invalid_samples),
      static_cast<unsigned long long>(s.stale_events),
      static_cast<unsigned long long>(s.deadline_missed),
      static_cast<unsigned long long>(s.liveliness_lost),
      static_cast<unsigned long long>(s.commands),
      static_cast<unsigned long long>(s.records_dropped), s.compute.p50_us, s.compute.p99_us,
      s.compute.max_us, s.lateness.p50_us, s.lateness.p99_us, s.lateness.max_us, s.latency.p50_us,
      s.latency.p99_us, s.latency.max_us, json_escape(s.last_error.view()).c_str(),
      json_escape(s.service_name.view()).c_str(), static_cast<int>(s.ownership_strength),
      json_escape(owner).c_str(), static_cast<unsigned long long>(s.goal_seq),
      static_cast<long long>(s.goal_stamp_ns), s.goal_x_m, s.goal_y_m);
  return buf;
}

void print_table_header() {
  std::printf("%-16s %-14s %-14s %-10s %8s %10s %8s %8s %8s %10s %-16s %8s %-8s %s\n", "ROBOT",
              "STATE", "PLANNER", "MODE", "GOAL_M", "CYCLES", "OVERRUN", "INVALID", "STALE",
              "P99_US", "DAEMON", "STRENGTH", "COMMANDS", "LAST_ERROR");
}

void print_row(const StatusSample& s, std::string_view owner) {
  std::printf("%-16s %-14s %-14s %-10s %8.2f %10llu %8llu %8llu %8llu %10.1f %-16s %8d %-8.*s %s\n",
              s.robot_id.c_str(), s.state.c_str(), s.planner_status.c_str(), s.planner_mode.c_str(),
              s.goal_active ? s.goal_distance_m : 0.0, static_cast<unsigned long long>(s.cycles),
              static_cast<unsigned long long>(s.overruns),
              static_cast<unsigned long long>(s.invalid_samples),
              static_cast<unsigned long long>(s.stale_events), s.compute.p99_us,
              s.service_name.empty() ? "-" : s.service_name.c_str(),
              static_cast<int>(s.ownership_strength), static_cast<int>(owner.size()), owner.data(),
              s.last_error.c_str());
}

// The statuses of one robot by daemon (service_name), with when each was last seen.
struct Heard {
  StatusSample status;
  Clock::time_point at;
};
using RobotDaemons = std::map<std::string, Heard>;

// Which daemon's commands the robot follows, as DDS decides it under EXCLUSIVE ownership: the
// strongest live writer. "owner" or "standby" for a daemon with a strength (equal strengths:
// "tie", DDS picks by GUID), "shared" without one, "silent" when its status stopped.
std::string_view ownership_role(const RobotDaemons& daemons, const std::string& name,
                                Clock::time_point now) {
  const Heard& me = daemons.at(name);
  if (now - me.at > kStatusLive) {
    return "silent";
  }
  if (me.status.ownership_strength <= 0) {
    return "shared";
  }
  bool tie = false;
  for (const auto& [other, h] : daemons) {
    if (other == name || now - h.at > kStatusLive) {
      continue;
    }
    if (h.status.ownership_strength > me.status.ownership_strength) {
      return "standby";
    }
    tie = tie || h.status.ownership_strength == me.status.ownership_strength;
  }
  return tie ? "tie" : "owner";
}

// Waits until a status of `robot` echoes goal g (its seq and stamp), then lingers one status
// period for the other daemons of a hot standby; prints who acknowledged it.
bool wait_acknowledged(Transport& t, const GoalSample& g, double ack_timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(ack_timeout_s);
  std::map<std::string, std::int32_t> acked;  // daemon -> strength
  std::optional<Clock::time_point> first;
  while (!g_interrupted.load() && Clock::now() < deadline &&
         (!first || Clock::now() - *first < std::chrono::milliseconds(600))) {
    const auto slot = t.inbox().robots().find(g.robot_id.view());
    const StatusSample* s = slot ? t.inbox().latest_status(*slot) : nullptr;
    if (s != nullptr && s->robot_id == g.robot_id && s->goal_seq == g.seq &&
        s->goal_stamp_ns == g.stamp_ns) {
      acked.emplace(std::string(s->service_name.view()), s->ownership_strength);
      if (!first) {
        first = Clock::now();
      }
    }
    std::this_thread::sleep_for(kStatusPoll);
  }
  if (acked.empty()) {
    return false;
  }
  std::cout << "acknowledged by";
  const char* sep = " ";
  for (const auto& [name, strength] : acked) {
    std::cout << sep << (name.empty() ? "fuzzynavd" : name);
    if (strength > 0) {
      std::cout << " (strength " << strength << ")";
    }
    sep = ", ";
  }
  std::cout << "\n";
  return true;
}

// An operator has endpoints of its own only for the robots its config lists: the ROS 2
// profile's namespaces, and with the per-robot binding the robots its identity is bound to.
// Empty when `robot` is one of them (or none is named, or none are listed), else why not.
std::string unlisted_robot_problem(const Transport& t, const std::string& robot) {
  const TransportOptions& o = t.options();
  const bool ros2 = o.profile == Profile::kRos2;
  if (robot.empty() || (!ros2 && !robot_binding(o.security))) {
    return {};
  }
  const auto& robots = ros2 ? o.ros2.namespaces : o.security.robots;
  if (std::find(robots.begin(), robots.end(), robot) != robots.end()) {
    return {};
  }
  if (ros2) {
    return "robot '" + robot + "' is not a namespace of the config's dds.ros2.namespaces";
  }
  std::string listed;
  for (const std::string& id : robots) {
    listed += (listed.empty() ? "" : ", ") + id;
  }
  return "robot '" + robot +
         "' is not one of this operator's robots (dds.security.robots: " + listed +
         "); its identity's permissions grant only their partitions";
}

int run_goal(Transport& t, const std::string& robot, double x_m, double y_m, double tolerance_m,
             bool clear, double timeout_s, double ack_timeout_s, bool wait) {
  if (const std::string problem = unlisted_robot_problem(t, robot); !problem.empty()) {
    std::cerr << "fuzzynav-ctl: " << problem << "\n";
    return kExitUsage;
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  // The robot's own goal writer (the binding, the ROS 2 profile), else the shared one.
  while (t.matched(Topic::kGoal, robot) == 0 && Clock::now() < deadline && !g_interrupted.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (t.matched(Topic::kGoal, robot) == 0) {
    std::cerr << "fuzzynav-ctl: no fuzzynavd found on " << t.topic_name(Topic::kGoal) << " within "
              << timeout_s << " s (domain " << t.options().domain_id << ")\n";
    return kExitUnavailable;
  }
  if (t.options().profile == Profile::kRos2 && wait) {
    // /diagnostics carries no goal echo: the goal is sent unacknowledged.
    std::cerr << "fuzzynav-ctl: the ROS 2 profile's diagnostics echo no goal: not waiting for "
                 "an acknowledgement\n";
    wait = false;
  }
  GoalSample g;
  g.robot_id.assign(robot);
  g.seq = static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
  g.stamp_ns = static_cast<std::int64_t>(g.seq);
  g.goal = {x_m, y_m, tolerance_m, !clear};
  if (!t.outbox().publish(g)) {
    std::cerr << "fuzzynav-ctl: could not queue the goal\n";
    return 1;
  }
  if (clear) {
    std::cout << "goal of " << robot << " cleared\n";
  } else {
    std::cout << "goal of " << robot << ": (" << x_m << ", " << y_m << ") m, tolerance "
              << tolerance_m << " m\n";
  }
  std::cout.flush();
  if (wait && !wait_acknowledged(t, g, ack_timeout_s)) {
    if (g_interrupted.load()) {
      std::cerr << "fuzzynav-ctl: interrupted before the goal of " << robot
                << " was acknowledged\n";
    } else {
      std::cerr << "fuzzynav-ctl: goal of " << robot << " not acknowledged within " << ack_timeout_s
                << " s: no status on " << t.topic_name(Topic::kStatus) << " echoes it (is " << robot
                << " served by a running fuzzynavd, and the goal valid? --ack-timeout S waits "
                   "longer)\n";
    }
    t.stop();
    return kExitNotAcknowledged;
  }
  // stop() flushes the outbox and waits for the reliable goal to be acknowledged by DDS.
  t.stop();
  return 0;
}

int run_status(Transport& t, const std::string& robot, bool json, bool watch, double timeout_s) {
  // (/diagnostics of the ROS 2 profile carries every robot's status, listed or not.)
  if (const std::string problem =
          t.options().profile == Profile::kRos2 ? std::string() : unlisted_robot_problem(t, robot);
      !problem.empty()) {
    std::cerr << "fuzzynav-ctl: " << problem << "\n";
    return kExitUsage;
  }
  const auto first_deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  bool any = false;
  bool header = false;
  std::optional<Clock::time_point> any_since;
  // Per robot id, per daemon: the newest status and when it came.
  std::map<std::string, RobotDaemons> heard;
  auto print = [&](const std::string& id, const std::string& daemon, Clock::time_point now) {
    const Heard& h = heard.at(id).at(daemon);
    const std::string_view role = ownership_role(heard.at(id), daemon, now);
    if (json) {
      std::printf("%s\n", to_json(h.status, role).c_str());
    } else {
      if (!header) {
        print_table_header();
        header = true;
      }
      print_row(h.status, role);
    }
  };
  while (!g_interrupted.load()) {
    bool round = false;
    const auto now = Clock::now();
    for (std::size_t slot = 0; slot < t.inbox().robots().size(); ++slot) {
      if (!t.inbox().robots().live(slot) ||
          (!robot.empty() && t.inbox().robots().id(slot).view() != robot)) {
        continue;
      }
      const StatusSample* s = t.inbox().latest_status(slot);
      if (s == nullptr) {
        continue;
      }
      const std::string id(s->robot_id.view());
      const std::string daemon(s->service_name.view());
      Heard& h = heard[id][daemon];
      if (h.status.seq == s->seq && h.status.stamp_ns == s->stamp_ns) {
        continue;
      }
      h = {*s, now};
      round = true;
      // --watch shows every new status; one-shot mode prints each robot and daemon once, below.
      if (watch) {
        print(id, daemon, now);
      }
    }
    if (round) {
      any = true;
      std::fflush(stdout);
    }
    if (round && !any_since.has_value()) {
      any_since = now;
    }
    // One-shot: after the first status, one more status period collects the rest of a fleet
    // and every daemon of a hot standby.
    if (!watch && any_since && now - *any_since > std::chrono::milliseconds(600)) {
      for (const auto& [id, daemons] : heard) {
        for (const auto& entry : daemons) {
          print(id, entry.first, now);
        }
      }
      std::fflush(stdout);
      break;
    }
    if (!any && now > first_deadline) {
      std::cerr << "fuzzynav-ctl: no status" << (robot.empty() ? "" : " for " + robot) << " within "
                << timeout_s << " s on " << t.topic_name(Topic::kStatus) << " (domain "
                << t.options().domain_id << ")\n";
      return kExitUnavailable;
    }
    std::this_thread::sleep_for(kStatusPoll);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fuzzynav-ctl: goals and status of fuzzynavd robots"};
  app.require_subcommand(1);
  app.fallthrough();  // global options may follow the subcommand: status --backend cyclonedds
  std::string config_path;
  std::string backend;
  double timeout_s = 5.0;
  app.add_option("--config", config_path,
                 "fuzzynavd.yaml whose dds section to use (default: installed, then source)");
  app.add_option("--backend", backend, "fastdds or cyclonedds (default: the config's)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--timeout", timeout_s, "seconds to wait for the service")
      ->check(CLI::PositiveNumber);

  auto* goal = app.add_subcommand("goal", "send a goal to one robot");
  std::string goal_robot;
  double x_m = 0.0;
  double y_m = 0.0;
  double tolerance_m = 0.5;
  bool clear = false;
  goal->add_option("ROBOT", goal_robot, "robot id")->required();
  goal->add_option("X", x_m, "goal x in the world frame [m]")->required();
  goal->add_option("Y", y_m, "goal y in the world frame [m]")->required();
  goal->add_option("--tolerance", tolerance_m, "reached within this distance [m]")
      ->check(CLI::PositiveNumber);
  goal->add_flag("--clear", clear, "cancel the robot's goal (it stops)");
  double ack_timeout_s = 5.0;
  bool no_wait = false;
  goal->add_option("--ack-timeout", ack_timeout_s,
                   "seconds to wait for the robot's status to echo the goal (else exit 75)")
      ->check(CLI::PositiveNumber);
  goal->add_flag("--no-wait", no_wait, "send the goal and exit without waiting for the echo");

  auto* status = app.add_subcommand("status", "show the service's status per robot");
  std::string status_robot;
  bool json = false;
  bool watch = false;
  status->add_option("ROBOT", status_robot, "only this robot");
  status->add_flag("--json", json, "one JSON object per status");
  status->add_flag("--watch", watch, "keep printing until interrupted");
  CLI11_PARSE(app, argc, argv);

  ::signal(SIGINT, on_interrupt);
  ::signal(SIGTERM, on_interrupt);
  try {
    const Role role = Role::kOperator;
    TransportOptions options = load_transport_options(config_path, role, backend);
    auto transport = make_transport(options);
    transport->start();
    int rc = 0;
    if (goal->parsed()) {
      rc = run_goal(*transport, goal_robot, x_m, y_m, tolerance_m, clear, timeout_s, ack_timeout_s,
                    !no_wait);
    } else {
      rc = run_status(*transport, status_robot, json, watch, timeout_s);
    }
    transport->stop();
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "fuzzynav-ctl: " << e.what() << "\n";
    return 78;
  }
}
