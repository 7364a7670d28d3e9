// The closed loop over loopback DDS: fuzzynavd and fuzzynav-sim --link dds as processes. Each
// test runs its own daemon on its own domain (FUZZYNAV_DAEMON_CONFIG tells the sim's link).
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "tests/integration/daemon_fixture.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/domain_ids.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::testing {
namespace {

using namespace std::chrono_literals;

std::unique_ptr<ChildProcess> start_sim(const TempDir& dir, const std::string& config,
                                        const std::string& world, const std::string& robot_id,
                                        const std::string& sensor = "ring16") {
  return std::make_unique<ChildProcess>(
      std::vector<std::string>{bin("fuzzynav-sim"), "run", "--world", world, "--link", "dds",
                               "--robot-id", robot_id, "--sensor", sensor, "--json",
                               dir.file(robot_id + ".json")},
      logs_at(dir.file("sim_" + robot_id)),
      std::vector<std::string>{"FUZZYNAV_DAEMON_CONFIG=" + config});
}

// The sim's one-line summary says "reached" and no collision.
void expect_reached(ChildProcess& sim, const std::string& what, ChildProcess& daemon) {
  const auto rc = sim.wait_exit(120s);
  ASSERT_TRUE(rc.has_value()) << what << ": the episode did not end";
  EXPECT_EQ(*rc, 0) << what << ": " << sim.err();
  const std::string out = sim.out();
  EXPECT_NE(out.find("reached"), std::string::npos) << what << ": " << out << "\ndaemon:\n"
                                                    << daemon.err();
  EXPECT_EQ(out.find("collision"), std::string::npos) << what << ": " << out;
}

void run_world(int domain, const std::string& tag, const std::string& world,
               const std::string& sensor = "ring16") {
  TempDir dir(tag);
  const std::string config = write_daemon_config(dir, domain);
  auto daemon = start_daemon(dir, config);
  auto sim = start_sim(dir, config, world, tag, sensor);
  expect_reached(*sim, world, *daemon);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_exit(10s), 0) << daemon->err();
}

TEST(ClosedLoop, BarnWorldReachedWithoutCollision) {
  run_world(domains::kClosedLoop[1], "barn005", FUZZYNAV_BARN_DIR "/world_005.txt");
}

TEST(ClosedLoop, OpenFieldReachedWithoutCollision) {
  run_world(domains::kClosedLoop[2], "open", src("config/worlds/open_field.txt"));
}

TEST(ClosedLoop, CorridorBendReachedWithoutCollision) {
  run_world(domains::kClosedLoop[3], "corridor", src("config/worlds/corridor_bend.txt"));
}

// Moving obstacles in real time: the daemon's navigator lets a cylinder walking head-on at the
// robot pass (the simulator moves it by the episode clock), with the 72-beam lidar.
TEST(ClosedLoop, ACylinderWalkingHeadOnIsAvoidedOverDds) {
  run_world(domains::kClosedLoop[4], "head_on", src("config/worlds/scenarios/head_on.txt"),
            "lidar72");
}

TEST(ClosedLoop, ThreeRobotsAtOnceEachReachItsOwnGoal) {
  constexpr int kDomain = domains::kClosedLoop[0];
  TempDir dir("fleet");
  const std::string config = write_daemon_config(dir, kDomain);
  auto daemon = start_daemon(dir, config);
  const std::vector<std::pair<std::string, std::string>> fleet = {
      {"alpha", src("config/worlds/open_field.txt")},
      {"bravo", src("config/worlds/corridor_bend.txt")},
      {"charlie", FUZZYNAV_BARN_DIR "/world_005.txt"},
  };
  std::vector<std::unique_ptr<ChildProcess>> sims;
  for (const auto& [id, world] : fleet) {
    sims.push_back(start_sim(dir, config, world, id));
  }
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    expect_reached(*sims[i], fleet[i].first + " in " + fleet[i].second, *daemon);
  }
  const std::string log = daemon->err();
  for (const auto& [id, world] : fleet) {
    EXPECT_NE(log.find("robot " + id + ": robot appeared"), std::string::npos) << log;
  }
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait_exit(10s), 0) << daemon->err();
}

}  // namespace
}  // namespace fuzzynav::testing
