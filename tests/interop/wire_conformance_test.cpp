// RTPS wire conformance between the vendors: tshark captures a Cyclone DDS robot/operator and
// a Fast DDS service exchanging inputs, commands and statuses on `lo` (capture filter: this
// test's domain ports only). From the capture: discovery from each vendor id (Fast DDS 0x010f,
// Cyclone DDS 0x0110) announces every topic of DESIGN.md with its type name, and user data
// from both vendors flows in XCDR1 (CDR encapsulation, not XCDR2). Skips, saying why, when
// tshark is missing or capture is not permitted.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "server/transport/transport.hpp"
#include "tests/interop/child_process.hpp"
#include "tests/interop/interop_support.hpp"

namespace fuzzynav::interop {
namespace {

namespace tr = server::transport;
using tr::Topic;

constexpr int kDomain = 220;
// RTPS well-known ports: PB + DG * domain + offsets < PG * participants; 250 ports per domain.
constexpr int kFirstPort = 7400 + 250 * kDomain;
constexpr int kLastPort = kFirstPort + 249;
constexpr std::uint32_t kFastDdsVendor = 0x010f;
constexpr std::uint32_t kCycloneVendor = 0x0110;

// DESIGN.md, "Topics and types".
const std::set<std::pair<std::string, std::string>> kDesignTopics = {
    {"fuzzynav/sonar", "fuzzynav::msg::SonarScan"},
    {"fuzzynav/pose", "fuzzynav::msg::Pose2D"},
    {"fuzzynav/goal", "fuzzynav::msg::Goal"},
    {"fuzzynav/cmd", "fuzzynav::msg::SteeringCommand"},
    {"fuzzynav/status", "fuzzynav::msg::PlannerStatus"},
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) {
    out.push_back(item);
  }
  if (!s.empty() && s.back() == sep) {
    out.emplace_back();
  }
  return out;
}

std::uint32_t hex(const std::string& s) {
  return static_cast<std::uint32_t>(std::stoul(s, nullptr, 16));
}

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "wire_" + std::to_string(::getpid()) + "_" + name;
}

// One tshark -r pass: one line per packet, fields tab-separated, repeats comma-separated.
std::vector<std::vector<std::string>> read_fields(const std::string& pcap,
                                                  const std::string& filter,
                                                  const std::vector<std::string>& fields) {
  std::vector<std::string> argv = {"tshark", "-n",     "-r", pcap,           "-Y", filter,
                                   "-T",     "fields", "-E", "occurrence=a", "-E", "aggregator=,"};
  for (const auto& f : fields) {
    argv.push_back("-e");
    argv.push_back(f);
  }
  const CommandResult r =
      run_command(argv, std::chrono::seconds(60), temp_path("fields.txt"), temp_path("fields.err"));
  EXPECT_EQ(r.status, 0) << read_file(temp_path("fields.err"));
  std::vector<std::vector<std::string>> rows;
  for (const auto& line : split(r.output, '\n')) {
    if (!line.empty()) {
      rows.push_back(split(line, '\t'));
    }
  }
  return rows;
}

TEST(WireConformance, DiscoveryAndUserDataFromBothVendors) {
  if (::access("/usr/bin/tshark", X_OK) != 0) {
    GTEST_SKIP() << "tshark is not installed (deploy/install-deps.sh installs it)";
  }
  const std::string pcap = temp_path("capture.pcapng");
  const std::string filter =
      "udp portrange " + std::to_string(kFirstPort) + "-" + std::to_string(kLastPort);
  ChildProcess tshark({"tshark", "-n", "-i", "lo", "-f", filter, "-w", pcap},
                      temp_path("tshark.log"));
  // tshark says "Capturing on 'Loopback: lo'" once the capture runs, or exits with the reason.
  ASSERT_TRUE(wait_until(
      [&] { return !tshark.running() || tshark.log().find("Capturing on") != std::string::npos; },
      std::chrono::seconds(20)));
  if (!tshark.running()) {
    GTEST_SKIP() << "capture on lo is not permitted here: " << tshark.log();
  }

  const std::string id = unique_robot_id("wire");
  auto robot = tr::make_transport(options_for("cyclonedds", Role::kRobot, kDomain));
  auto op = tr::make_transport(options_for("cyclonedds", Role::kOperator, kDomain));
  auto service = tr::make_transport(options_for("fastdds", Role::kService, kDomain));
  service->start();
  robot->start();
  op->start();
  ASSERT_TRUE(wait_until(
      [&] {
        return robot->matched(Topic::kSonar) > 0 && robot->matched(Topic::kPose) > 0 &&
               robot->matched(Topic::kGoal) > 0 && robot->matched(Topic::kCommand) > 0 &&
               op->matched(Topic::kStatus) > 0;
      },
      std::chrono::seconds(15)))
      << "no discovery";
  tr::SonarSample scan;
  scan.robot_id.assign(id);
  scan.reading_count = 16;
  tr::PoseSample pose;
  pose.robot_id.assign(id);
  tr::GoalSample goal;
  goal.robot_id.assign(id);
  goal.goal = {1.0, 2.0, 0.2, true};
  tr::CommandSample cmd;
  cmd.robot_id.assign(id);
  tr::StatusSample status;
  status.robot_id.assign(id);
  status.state = "active";
  ASSERT_TRUE(wait_until(
      [&] {
        robot->publish(scan);
        robot->publish(pose);
        robot->publish(goal);
        service->publish(cmd);
        service->publish(status);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto s = service->robots().find(id);
        const auto r = robot->robots().find(id);
        const auto o = op->robots().find(id);
        return s && service->latest_sonar(*s) && service->latest_pose(*s) &&
               service->latest_goal(*s) && r && robot->latest_command(*r) && o &&
               op->latest_status(*o);
      },
      std::chrono::seconds(10)))
      << "samples did not cross";
  op->stop();
  robot->stop();
  service->stop();
  ASSERT_TRUE(tshark.running()) << "tshark stopped before the exchange ended:\n" << tshark.log();
  ASSERT_TRUE(tshark.stop(SIGINT, std::chrono::seconds(20)).has_value()) << tshark.log();

  // Discovery: SEDP DATA(w)/DATA(r) carry PID_TOPIC_NAME and PID_TYPE_NAME; the first vendor id
  // of a packet is the RTPS header's.
  std::map<std::uint32_t, std::set<std::pair<std::string, std::string>>> announced;
  for (const auto& row :
       read_fields(pcap, "rtps.param.topicName",
                   {"rtps.vendorId", "rtps.param.topicName", "rtps.param.typeName"})) {
    ASSERT_EQ(row.size(), 3U);
    const auto topics = split(row[1], ',');
    const auto types = split(row[2], ',');
    ASSERT_EQ(topics.size(), types.size()) << row[1] << " / " << row[2];
    auto& mine = announced[hex(split(row[0], ',').front())];
    for (std::size_t i = 0; i < topics.size(); ++i) {
      mine.emplace(topics[i], types[i]);
    }
  }
  for (const std::uint32_t vendor : {kFastDdsVendor, kCycloneVendor}) {
    SCOPED_TRACE(vendor == kFastDdsVendor ? "Fast DDS 0x010f" : "Cyclone DDS 0x0110");
    for (const auto& topic : kDesignTopics) {
      EXPECT_TRUE(announced[vendor].count(topic) == 1)
          << topic.first << " : " << topic.second << " not announced";
    }
  }

  // User data: DATA (0x15) or DATA_FRAG (0x16) from user writers (entity kind 0x02, keyed)
  // only; the payload encapsulation is CDR (0x0000/0x0001 = XCDR1).
  std::map<std::uint32_t, int> user_samples;
  for (const auto& row :
       read_fields(pcap, "rtps.sm.id == 0x15 || rtps.sm.id == 0x16",
                   {"rtps.vendorId", "rtps.sm.wrEntityId", "rtps.param.serialize.encap_kind"})) {
    ASSERT_GE(row.size(), 2U);
    bool user = true;
    for (const auto& writer : split(row[1], ',')) {
      user = user && (hex(writer) & 0xffU) == 0x02U;
    }
    if (!user) {
      continue;  // builtin discovery writers (kinds 0xc2, 0xc3, ...)
    }
    const std::uint32_t vendor = hex(split(row[0], ',').front());
    ++user_samples[vendor];
    ASSERT_GE(row.size(), 3U);
    for (const auto& kind : split(row[2], ',')) {
      EXPECT_LE(hex(kind), 0x0001U)
          << "vendor " << std::hex << vendor << ": encapsulation " << kind << " is not XCDR1";
    }
  }
  std::cout << "wire: user-data packets Fast DDS " << user_samples[kFastDdsVendor]
            << ", Cyclone DDS " << user_samples[kCycloneVendor] << "; topics announced Fast DDS "
            << announced[kFastDdsVendor].size() << ", Cyclone DDS "
            << announced[kCycloneVendor].size() << '\n';
  EXPECT_GT(user_samples[kFastDdsVendor], 0) << "no user data from Fast DDS (cmd, status)";
  EXPECT_GT(user_samples[kCycloneVendor], 0) << "no user data from Cyclone DDS (sonar, pose, goal)";
  if (HasFailure()) {
    std::cout << "capture kept for inspection: " << pcap << '\n';
  } else {
    std::remove(pcap.c_str());
  }
}

}  // namespace
}  // namespace fuzzynav::interop
