// A secured closed loop with the real programs, each with its own identity: fuzzynavd
// (fuzzynavd, serving robot1 and robot2 with the per-robot binding), fuzzynav-ctl goal
// (operator) and two fuzzynav-sim --no-goal at once (robot1 and robot2, whose permissions forbid
// goals and grant each only its own partition). Meanwhile two intruders in this process (no
// security; a genuine certificate with self-signed permissions) publish a goal for robot1 far
// behind it and sonar for a robot "victim": the episode still reaches the world's goal (no intruder
// goal reached the planner) and the daemon never hears of "victim".
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/security/secure_fixture.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::testing {
namespace {

using namespace std::chrono_literals;
using server::transport::Role;

// A dds section for `backend` with the identity `name` of the test PKI.
std::string dds_section(const std::string& backend, const std::string& name,
                        const std::string& extra = "") {
  return secure_dds_section(backend, kEpisodeDomain, name, extra);
}

struct Pairing {
  const char* daemon;
  const char* clients;  // sim and ctl
  const char* rogue;    // at most one Cyclone participant in this process (see
  const char* plain;    // secure_transport_test.cpp)
  // Robots driven at once. The mixed pairing drives robot1 only: with more Fast DDS clients
  // of a Cyclone daemon, one of them now and then fails the PKI-DH handshake (README
  // "Security": mixed vendors) and its goal is lost.
  int robots = 2;
  // Attempts per client process. Mixed vendors only: once a handshake with a Cyclone peer has
  // failed (a lost message under load is enough), Fast DDS 2.9 starts the next one itself with
  // DH+MODP, which Cyclone cannot read, and that client never authenticates; a new process is
  // a new handshake. One vendor gets one attempt.
  int attempts = 1;
};

class SecureEpisode : public ::testing::TestWithParam<Pairing> {};

TEST_P(SecureEpisode, ReachesTheGoalWhileIntrudersAreIgnored) {
  const std::string clients = GetParam().clients;
  TempDir dir(std::string("secure_") + GetParam().daemon + "_" + clients);
  const std::string daemon_config =
      write_file(dir, "fuzzynavd.yaml",
                 "planner:\n  config: " + src("config/planner.yaml") + "\n" +
                     dds_section(GetParam().daemon, "fuzzynavd", "    robots: [robot1, robot2]\n"));
  std::vector<std::string> robots = {"robot1", "robot2"};
  robots.resize(static_cast<std::size_t>(GetParam().robots));
  const std::string operator_config = write_file(
      dir, "operator.yaml", dds_section(clients, "operator", "    robots: [robot1, robot2]\n"));
  auto daemon = start_daemon(dir, daemon_config);

  auto plain = start_transport(Role::kRobot, GetParam().plain, "plain_intruder", std::nullopt,
                               kEpisodeDomain);
  auto rogue = start_transport(Role::kRobot, GetParam().rogue, "rogue_intruder", rogue_identity(),
                               kEpisodeDomain);
  std::atomic<bool> intruding{true};
  // Stopped and joined on every way out of the test, failed assertions included.
  struct Joiner {
    std::atomic<bool>& flag;
    std::thread thread;
    ~Joiner() {
      flag = false;
      thread.join();
    }
  };
  Joiner intruders{intruding, std::thread([&] {
                     std::uint64_t seq = 0;
                     while (intruding.load()) {
                       ++seq;
                       for (auto* t : {plain.get(), rogue.get()}) {
                         server::transport::GoalSample g;
                         g.robot_id.assign("robot1");
                         g.seq = 1000 + seq;
                         g.goal = {-50.0, 0.0, 0.5, true};
                         (void)t->outbox().publish(g);
                         server::transport::SonarSample s;
                         s.robot_id.assign("victim");
                         s.seq = seq;
                         (void)t->outbox().publish(s);
                       }
                       std::this_thread::sleep_for(50ms);
                     }
                   })};

  const int attempts = GetParam().attempts;
  for (const std::string& robot : robots) {
    std::optional<int> ctl_rc;
    std::string ctl_err;
    for (int attempt = 1; attempt <= attempts && ctl_rc != 0; ++attempt) {
      ChildProcess ctl({bin("fuzzynav-ctl"), "--config", operator_config, "goal", robot, "10", "0",
                        "--tolerance", "0.5", "--timeout", "30"},
                       logs_at(dir.file("ctl_" + robot + "_" + std::to_string(attempt))));
      ctl_rc = ctl.wait_exit(40s);
      ASSERT_TRUE(ctl_rc.has_value()) << "fuzzynav-ctl goal hung";
      ctl_err = ctl.err();
    }
    ASSERT_EQ(*ctl_rc, 0) << ctl_err << "\ndaemon:\n" << daemon->err();
  }

  // Both robots at once, each with its own identity and partition.
  auto start_sim = [&](const std::string& robot, int attempt) {
    const std::string config = write_file(dir, robot + ".yaml", dds_section(clients, robot));
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{bin("fuzzynav-sim"), "run", "--world",
                                 src("config/worlds/open_field.txt"), "--link", "dds", "--robot-id",
                                 robot, "--no-goal", "--dds-config", config, "--json",
                                 dir.file(robot + ".json")},
        logs_at(dir.file("sim_" + robot + "_" + std::to_string(attempt))));
  };
  std::vector<std::unique_ptr<ChildProcess>> sims;
  for (const std::string& robot : robots) {
    sims.push_back(start_sim(robot, 1));
  }
  for (std::size_t i = 0; i < sims.size(); ++i) {
    auto sim_rc = sims[i]->wait_exit(90s);
    // Only a robot that never found the daemon is started again (mixed vendors, see Pairing).
    for (int attempt = 2; attempt <= attempts && sim_rc == 1 &&
                          sims[i]->err().find("no fuzzynavd discovered") != std::string::npos;
         ++attempt) {
      sims[i] = start_sim(robots[i], attempt);
      sim_rc = sims[i]->wait_exit(90s);
    }
    ChildProcess& sim = *sims[i];
    ASSERT_TRUE(sim_rc.has_value()) << robots[i] << ": the episode did not end";
    EXPECT_EQ(*sim_rc, 0) << sim.err();
    // The robot speaks the vendor its --dds-config names (no command-line default overrides it).
    EXPECT_NE(sim.err().find(std::string("dds link: ") + clients + " on domain"), std::string::npos)
        << sim.err();
    EXPECT_NE(sim.out().find("reached"), std::string::npos)
        << robots[i] << ": " << sim.out() << sim.err() << "\ndaemon:\n"
        << daemon->err();
  }
  const std::string log = daemon->err() + daemon->out();
  EXPECT_NE(log.find("robot1"), std::string::npos) << log;
  for (const std::string& robot : robots) {
    EXPECT_NE(log.find(robot), std::string::npos) << log;
  }
  EXPECT_EQ(log.find("identity mismatch"), std::string::npos) << "legit robots were refused:\n"
                                                              << log;
  EXPECT_EQ(log.find("victim"), std::string::npos) << "intruder sonar reached the daemon:\n" << log;
  EXPECT_EQ(
      plain->counters().received[static_cast<std::size_t>(server::transport::Topic::kCommand)], 0U);
  EXPECT_EQ(
      rogue->counters().received[static_cast<std::size_t>(server::transport::Topic::kCommand)], 0U);
  plain->stop();
  rogue->stop();
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_exit(10s), 0) << daemon->err();
}

INSTANTIATE_TEST_SUITE_P(
    Backends, SecureEpisode,
    ::testing::Values(Pairing{"fastdds", "fastdds", "fastdds", "fastdds"},
                      Pairing{"cyclonedds", "cyclonedds", "cyclonedds", "fastdds"},
                      // mixed vendors, the pairing whose handshake works
                      Pairing{"cyclonedds", "fastdds", "fastdds", "fastdds", 1, 2}),
    [](const auto& p) {
      return std::string(p.param.daemon) + "_daemon_" + p.param.clients + "_clients";
    });

}  // namespace
}  // namespace fuzzynav::testing
