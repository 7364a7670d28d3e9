// The dds.security section: paths relative to the config file's folder, every document
// checked when security is on (FILE:LINE: key), nothing checked when it is off.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/params/config_error.hpp"
#include "server/transport/transport_config.hpp"
#include "tests/security/secure_fixture.hpp"

namespace fuzzynav::testing {
namespace {

using server::transport::Role;

// A robot config in a fresh folder whose pki/ links to the test PKI.
std::string write_robot_config(const TempDir& dir, bool enabled, const std::string& key_path) {
  std::filesystem::create_directory_symlink(FUZZYNAV_TEST_PKI_DIR, dir.path() / "pki");
  const std::string path = dir.file("robot1.yaml");
  std::ofstream(path) << "dds:\n"
                      << "  domain_id: 196\n"
                      << "  fastdds_profiles: " << src("config/qos/fastdds_profiles.xml") << "\n"
                      << "  security:\n"
                      << "    enabled: " << (enabled ? "true" : "false") << "\n"
                      << "    identity_ca: pki/identity_ca.pem\n"
                      << "    identity_certificate: pki/robot1/cert.pem\n"
                      << "    private_key: " << key_path << "\n"  // line 8
                      << "    permissions_ca: pki/permissions_ca.pem\n"
                      << "    governance: pki/governance.p7s\n"
                      << "    permissions: pki/robot1/permissions.p7s\n";
  return path;
}

TEST(SecurityConfig, PathsAreRelativeToTheConfigFolder) {
  TempDir dir("sec_cfg_paths");
  const auto o = server::transport::load_transport_options(
      write_robot_config(dir, true, "pki/robot1/key.pem"), Role::kRobot);
  EXPECT_TRUE(o.security.enabled);
  EXPECT_EQ(o.security.identity_ca, dir.file("pki/identity_ca.pem"));
  EXPECT_EQ(o.security.identity_certificate, dir.file("pki/robot1/cert.pem"));
  EXPECT_EQ(o.security.private_key, dir.file("pki/robot1/key.pem"));
  EXPECT_EQ(o.security.permissions_ca, dir.file("pki/permissions_ca.pem"));
  EXPECT_EQ(o.security.governance, dir.file("pki/governance.p7s"));
  EXPECT_EQ(o.security.permissions, dir.file("pki/robot1/permissions.p7s"));
}

TEST(SecurityConfig, MissingDocumentNamesFileLineAndKey) {
  TempDir dir("sec_cfg_missing");
  const std::string path = write_robot_config(dir, true, "pki/robot1/missing.pem");
  try {
    (void)server::transport::load_transport_options(path, Role::kRobot);
    FAIL() << "a missing private key was accepted";
  } catch (const core::params::ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 8);
    EXPECT_EQ(e.key(), "dds.security.private_key");
    EXPECT_NE(e.reason().find("cannot read " + dir.file("pki/robot1/missing.pem")),
              std::string::npos)
        << e.what();
  }
}

TEST(SecurityConfig, DisabledSecurityChecksNoFiles) {
  TempDir dir("sec_cfg_off");
  const auto o = server::transport::load_transport_options(
      write_robot_config(dir, false, "pki/robot1/missing.pem"), Role::kRobot);
  EXPECT_FALSE(o.security.enabled);
}

TEST(SecurityConfig, OffByDefault) {
  TempDir dir("sec_cfg_default");
  const std::string path = dir.file("plain.yaml");
  std::ofstream(path) << "dds:\n  fastdds_profiles: " << src("config/qos/fastdds_profiles.xml")
                      << "\n";
  EXPECT_FALSE(server::transport::load_transport_options(path, Role::kService).security.enabled);
}

// A daemon config (fuzzynavd's identity) whose dds.security section ends with `tail`.
std::string write_daemon_config(const TempDir& dir, const std::string& tail) {
  std::filesystem::create_directory_symlink(FUZZYNAV_TEST_PKI_DIR, dir.path() / "pki");
  const std::string path = dir.file("fuzzynavd.yaml");
  std::ofstream(path) << "dds:\n"
                      << "  fastdds_profiles: " << src("config/qos/fastdds_profiles.xml") << "\n"
                      << "  security:\n"
                      << "    enabled: true\n"
                      << "    identity_ca: pki/identity_ca.pem\n"
                      << "    identity_certificate: pki/fuzzynavd/cert.pem\n"
                      << "    private_key: pki/fuzzynavd/key.pem\n"
                      << "    permissions_ca: pki/permissions_ca.pem\n"
                      << "    governance: pki/governance.p7s\n"
                      << "    permissions: pki/fuzzynavd/permissions.p7s\n"
                      << tail;  // from line 11
  return path;
}

core::params::ConfigError daemon_config_error(const std::string& path, Role role = Role::kService) {
  try {
    (void)server::transport::load_transport_options(path, role);
  } catch (const core::params::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << path << " was accepted";
  return {path, 0, "", "accepted"};
}

TEST(SecurityConfig, RobotBindingListsTheRobots) {
  TempDir dir("sec_cfg_robots");
  const auto o = server::transport::load_transport_options(
      write_daemon_config(dir, "    robots: [robot1, robot2]\n"), Role::kService);
  EXPECT_TRUE(o.security.bind_robots) << "the binding is on by default";
  EXPECT_EQ(o.security.robots, (std::vector<std::string>{"robot1", "robot2"}));
}

TEST(SecurityConfig, RobotBindingWithoutRobotsIsRefused) {
  TempDir dir("sec_cfg_no_robots");
  const auto e = daemon_config_error(write_daemon_config(dir, ""));
  EXPECT_EQ(e.key(), "dds.security.robots");
  EXPECT_NE(e.reason().find("bind_robots: false"), std::string::npos) << e.what();
}

TEST(SecurityConfig, RobotIdsMustNamePlainPartitions) {
  for (const char* bad : {"[robot1, 'robot*']", "[robot1, robot1]", "[robot1, '']", "robot1"}) {
    TempDir dir("sec_cfg_bad_robot");
    const auto e =
        daemon_config_error(write_daemon_config(dir, std::string("    robots: ") + bad + "\n"));
    EXPECT_EQ(e.key(), "dds.security.robots") << bad << ": " << e.what();
    EXPECT_EQ(e.line(), 11) << bad << ": " << e.what();
  }
}

// An operator (fuzzynav-ctl) or viewer (fuzzynav-viz) with the binding names the robots its
// identity is bound to: one goal writer and status reader (viewer: readers) per robot.
TEST(SecurityConfig, ABoundOperatorOrViewerListsItsRobots) {
  for (const Role role : {Role::kOperator, Role::kViewer}) {
    TempDir dir("sec_cfg_operator_no_robots");
    const auto e = daemon_config_error(write_daemon_config(dir, ""), role);
    EXPECT_EQ(e.key(), "dds.security.robots") << e.what();
    EXPECT_NE(e.reason().find("identity is bound to"), std::string::npos) << e.what();
  }
  TempDir dir("sec_cfg_operator_robots");
  const auto o = server::transport::load_transport_options(
      write_daemon_config(dir, "    robots: [robot2]\n"), Role::kOperator);
  EXPECT_EQ(o.security.robots, (std::vector<std::string>{"robot2"}));
  TempDir off("sec_cfg_operator_unbound");
  EXPECT_TRUE(server::transport::load_transport_options(
                  write_daemon_config(off, "    bind_robots: false\n"), Role::kOperator)
                  .security.robots.empty());
}

TEST(SecurityConfig, RobotBindingOffNeedsNoRobots) {
  TempDir dir("sec_cfg_unbound");
  const auto o = server::transport::load_transport_options(
      write_daemon_config(dir, "    bind_robots: false\n"), Role::kService);
  EXPECT_FALSE(o.security.bind_robots);
  EXPECT_TRUE(o.security.robots.empty());
}

}  // namespace
}  // namespace fuzzynav::testing
