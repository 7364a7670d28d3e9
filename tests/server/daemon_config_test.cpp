// fuzzynavd.yaml: the shipped file loads; every error names file, line and key.
#include "server/config/daemon_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/params/config_error.hpp"
#include "server/transport/transport_config.hpp"
#include "tests/server/control_test_support.hpp"

namespace fuzzynav::server::config {
namespace {

using server::testing::source_path;

class TempConfig {
 public:
  explicit TempConfig(const std::string& yaml) {
    dir_ = std::filesystem::temp_directory_path() /
           ("fuzzynav_cfg_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_ / "qos");
    std::filesystem::copy_file(source_path("config/qos/fastdds_profiles.xml"),
                               dir_ / "qos/fastdds_profiles.xml",
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(source_path("config/planner.yaml"), dir_ / "planner.yaml",
                               std::filesystem::copy_options::overwrite_existing);
    std::ofstream(dir_ / "fuzzynavd.yaml") << yaml;
  }
  ~TempConfig() { std::filesystem::remove_all(dir_); }
  std::string path() const { return (dir_ / "fuzzynavd.yaml").string(); }

 private:
  std::filesystem::path dir_;
};

void expect_error(const std::string& yaml, int line, const std::string& key,
                  const std::string& fragment) {
  const TempConfig cfg(yaml);
  try {
    (void)load_daemon_config(cfg.path());
    FAIL() << "expected a ConfigError for:\n" << yaml;
  } catch (const core::params::ConfigError& e) {
    EXPECT_EQ(e.file(), cfg.path());
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(
        std::string(e.what()).rfind(cfg.path() + ":" + std::to_string(line) + ": " + key + ": ", 0),
        0U)
        << e.what();
  }
}

TEST(DaemonConfig, ShippedFileLoadsWithItsPlannerAndQos) {
  const DaemonConfig c = load_daemon_config(source_path("config/fuzzynavd.yaml"));
  EXPECT_EQ(c.loop.period_ns, 50'000'000);
  EXPECT_EQ(c.loop.budget_ns, 40'000'000);
  EXPECT_EQ(c.loop.max_consecutive_misses, 3U);
  EXPECT_EQ(c.loop.trigger, LoopTrigger::kPeriodic);
  EXPECT_EQ(c.transport.backend, "fastdds");
  EXPECT_EQ(c.transport.role, transport::Role::kService);
  EXPECT_EQ(c.transport.qos_file, source_path("config/qos/fastdds_profiles.xml"));
  EXPECT_EQ(c.planner_file, source_path("config/planner.yaml"));
  EXPECT_EQ(c.transport.max_robots, c.robots.max_robots);
  EXPECT_DOUBLE_EQ(c.planner.limits.radius_m, 0.309);  // from planner.yaml: no override set
}

TEST(DaemonConfig, ShippedRos2FileNamesItsRobotsAndFrames) {
  const DaemonConfig c = load_daemon_config(source_path("config/fuzzynavd-ros2.yaml"));
  EXPECT_EQ(c.transport.profile, transport::Profile::kRos2);
  EXPECT_EQ(c.transport.ros2.namespaces, (std::vector<std::string>{"robot1"}));
  EXPECT_TRUE(c.transport.ros2.read_scan);
  EXPECT_TRUE(c.transport.ros2.read_range);
  ASSERT_EQ(c.transport.ros2.frames.size(), 17U);  // ring16 and base_scan
  EXPECT_EQ(c.transport.ros2.frames[3].name, "sonar_3");
  EXPECT_DOUBLE_EQ(c.transport.ros2.frames[3].x_m, 0.166);
  EXPECT_DOUBLE_EQ(c.transport.ros2.frames[3].yaw_rad, 0.1745);
  EXPECT_FALSE(c.transport.ros2.twist_stamped);
  EXPECT_DOUBLE_EQ(c.transport.ros2.goal_tolerance_m, 0.3);
}

TEST(DaemonConfig, Ros2ProfileErrorsNameFileLineAndKey) {
  const std::string ros2 = "dds:\n  profile: ros2\n  ros2:\n";
  expect_error("dds:\n  profile: ros2\n", 2, "dds.profile", "dds.ros2.namespaces");
  expect_error(ros2 + "    namespaces: []\n", 4, "dds.ros2.namespaces", "namespaces");
  expect_error(ros2 + "    namespaces: [robot1, robot-2]\n", 4, "dds.ros2.namespaces",
               "letters, digits");
  expect_error(ros2 + "    namespaces: [r1]\n    inputs: [scan, lidar]\n", 5, "dds.ros2.inputs",
               "'lidar'");
  expect_error(ros2 + "    namespaces: [r1]\n    frames:\n      - {frame: s0, x_m: 0.1}\n" +
                   "      - {frame: s1, x_m: one}\n",
               7, "dds.ros2.frames", "x_m");
  expect_error(ros2 + "    namespaces: [r1]\n    frames:\n      - {frame: s0}\n" +
                   "      - {frame: s0, yaw_rad: 1}\n",
               7, "dds.ros2.frames", "twice");
  expect_error(ros2 + "    namespaces: [r1]\n    frames:\n      - {x_m: 1}\n", 6, "dds.ros2.frames",
               "name");
  expect_error(ros2 + "    namespaces: [r1]\n    frames:\n      - {frame: s0, z_m: 1}\n", 6,
               "dds.ros2.frames", "'z_m'");
  expect_error(ros2 + "    namespaces: [r1]\n    cmd_vel: twisty\n", 5, "dds.ros2.cmd_vel", "");
  expect_error("robots:\n  max_robots: 1\n" + ros2 + "    namespaces: [r1, r2]\n", 6,
               "dds.ros2.namespaces", "max_robots");
}

TEST(DaemonConfig, ErrorsNameFileLineAndKey) {
  expect_error("loop:\n  period_s: 0.05\n  perod: 2\n", 3, "loop.perod", "");
  expect_error("loop:\n  period_s: 5.0\n", 2, "loop.period_s", "");
  expect_error("loop:\n  period_s: fast\n", 2, "loop.period_s", "");
  expect_error("loop:\n  period_s: 0.01\n  deadline_budget_s: 0.02\n", 3, "loop.deadline_budget_s",
               "must not exceed loop.period_s");
  expect_error("dds:\n  domain_id: 3\n  fastdds_profiles: nowhere.xml\n", 3, "dds.fastdds_profiles",
               "no such file");
  expect_error("dds:\n  backend: zeromq\n", 2, "dds.backend", "");
  expect_error("loop:\n  trigger: scan\n", 2, "loop.trigger", "");
  expect_error("planner:\n  config: missing.yaml\n", 2, "planner.config", "");
  expect_error("robots:\n  expire_timeout_s: 0.2\n", 2, "robots.expire_timeout_s", "must exceed");
}

TEST(DaemonConfig, EventTriggerKeepsThePeriodAsTheWatchdog) {
  const TempConfig cfg("loop:\n  trigger: event\n  period_s: 0.1\n");
  const DaemonConfig c = load_daemon_config(cfg.path());
  EXPECT_EQ(c.loop.trigger, LoopTrigger::kEvent);
  EXPECT_EQ(c.loop.period_ns, 100'000'000);
}

TEST(DaemonConfig, RobotOverridesAndRelativePaths) {
  const TempConfig cfg("robot:\n  radius_m: 0.5\nplanner:\n  kind: apf\ndds:\n  domain_id: 9\n");
  const DaemonConfig c = load_daemon_config(cfg.path());
  EXPECT_DOUBLE_EQ(c.planner.limits.radius_m, 0.5);
  EXPECT_EQ(c.planner.kind, core::PlannerKind::kApf);
  EXPECT_EQ(c.transport.domain_id, 9);
  EXPECT_EQ(std::filesystem::path(c.transport.qos_file).parent_path().parent_path(),
            std::filesystem::path(cfg.path()).parent_path());
}

TEST(DaemonConfig, TimingReportIsOffByDefaultAndRelativeToTheFile) {
  EXPECT_EQ(load_daemon_config(source_path("config/fuzzynavd.yaml")).loop.timing_report, "");
  const TempConfig cfg("loop:\n  timing_report: out/timing.json\n");
  const DaemonConfig c = load_daemon_config(cfg.path());
  EXPECT_EQ(c.loop.timing_report,
            (std::filesystem::path(cfg.path()).parent_path() / "out/timing.json").string());
  const TempConfig absolute("loop:\n  timing_report: /tmp/fuzzynav_timing.json\n");
  EXPECT_EQ(load_daemon_config(absolute.path()).loop.timing_report, "/tmp/fuzzynav_timing.json");
}

TEST(DaemonConfig, MaxRobotsGoesTo4096) {
  const TempConfig cfg("robots:\n  max_robots: 4096\n");
  const DaemonConfig c = load_daemon_config(cfg.path());
  EXPECT_EQ(c.robots.max_robots, 4096U);
  EXPECT_EQ(c.transport.max_robots, 4096U);
  expect_error("robots:\n  max_robots: 4097\n", 2, "robots.max_robots", "");
}

// A fleet split among daemons: robots.serve (a list) or robots.shard (the id's FNV-1a hash mod
// count); the default serves every robot; the share goes to the transport's inbox.
TEST(DaemonConfig, RobotShareFromServeOrShard) {
  const DaemonConfig plain = load_daemon_config(source_path("config/fuzzynavd.yaml"));
  EXPECT_TRUE(plain.robots.share.every_robot());
  EXPECT_TRUE(plain.transport.share.every_robot());

  const TempConfig listed("robots:\n  serve: [robot2, robot1]\n");
  const DaemonConfig l = load_daemon_config(listed.path());
  EXPECT_EQ(l.robots.share, transport::RobotShare::listed({"robot1", "robot2"}));
  EXPECT_EQ(l.transport.share, l.robots.share);
  EXPECT_TRUE(l.robots.share.serves("robot2"));
  EXPECT_FALSE(l.robots.share.serves("robot3"));

  const TempConfig sharded("robots:\n  shard: {count: 3, index: 2}\n");
  const DaemonConfig s = load_daemon_config(sharded.path());
  EXPECT_EQ(s.robots.share, transport::RobotShare::shard(3, 2));
  EXPECT_EQ(s.transport.share, s.robots.share);
  EXPECT_TRUE(s.robots.share.serves("robot1"));  // FNV-1a 0x57c906aa % 3 == 2
  EXPECT_FALSE(s.robots.share.serves("robot2"));

  const TempConfig one("robots:\n  shard:\n    count: 1\n");
  EXPECT_TRUE(load_daemon_config(one.path()).robots.share.every_robot());
}

TEST(DaemonConfig, RobotShareErrorsNameFileLineAndKey) {
  expect_error("robots:\n  shard: {count: 3, index: 3}\n", 2, "robots.shard.index",
               "must be below robots.shard.count (3)");
  expect_error("robots:\n  shard:\n    index: 1\n", 3, "robots.shard.index",
               "must be below robots.shard.count (1)");
  expect_error("robots:\n  shard:\n    count: 0\n", 3, "robots.shard.count", "");
  expect_error("robots:\n  shard:\n    count: 5000\n", 3, "robots.shard.count", "");
  expect_error("robots:\n  shard:\n    count: 3\n    index: -1\n", 4, "robots.shard.index", "");
  expect_error("robots:\n  shard:\n    count: 3\n    offset: 1\n", 4, "robots.shard.offset", "");
  expect_error("robots:\n  serve: [r1]\n  shard:\n    count: 2\n", 2, "robots.serve",
               "either robots.serve or robots.shard");
  expect_error("robots:\n  serve: []\n", 2, "robots.serve", "serves no robot");
  expect_error("robots:\n  serve: [r1, r2, r1]\n", 2, "robots.serve", "listed twice");
  expect_error("robots:\n  serve: robot1\n", 2, "robots.serve", "list of robot ids");
  expect_error("robots:\n  serve:\n    - r1\n    - " + std::string(64, 'x') + "\n", 4,
               "robots.serve", "longer than 63");
  expect_error("robots:\n  max_robots: 2\n  serve: [r1, r2, r3]\n", 3, "robots.serve",
               "3 robots but robots.max_robots is 2");
  expect_error(
      "robots:\n  shard: {count: 2, index: 1}\ndds:\n  profile: ros2\n  ros2:\n"
      "    namespaces: [r1]\n",
      2, "robots.shard.count", "dds.ros2.namespaces");
}

TEST(TransportConfig, OtherToolsReadOnlyTheDdsSection) {
  const TempConfig cfg("loop:\n  period_s: 0.02\ndds:\n  domain_id: 17\n  topic_prefix: fleet\n");
  const transport::TransportOptions o =
      transport::load_transport_options(cfg.path(), transport::Role::kRobot);
  EXPECT_EQ(o.domain_id, 17);
  EXPECT_EQ(o.topic_prefix, "fleet");
  EXPECT_EQ(o.role, transport::Role::kRobot);
  EXPECT_EQ(o.participant_name, "fuzzynav_robot");
  // --backend picks the other backend's QoS file, which must exist.
  EXPECT_THROW(
      (void)transport::load_transport_options(cfg.path(), transport::Role::kOperator, "cyclonedds"),
      core::params::ConfigError);
  std::ofstream(std::filesystem::path(cfg.path()).parent_path() / "qos/cyclonedds.xml")
      << "<CycloneDDS/>\n";
  const transport::TransportOptions c =
      transport::load_transport_options(cfg.path(), transport::Role::kOperator, "cyclonedds");
  EXPECT_EQ(c.backend, "cyclonedds");
  EXPECT_EQ(std::filesystem::path(c.qos_file).filename(), "cyclonedds.xml");
}

// Hot standby: dds.ownership_strength > 0 makes the command topic exclusive (auto); a robot's
// config asks for exclusive ownership with dds.command_ownership; 0 keeps shared ownership.
TEST(TransportConfig, OwnershipStrengthAndCommandOwnership) {
  const DaemonConfig plain = load_daemon_config(source_path("config/fuzzynavd.yaml"));
  EXPECT_EQ(plain.transport.ownership_strength, 0);
  EXPECT_FALSE(plain.transport.exclusive_commands);

  const TempConfig primary("dds:\n  ownership_strength: 20\n");
  const DaemonConfig p = load_daemon_config(primary.path());
  EXPECT_EQ(p.transport.ownership_strength, 20);
  EXPECT_TRUE(p.transport.exclusive_commands);
  // A robot reading the daemon's config follows it; one with its own config says exclusive.
  EXPECT_TRUE(transport::load_transport_options(primary.path(), transport::Role::kRobot)
                  .exclusive_commands);
  const TempConfig robot("dds:\n  command_ownership: exclusive\n");
  const transport::TransportOptions r =
      transport::load_transport_options(robot.path(), transport::Role::kRobot);
  EXPECT_TRUE(r.exclusive_commands);
  EXPECT_EQ(r.ownership_strength, 0);
  const TempConfig shared("dds:\n  command_ownership: shared\n");
  EXPECT_FALSE(load_daemon_config(shared.path()).transport.exclusive_commands);

  expect_error("dds:\n  ownership_strength: -1\n", 2, "dds.ownership_strength", "");
  expect_error("dds:\n  command_ownership: shared\n  ownership_strength: 5\n", 3,
               "dds.ownership_strength", "needs exclusive ownership");
  expect_error("dds:\n  command_ownership: sometimes\n", 2, "dds.command_ownership", "");
}

// Fast DDS Discovery Server: a list of "ADDRESS[:PORT]" (entry n is server id n), read by every
// role; an empty list (the shipped file) keeps simple discovery; bad entries name their line.
TEST(TransportConfig, FastDdsDiscoveryServers) {
  using transport::DiscoveryServer;
  const std::string key = "dds.fastdds_discovery_servers";
  EXPECT_TRUE(load_daemon_config(source_path("config/fuzzynavd.yaml"))
                  .transport.fastdds_discovery_servers.empty());

  const TempConfig two("dds:\n  fastdds_discovery_servers: [\"127.0.0.1:11816\", \"10.0.0.5\"]\n");
  const std::vector<DiscoveryServer> expected = {{"127.0.0.1", 11816}, {"10.0.0.5", 11811}};
  EXPECT_EQ(load_daemon_config(two.path()).transport.fastdds_discovery_servers, expected);
  for (const transport::Role role :
       {transport::Role::kRobot, transport::Role::kOperator, transport::Role::kViewer}) {
    EXPECT_EQ(transport::load_transport_options(two.path(), role).fastdds_discovery_servers,
              expected);
  }
  // Cyclone DDS has no Discovery Server client: a clear error, from --backend here (the configs
  // of one test share a folder, so this comes before the expect_error ones below).
  std::ofstream(std::filesystem::path(two.path()).parent_path() / "qos/cyclonedds.xml")
      << "<CycloneDDS/>\n";
  try {
    (void)transport::load_transport_options(two.path(), transport::Role::kRobot, "cyclonedds");
    FAIL() << "--backend cyclonedds with Discovery Servers loaded";
  } catch (const core::params::ConfigError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }

  const TempConfig block("dds:\n  fastdds_discovery_servers:\n    - 192.168.1.20:65535\n");
  EXPECT_EQ(load_daemon_config(block.path()).transport.fastdds_discovery_servers,
            (std::vector<DiscoveryServer>{{"192.168.1.20", 65535}}));

  const std::string list = "dds:\n  fastdds_discovery_servers:\n    - \"127.0.0.1:11811\"\n    - ";
  expect_error("dds:\n  fastdds_discovery_servers: \"127.0.0.1:11811\"\n", 2, key,
               "must be a list");
  for (const char* address : {"10.0.0:11811", "10.0.0.256", "10.0.0.01", "10.0.0.5.6",
                              "localhost:11811", "\"::1\"", "\":11811\"", "10.0.0.-5"}) {
    expect_error(list + address + "\n", 4, key, "dotted IPv4");
  }
  for (const char* address : {"0.0.0.0:11811", "239.255.0.1:7400", "255.255.255.255"}) {
    expect_error(list + address + "\n", 4, key, "unicast");
  }
  for (const char* port : {"127.0.0.2:0", "127.0.0.2:65536", "\"127.0.0.2:\"", "127.0.0.2:118a",
                           "127.0.0.2:011811", "127.0.0.2:1:2"}) {
    expect_error(list + port + "\n", 4, key, "port must be a number from 1 to 65535");
  }
  // The same server twice, its port given or defaulted.
  expect_error(list + "127.0.0.1\n", 4, key, "listed twice");
  expect_error(list + "{address: 127.0.0.1}\n", 4, key, "each server is a string");
  std::string many = "dds:\n  fastdds_discovery_servers:\n";
  for (int i = 0; i < 257; ++i) {
    many += "    - 10.0." + std::to_string(i / 200) + "." + std::to_string(1 + i % 200) + "\n";
  }
  expect_error(many, 3 + 256, key, "at most 256 servers");

  // ... and from the file.
  expect_error(
      "dds:\n  backend: cyclonedds\n  cyclonedds_config: qos/fastdds_profiles.xml\n"
      "  fastdds_discovery_servers: [\"127.0.0.1:11811\"]\n",
      4, key, "Fast DDS clients only, but the backend is cyclonedds");
}

}  // namespace
}  // namespace fuzzynav::server::config
