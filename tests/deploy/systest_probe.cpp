// fuzzynav-systest-probe — the system test's eyes on fuzzynav/cmd (tests/deploy/system_test.sh).
//   fuzzynav-systest-probe now
//       prints CLOCK_MONOTONIC in ns (the clock of the probe's log and of journald's
//       monotonic timestamps: one clock for the test, the container and the service).
//   fuzzynav-systest-probe syscheck [--priority P]
//       run under a copy of the unit's sandbox: prints what the kernel answers to the calls the
//       daemon's real-time setup makes, one `name result` line each (result `ok` or an errno
//       name): sched_setscheduler and mlockall with invalid arguments (EINVAL: the system-call
//       filter let them through; its own answer is EPERM), SCHED_FIFO at P and mlockall for
//       real, the RLIMIT_RTPRIO / RLIMIT_MEMLOCK the process got, socket() per address family
//       and a writable+executable mapping.
//   fuzzynav-systest-probe watch --config FILE --robot ID --out LOG [--duration S]
//       [--drive X Y]
//       appends one line per new command for robot ID to LOG until SIGTERM/SIGINT or S seconds:
//         <monotonic_ns> <seq> <state> <safe_stop 0|1> <linear_mps> <angular_radps>
//       With --drive it is that robot too: at 10 Hz it publishes a pose at the origin (heading
//       0), a free sweep of 16 beams (nothing within reach) and a goal at (X, Y), so the service's
//       command depends only on the goal rules.
// It is a robot-role DDS client on the dds: section of FILE, exactly as fuzzynav-sim is.
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "server/transport/samples.hpp"
#include "server/transport/transport.hpp"
#include "server/transport/transport_config.hpp"
#include "sim_client/sensor/range_sensor.hpp"

namespace {

using namespace fuzzynav::server::transport;  // NOLINT: a small test tool

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int /*sig*/) {
  g_stop.store(true);
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// A sweep that sees nothing within reach, from the simulator's beam layout (16 beams around).
SonarSample free_sweep(const std::string& id, std::uint64_t seq) {
  static const fuzzynav::sim::SensorLayout layout =
      fuzzynav::sim::make_beam_ring("free16", 16, 2.0 * M_PI);
  SonarSample s;
  s.robot_id.assign(id);
  s.seq = seq;
  s.stamp_ns = monotonic_ns();
  s.reading_count = static_cast<std::uint32_t>(layout.sensors.size());
  s.received_count = s.reading_count;
  for (std::size_t i = 0; i < layout.sensors.size(); ++i) {
    const fuzzynav::sim::SensorSpec& spec = layout.sensors[i];
    s.readings[i] = {
        spec.bearing_rad,   spec.mount_x_m,     spec.mount_y_m,        layout.max_range_m,
        layout.min_range_m, layout.max_range_m, layout.cone_width_rad, true};
  }
  return s;
}

const char* errno_name(int e) {
  switch (e) {
    case EPERM:
      return "EPERM";
    case EINVAL:
      return "EINVAL";
    case EACCES:
      return "EACCES";
    case ENOMEM:
      return "ENOMEM";
    case EAFNOSUPPORT:
      return "EAFNOSUPPORT";
    case ENOSYS:
      return "ENOSYS";
    default:
      return "other";
  }
}

void report(const char* name, int rc) {
  std::printf("%s %s\n", name, rc == 0 ? "ok" : errno_name(errno));
}

std::string limit_text(int resource) {
  rlimit r{};
  getrlimit(resource, &r);
  auto one = [](rlim_t v) {
    return v == RLIM_INFINITY ? std::string("infinity") : std::to_string(v);
  };
  return one(r.rlim_cur) + " " + one(r.rlim_max);
}

int syscheck(int priority) {
  sched_param zero{};
  zero.sched_priority = 0;  // invalid for SCHED_FIFO: EINVAL once past the filter
  report("filter.sched_setscheduler", sched_setscheduler(0, SCHED_FIFO, &zero));
  report("filter.mlockall", mlockall(0));  // no flags: EINVAL once past the filter
  rlimit r{};
  getrlimit(RLIMIT_RTPRIO, &r);
  report("filter.setrlimit", setrlimit(RLIMIT_RTPRIO, &r));
  std::printf("rlimit.rtprio %s\n", limit_text(RLIMIT_RTPRIO).c_str());
  std::printf("rlimit.memlock %s\n", limit_text(RLIMIT_MEMLOCK).c_str());
  sched_param p{};
  p.sched_priority = priority;
  report("sched_fifo", sched_setscheduler(0, SCHED_FIFO, &p));
  report("mlockall", mlockall(MCL_CURRENT | MCL_FUTURE));
  const std::pair<const char*, int> families[] = {{"socket.inet", AF_INET},
                                                  {"socket.inet6", AF_INET6},
                                                  {"socket.unix", AF_UNIX},
                                                  {"socket.netlink", AF_NETLINK},
                                                  {"socket.packet", AF_PACKET}};
  for (const auto& [name, family] : families) {
    const int type = family == AF_PACKET || family == AF_NETLINK ? SOCK_RAW : SOCK_DGRAM;
    const int fd = socket(family, type, 0);
    report(name, fd >= 0 ? 0 : -1);
    if (fd >= 0) {
      close(fd);
    }
  }
  void* m =
      mmap(nullptr, 4096, PROT_READ | PROT_WRITE | PROT_EXEC, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  report("mmap.wx", m == MAP_FAILED ? -1 : 0);
  std::fflush(stdout);
  return 0;
}

int watch(const std::string& config, const std::string& robot, const std::string& out,
          double duration_s, bool drive, double goal_x, double goal_y) {
  TransportOptions options = load_transport_options(config, Role::kRobot);
  options.participant_name = "fuzzynav-systest-probe";
  auto transport = make_transport(options);
  transport->start();
  std::FILE* log = std::fopen(out.c_str(), "a");
  if (log == nullptr) {
    std::cerr << "fuzzynav-systest-probe: cannot open " << out << "\n";
    return 1;
  }
  const std::int64_t end_ns =
      duration_s > 0 ? monotonic_ns() + static_cast<std::int64_t>(duration_s * 1e9) : INT64_MAX;
  std::uint64_t last_seq = 0;
  std::uint64_t seq = 0;
  std::int64_t next_send_ns = 0;
  std::int64_t next_goal_ns = 0;
  while (!g_stop.load() && monotonic_ns() < end_ns) {
    const std::int64_t now = monotonic_ns();
    if (drive && now >= next_send_ns) {
      ++seq;
      PoseSample p;
      p.robot_id.assign(robot);
      p.seq = seq;
      p.stamp_ns = now;
      (void)transport->outbox().publish(p);
      (void)transport->outbox().publish(free_sweep(robot, seq));
      next_send_ns = now + 100'000'000;
    }
    // The goal is reliable and transient local: re-sent every 2 s, so a restarted service that
    // has not matched the writer yet still gets it.
    if (drive && now >= next_goal_ns && transport->matched(Topic::kGoal) > 0) {
      GoalSample g;
      g.robot_id.assign(robot);
      g.seq = 1;
      g.stamp_ns = now;
      g.goal = {goal_x, goal_y, 0.3, true};
      (void)transport->outbox().publish(g);
      next_goal_ns = now + 2'000'000'000;
    }
    if (const auto slot = transport->inbox().robots().find(robot)) {
      if (const CommandSample* c = transport->inbox().latest_command(*slot);
          c != nullptr && c->seq != last_seq) {
        last_seq = c->seq;
        std::fprintf(log, "%lld %llu %s %d %.4f %.4f\n", static_cast<long long>(monotonic_ns()),
                     static_cast<unsigned long long>(c->seq),
                     std::string(to_string(c->state)).c_str(), c->safe_stop ? 1 : 0,
                     c->command.linear_mps, c->command.angular_radps);
        std::fflush(log);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::fclose(log);
  transport->stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fuzzynav system test probe"};
  app.require_subcommand(1);
  app.add_subcommand("now", "print CLOCK_MONOTONIC in ns");
  auto* sc =
      app.add_subcommand("syscheck", "the real-time and sandbox calls, as the kernel answers them");
  int priority = 50;
  sc->add_option("--priority", priority, "SCHED_FIFO priority to ask for")
      ->check(CLI::Range(1, 99));
  auto* w = app.add_subcommand("watch", "log the commands of one robot");
  std::string config;
  std::string robot;
  std::string out;
  double duration_s = 0.0;
  std::vector<double> drive;
  w->add_option("--config", config, "fuzzynavd.yaml whose dds section to use")->required();
  w->add_option("--robot", robot, "robot id")->required();
  w->add_option("--out", out, "log file (appended)")->required();
  w->add_option("--duration", duration_s, "seconds (0: until SIGTERM)");
  w->add_option("--drive", drive, "be the robot, at the origin, with a goal at X Y")->expected(2);
  CLI11_PARSE(app, argc, argv);
  if (app.got_subcommand("now")) {
    std::printf("%lld\n", static_cast<long long>(monotonic_ns()));
    return 0;
  }
  if (app.got_subcommand("syscheck")) {
    return syscheck(priority);
  }
  ::signal(SIGTERM, on_signal);
  ::signal(SIGINT, on_signal);
  try {
    const bool driving = drive.size() == 2;
    return watch(config, robot, out, duration_s, driving, driving ? drive[0] : 0.0,
                 driving ? drive[1] : 0.0);
  } catch (const std::exception& e) {
    std::cerr << "fuzzynav-systest-probe: " << e.what() << "\n";
    return 78;
  }
}
