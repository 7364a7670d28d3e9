// A robot in its own process for the two-process interop tests: publishes a sonar scan and a
// pose every 50 ms on one backend until it is killed (the tests kill it with SIGKILL to see
// the other side's liveliness and deadline events).
// Usage: interop_peer BACKEND DOMAIN ROBOT_ID
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "server/transport/transport.hpp"
#include "tests/interop/interop_support.hpp"

int main(int argc, char** argv) {
  namespace tr = fuzzynav::server::transport;
  if (argc != 4) {
    std::cerr << "usage: interop_peer BACKEND DOMAIN ROBOT_ID\n";
    return 64;
  }
  auto robot = tr::make_transport(
      fuzzynav::interop::options_for(argv[1], tr::Role::kRobot, std::atoi(argv[2])));
  robot->start();
  tr::SonarSample scan;
  scan.robot_id.assign(argv[3]);
  scan.reading_count = 16;
  tr::PoseSample pose;
  pose.robot_id.assign(argv[3]);
  std::cout << "publishing" << std::endl;
  for (std::uint64_t seq = 1;; ++seq) {
    scan.seq = seq;
    pose.seq = seq;
    robot->outbox().publish(scan);
    robot->outbox().publish(pose);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}
