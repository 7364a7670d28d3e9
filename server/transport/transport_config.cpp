#include "server/transport/transport_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/params/config_error.hpp"
#include "server/transport/config_search.hpp"
#include "server/transport/ros2/ros2_profile.hpp"

namespace fuzzynav::server::transport {

namespace params = core::params;

void add_transport_params(params::Schema& schema) {
  schema.add(
      params::choice("dds.backend", {"fastdds", "cyclonedds"}, "fastdds", "DDS implementation"));
  schema.add(params::integer("dds.domain_id", "", 0, 232, 0, "DDS domain id"));
  schema.add(params::path("dds.fastdds_profiles", "qos/fastdds_profiles.xml",
                          "Fast DDS XML QoS profiles (the only source of QoS)"));
  schema.add(params::path("dds.cyclonedds_config", "qos/cyclonedds.xml",
                          "Cyclone DDS configuration (the only source of QoS)"));
  schema.add(
      params::text("dds.topic_prefix", "fuzzynav", "topics are PREFIX/sonar, PREFIX/cmd, ..."));
  schema.add(params::text("dds.participant_name", "fuzzynavd", "participant name of the service"));
  // The ROS 2 profile (server/transport/ros2/ros2_profile.hpp).
  schema.add(params::choice("dds.profile", {"fuzzynav", "ros2"}, "fuzzynav",
                            "topic and type conventions: fuzzynav's own (fuzzynav_msgs.idl, keyed "
                            "by robot_id) or ROS 2's (rt/<ns>/scan, sensor_msgs/LaserScan, ...)"));
  schema.add(params::section("dds.ros2.namespaces",
                             "ros2 profile: the robots, as ROS namespaces without the leading "
                             "'/', e.g. [robot1, robot2]; the robot id is the namespace"));
  schema.add(params::section("dds.ros2.inputs",
                             "ros2 profile: the sonar inputs the service reads, a list of scan "
                             "(<ns>/scan sensor_msgs/LaserScan) and range (<ns>/range "
                             "sensor_msgs/Range, one sonar per frame_id); default [scan, range]"));
  schema.add(params::section(
      "dds.ros2.frames",
      "ros2 profile: sensor mounts on the robot (there is no TF here), a list of {frame, x_m, "
      "y_m, yaw_rad} in base_link (REP-103); base_link itself needs no entry. fuzzynav-sim "
      "ros2-frames prints the simulated robot's"));
  schema.add(params::choice("dds.ros2.cmd_vel", {"twist", "twist_stamped"}, "twist",
                            "ros2 profile: <ns>/cmd_vel as geometry_msgs/Twist (Jazzy and before) "
                            "or geometry_msgs/TwistStamped"));
  schema.add(params::real("dds.ros2.goal_tolerance_m", "m", 0.01, 100.0, 0.3,
                          "ros2 profile: how near the goal counts as reached (goal_pose has no "
                          "tolerance)"));
  schema.add(params::real("dds.ros2.range_max_age_s", "s", 0.01, 10.0, 0.5,
                          "ros2 profile: a sonar whose newest Range is older is left out of the "
                          "assembled scan"));
  schema.add(params::boolean(
      "dds.shared_memory", false,
      "Fast DDS: keep the profile's shared-memory transport beside UDP (same-host data without "
      "sockets). Fast DDS 2.9 creates its segments mode 0644, so only processes of the same user "
      "can use them, and a client holding a killed service's ports gets nothing from its "
      "restart: off (UDP on loopback only) for a service whose clients run as other users. "
      "Cyclone DDS: no effect (0.10 has no shared memory without iceoryx)"));
  schema.add(params::boolean("dds.reply_on_receive", true,
                             "event mode: the DDS listener whose scan woke the control thread "
                             "writes that cycle's command (false: the publisher thread writes "
                             "every sample; for A/B measurements)"));
  schema.add(params::boolean("dds.hop_trace", false,
                             "benchmarks: stamp each command's hops (ring, wake-up, hand-off, "
                             "write) and print their percentiles to stderr at exit"));
  // Hot standby (server/README "Hot standby").
  schema.add(params::integer(
      "dds.ownership_strength", "", 0, 2147483647, 0,
      "hot standby: the strength of this daemon's command writer under EXCLUSIVE ownership of "
      "the cmd topic (the robot follows the strongest live daemon; equal strengths: DDS picks "
      "by GUID). 0: shared ownership, as without a standby"));
  schema.add(params::choice(
      "dds.command_ownership", {"auto", "shared", "exclusive"}, "auto",
      "ownership of the cmd topic; writer and reader must agree or they do not match. auto: "
      "exclusive when dds.ownership_strength > 0. A robot's (or viewer's) config whose daemons "
      "run a hot standby sets exclusive (or uses the daemon's config, whose strength says so)"));
  schema.add(params::section(
      "dds.fastdds_discovery_servers",
      "Fast DDS Discovery Server: a list of \"ADDRESS:PORT\" (IPv4; the port defaults to 11811), "
      "e.g. [\"10.0.0.5:11811\"]; the participant is then a CLIENT of these servers and "
      "discovers nothing without them. The n-th entry (from 0) is the server that `fastdds "
      "discovery -i n` runs. Empty: simple discovery (the profile's initial peers). Not with "
      "backend cyclonedds"));
  // DDS Security: the defaults are the layout of `deploy/pki/make-dev-pki.sh pki` beside the
  // config file, for the daemon's identity; a robot or operator config names its own.
  schema.add(params::boolean("dds.security.enabled", false,
                             "DDS Security (PKI-DH, signed access control, AES-GCM-GMAC)"));
  schema.add(params::path("dds.security.identity_ca", "pki/identity_ca.pem",
                          "PEM certificate of the identity CA"));
  schema.add(params::path("dds.security.identity_certificate", "pki/fuzzynavd/cert.pem",
                          "PEM certificate of this participant, signed by the identity CA"));
  schema.add(params::path("dds.security.private_key", "pki/fuzzynavd/key.pem",
                          "PEM private key of this participant (keep it 0600)"));
  schema.add(params::path("dds.security.permissions_ca", "pki/permissions_ca.pem",
                          "PEM certificate of the permissions CA"));
  schema.add(params::path("dds.security.governance", "pki/governance.p7s",
                          "governance document, S/MIME-signed by the permissions CA"));
  schema.add(params::path("dds.security.permissions", "pki/fuzzynavd/permissions.p7s",
                          "this participant's permissions, S/MIME-signed by the permissions CA"));
  schema.add(params::boolean(
      "dds.security.bind_robots", true,
      "per-robot DDS partitions: a robot identity reaches only its own sonar, pose and commands, "
      "an operator identity only the goals and status of its robots (needs permissions that "
      "grant them)"));
  schema.add(params::section(
      "dds.security.robots",
      "with bind_robots: the robot ids fuzzynavd serves, or that an operator (fuzzynav-ctl) or "
      "viewer (fuzzynav-viz) is bound to: one partition each, as its permissions grant"));
}

namespace {

// dds.security.robots: a YAML list of distinct robot ids, each a valid partition name.
std::vector<std::string> robot_list(const params::ParamValues& values) {
  return params::id_list(values, "dds.security.robots", robot_partition_problem);
}

SecurityOptions security_options_from(const params::ParamValues& values, Role role,
                                      bool ros2_profile) {
  SecurityOptions s;
  s.enabled = values.boolean("dds.security.enabled");
  s.identity_ca = values.text("dds.security.identity_ca");
  s.identity_certificate = values.text("dds.security.identity_certificate");
  s.private_key = values.text("dds.security.private_key");
  s.permissions_ca = values.text("dds.security.permissions_ca");
  s.governance = values.text("dds.security.governance");
  s.permissions = values.text("dds.security.permissions");
  s.bind_robots = values.boolean("dds.security.bind_robots");
  s.robots = robot_list(values);
  // The ROS 2 profile binds robots by their topics (rt/<ns>/...): dds.ros2.namespaces lists them.
  if (robot_binding(s) && role != Role::kRobot && s.robots.empty() && !ros2_profile) {
    values.fail("dds.security.robots",
                role == Role::kService
                    ? "list the robot ids this daemon serves (each gets its own DDS partition), "
                      "or set dds.security.bind_robots: false"
                    : "list the robot ids this " + std::string(to_string(role)) +
                          " identity is bound to (its permissions grant their DDS partitions), "
                          "or set dds.security.bind_robots: false");
  }
  if (s.enabled) {
    // Checked here, where the key's file and line are known; the backends check again.
    for (const auto& [name, path] : security_files(s)) {
      const std::ifstream in(*path);
      if (!in.good()) {
        values.fail("dds.security." + std::string(name), "cannot read " + *path);
      }
    }
  }
  return s;
}

double frame_number(const params::ParamValues& values, const YAML::Node& item, const char* field) {
  const YAML::Node n = item[field];
  if (!n) {
    return 0.0;
  }
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v) ||
      std::abs(v) > 100.0) {
    throw params::ConfigError(values.file(), params::line_of(n), "dds.ros2.frames",
                              std::string(field) + " must be a number within +-100");
  }
  return v;
}

std::vector<Ros2Frame> frame_list(const params::ParamValues& values) {
  const YAML::Node node = values.section("dds.ros2.frames");
  std::vector<Ros2Frame> frames;
  if (!node || node.IsNull()) {
    return frames;
  }
  if (!node.IsSequence()) {
    values.fail("dds.ros2.frames", "must be a list of {frame, x_m, y_m, yaw_rad}");
  }
  for (const YAML::Node& item : node) {
    auto fail = [&](const std::string& why) {
      throw params::ConfigError(values.file(), params::line_of(item), "dds.ros2.frames", why);
    };
    if (!item.IsMap()) {
      fail("each frame is a map {frame, x_m, y_m, yaw_rad}");
    }
    for (const auto& kv : item) {
      const std::string k = kv.first.as<std::string>("");
      if (k != "frame" && k != "x_m" && k != "y_m" && k != "yaw_rad") {
        fail("unknown field '" + k + "' (frame, x_m, y_m, yaw_rad)");
      }
    }
    Ros2Frame f;
    if (!item["frame"] || !item["frame"].IsScalar() || item["frame"].Scalar().empty()) {
      fail("a frame needs its name (frame: sonar_0)");
    }
    f.name = item["frame"].Scalar();
    for (const Ros2Frame& other : frames) {
      if (other.name == f.name) {
        fail("frame '" + f.name + "' is listed twice");
      }
    }
    f.x_m = frame_number(values, item, "x_m");
    f.y_m = frame_number(values, item, "y_m");
    f.yaw_rad = frame_number(values, item, "yaw_rad");
    frames.push_back(f);
  }
  if (frames.size() >= core::kMaxReadings) {
    values.fail("dds.ros2.frames", "at most " + std::to_string(core::kMaxReadings - 1) + " frames");
  }
  return frames;
}

// A server id is one byte of the GUID prefix `fastdds discovery -i ID` gives its server.
constexpr std::size_t kMaxDiscoveryServers = 256;

// Parses the decimal number `text` (digits only, no leading zero) into `out` if <= `max`.
bool parse_decimal(std::string_view text, unsigned max, unsigned& out) {
  if (text.empty() || text.size() > 5 || (text.size() > 1 && text[0] == '0')) {
    return false;
  }
  unsigned v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') {
      return false;
    }
    v = v * 10 + static_cast<unsigned>(c - '0');
  }
  if (v > max) {
    return false;
  }
  out = v;
  return true;
}

// "ADDRESS[:PORT]" as a server, or why it is not one.
std::string discovery_server_problem(const std::string& entry, DiscoveryServer& server) {
  const std::size_t colon = entry.find(':');
  const std::string address = entry.substr(0, colon);
  std::array<unsigned, 4> octets{};
  std::size_t begin = 0;
  for (std::size_t i = 0; i < octets.size(); ++i) {
    const std::size_t dot = i < 3 ? address.find('.', begin) : address.size();
    if (dot == std::string::npos ||
        !parse_decimal(std::string_view(address).substr(begin, dot - begin), 255, octets[i])) {
      return "'" + entry + "': the address must be dotted IPv4, e.g. 10.0.0.5:11811";
    }
    begin = dot + 1;
  }
  if (octets[0] == 0 || octets[0] >= 224) {
    return "'" + entry + "': the address must be a unicast IPv4 address";
  }
  unsigned port = 11811;
  if (colon != std::string::npos &&
      (!parse_decimal(std::string_view(entry).substr(colon + 1), 65535, port) || port == 0)) {
    return "'" + entry + "': the port must be a number from 1 to 65535";
  }
  server.address = address;
  server.port = static_cast<std::uint16_t>(port);
  return "";
}

std::vector<DiscoveryServer> discovery_server_list(const params::ParamValues& values) {
  const std::string key = "dds.fastdds_discovery_servers";
  const YAML::Node node = values.section(key);
  std::vector<DiscoveryServer> servers;
  if (!node || node.IsNull()) {
    return servers;
  }
  if (!node.IsSequence()) {
    values.fail(key, "must be a list of \"ADDRESS:PORT\", e.g. [\"10.0.0.5:11811\"]");
  }
  for (const YAML::Node& item : node) {
    DiscoveryServer s;
    std::string why = item.IsScalar() ? discovery_server_problem(item.Scalar(), s)
                                      : "each server is a string \"ADDRESS:PORT\"";
    if (why.empty() && std::find(servers.begin(), servers.end(), s) != servers.end()) {
      why = "'" + item.Scalar() + "' is listed twice";
    }
    if (why.empty() && servers.size() == kMaxDiscoveryServers) {
      why = "at most " + std::to_string(kMaxDiscoveryServers) + " servers (ids 0 to 255)";
    }
    if (!why.empty()) {
      throw params::ConfigError(values.file(), params::line_of(item), key, why);
    }
    servers.push_back(s);
  }
  return servers;
}

Ros2Options ros2_options_from(const params::ParamValues& values) {
  Ros2Options r;
  r.namespaces = params::id_list(values, "dds.ros2.namespaces",
                                 [](const std::string& id) { return ros2::namespace_problem(id); });
  const YAML::Node inputs = values.section("dds.ros2.inputs");
  if (inputs && !inputs.IsNull()) {
    if (!inputs.IsSequence() || inputs.size() == 0) {
      values.fail("dds.ros2.inputs", "must be a list of scan and/or range, e.g. [range]");
    }
    r.read_scan = false;
    r.read_range = false;
    for (const YAML::Node& item : inputs) {
      const std::string v = item.IsScalar() ? item.Scalar() : std::string();
      if (v == "scan") {
        r.read_scan = true;
      } else if (v == "range") {
        r.read_range = true;
      } else {
        throw params::ConfigError(values.file(), params::line_of(item), "dds.ros2.inputs",
                                  "'" + v + "' is not an input (scan, range)");
      }
    }
  }
  r.frames = frame_list(values);
  r.twist_stamped = values.text("dds.ros2.cmd_vel") == "twist_stamped";
  r.goal_tolerance_m = values.real("dds.ros2.goal_tolerance_m");
  r.range_max_age_s = values.real("dds.ros2.range_max_age_s");
  return r;
}

}  // namespace

TransportOptions transport_options_from(const params::ParamValues& values, Role role,
                                        const std::string& backend_override) {
  TransportOptions o;
  o.role = role;
  o.backend = backend_override.empty() ? values.text("dds.backend") : backend_override;
  o.domain_id = static_cast<int>(values.integer("dds.domain_id"));
  const char* qos_key =
      o.backend == "cyclonedds" ? "dds.cyclonedds_config" : "dds.fastdds_profiles";
  o.qos_file = values.text(qos_key);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.qos_file, ec)) {
    values.fail(qos_key, "no such file: " + o.qos_file);
  }
  o.topic_prefix = values.text("dds.topic_prefix");
  if (o.topic_prefix.empty()) {
    values.fail("dds.topic_prefix", "must not be empty");
  }
  o.participant_name = values.text("dds.participant_name");
  o.shared_memory = values.boolean("dds.shared_memory");
  o.reply_on_receive = values.boolean("dds.reply_on_receive");
  o.hop_trace = values.boolean("dds.hop_trace");
  o.ownership_strength = static_cast<std::int32_t>(values.integer("dds.ownership_strength"));
  const std::string ownership = values.text("dds.command_ownership");
  o.exclusive_commands =
      ownership == "exclusive" || (ownership == "auto" && o.ownership_strength > 0);
  if (role == Role::kService && ownership == "shared" && o.ownership_strength > 0) {
    values.fail("dds.ownership_strength",
                "a strength needs exclusive ownership of the cmd topic, but "
                "dds.command_ownership is shared");
  }
  if (o.exclusive_commands && values.text("dds.profile") == "ros2") {
    values.fail(values.is_set("dds.ownership_strength") ? "dds.ownership_strength"
                                                        : "dds.command_ownership",
                "hot standby (exclusive ownership of the commands) needs dds.profile: fuzzynav");
  }
  if (role != Role::kService) {
    o.participant_name = std::string("fuzzynav_") + std::string(to_string(role));
  }
  o.fastdds_discovery_servers = discovery_server_list(values);
  if (!o.fastdds_discovery_servers.empty() && o.backend != "fastdds") {
    values.fail("dds.fastdds_discovery_servers",
                "a Fast DDS Discovery Server has Fast DDS clients only, but the backend is " +
                    o.backend + " (Cyclone DDS 0.10 discovers by SPDP: leave the list empty)");
  }
  o.profile = values.text("dds.profile") == "ros2" ? Profile::kRos2 : Profile::kFuzzynav;
  o.security = security_options_from(values, role, o.profile == Profile::kRos2);
  o.ros2 = ros2_options_from(values);
  if (o.profile == Profile::kRos2) {
    if (role != Role::kRobot && o.ros2.namespaces.empty()) {
      values.fail(values.is_set("dds.ros2.namespaces") ? "dds.ros2.namespaces" : "dds.profile",
                  "the ros2 profile needs the robots' namespaces (dds.ros2.namespaces), e.g. "
                  "[robot1, robot2]");
    }
  }
  return o;
}

TransportOptions load_transport_options(const std::string& config_path, Role role,
                                        const std::string& backend_override) {
  params::Schema schema;
  add_transport_params(schema);
  const std::string path =
      config_path.empty() ? find_default_config_file("fuzzynavd.yaml") : config_path;
  if (path.empty()) {
    // No config anywhere: defaults, with paths relative to the first config dir that has QoS.
    const std::string qos =
        default_qos_file(backend_override.empty() ? "fastdds" : backend_override);
    const std::string base = qos.empty() ? "." : params::parent_dir(params::parent_dir(qos));
    return transport_options_from(params::load_params(schema, YAML::Node(), "<defaults>", base),
                                  role, backend_override);
  }
  const YAML::Node file = params::load_yaml_file(path);
  YAML::Node only_dds(YAML::NodeType::Map);
  if (file.IsMap() && file["dds"]) {
    only_dds["dds"] = file["dds"];
  }
  return transport_options_from(
      params::load_params(schema, only_dds, path, params::parent_dir(path)), role,
      backend_override);
}

}  // namespace fuzzynav::server::transport
