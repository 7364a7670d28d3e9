// config/qos/cyclonedds.xml: it loads, it sets the same QoS as config/qos/fastdds_profiles.xml
// for every endpoint (so mixed-vendor pairings match as same-vendor ones do), and bad files are
// refused with file:line.
#include "server/cyclonedds/cyclone_config.hpp"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "server/transport/backends.hpp"
#include "tests/interop/interop_support.hpp"
#include "tests/support/domain_ids.hpp"

namespace fuzzynav::interop {
namespace {

namespace cy = server::cyclonedds;
namespace tr = server::transport;
using tr::kTopics;
using tr::Topic;

// A duration element of the Fast DDS schema (<sec>, <nanosec>, or DURATION_INFINITY).
double fastdds_seconds(const tinyxml2::XMLElement* d) {
  if (d == nullptr) {
    return cy::kInfinite_s;
  }
  double s = 0.0;
  if (const auto* sec = d->FirstChildElement("sec")) {
    s += sec->DoubleText();
  }
  if (const auto* ns = d->FirstChildElement("nanosec")) {
    s += ns->DoubleText() * 1e-9;
  }
  return s;
}

const char* text_of(const tinyxml2::XMLElement* e, const char* fallback) {
  return e != nullptr && e->GetText() != nullptr ? e->GetText() : fallback;
}

// The Fast DDS profile "<topic>_writer|_reader" in the terms of cy::EndpointQos (Fast DDS
// defaults where the profile says nothing).
cy::EndpointQos fastdds_profile(const tinyxml2::XMLElement& profiles, const std::string& name,
                                bool writer) {
  const char* tag = writer ? "data_writer" : "data_reader";
  for (const auto* e = profiles.FirstChildElement(tag); e != nullptr;
       e = e->NextSiblingElement(tag)) {
    if (name != e->Attribute("profile_name")) {
      continue;
    }
    cy::EndpointQos q;
    q.present = true;
    const auto* qos = e->FirstChildElement("qos");
    const auto* rel = qos->FirstChildElement("reliability");
    const std::string kind = text_of(rel ? rel->FirstChildElement("kind") : nullptr,
                                     writer ? "RELIABLE" : "BEST_EFFORT");
    q.reliability = kind == "RELIABLE" ? cy::Reliability::kReliable : cy::Reliability::kBestEffort;
    if (rel != nullptr && rel->FirstChildElement("max_blocking_time") != nullptr) {
      q.max_blocking_s = fastdds_seconds(rel->FirstChildElement("max_blocking_time"));
    }
    const auto* dur = qos->FirstChildElement("durability");
    q.durability = std::string(text_of(dur ? dur->FirstChildElement("kind") : nullptr,
                                       "VOLATILE")) == "TRANSIENT_LOCAL"
                       ? cy::Durability::kTransientLocal
                       : cy::Durability::kVolatile;
    const auto* deadline = qos->FirstChildElement("deadline");
    q.deadline_s = fastdds_seconds(deadline ? deadline->FirstChildElement("period") : nullptr);
    const auto* live = qos->FirstChildElement("liveliness");
    q.lease_s = fastdds_seconds(live ? live->FirstChildElement("lease_duration") : nullptr);
    const auto* own = qos->FirstChildElement("ownership");
    q.exclusive = std::string(text_of(own ? own->FirstChildElement("kind") : nullptr, "SHARED")) ==
                  "EXCLUSIVE";
    const std::string live_kind =
        text_of(live ? live->FirstChildElement("kind") : nullptr, "AUTOMATIC");
    q.liveliness = live_kind == "AUTOMATIC"               ? cy::Liveliness::kAutomatic
                   : live_kind == "MANUAL_BY_PARTICIPANT" ? cy::Liveliness::kManualByParticipant
                                                          : cy::Liveliness::kManualByTopic;
    const auto* hist = e->FirstChildElement("topic");
    hist = hist ? hist->FirstChildElement("historyQos") : nullptr;
    EXPECT_STREQ(text_of(hist ? hist->FirstChildElement("kind") : nullptr, "KEEP_LAST"),
                 "KEEP_LAST")
        << name;
    q.history_depth =
        hist && hist->FirstChildElement("depth") ? hist->FirstChildElement("depth")->IntText() : 1;
    return q;
  }
  ADD_FAILURE() << "no Fast DDS profile " << name;
  return {};
}

// The Cyclone endpoint q sets what the Fast DDS profile f sets.
void expect_same_qos(const cy::EndpointQos& q, const cy::EndpointQos& f, bool writer) {
  EXPECT_EQ(q.exclusive, f.exclusive);
  EXPECT_EQ(q.reliability, f.reliability);
  EXPECT_EQ(q.durability, f.durability);
  EXPECT_EQ(q.history_depth, f.history_depth);
  EXPECT_DOUBLE_EQ(q.deadline_s, f.deadline_s);
  EXPECT_EQ(q.liveliness, f.liveliness);
  EXPECT_DOUBLE_EQ(q.lease_s, f.lease_s);
  if (writer && q.reliability == cy::Reliability::kReliable) {
    EXPECT_DOUBLE_EQ(q.max_blocking_s, f.max_blocking_s);
  }
}

TEST(CycloneConfig, ShippedFileLoads) {
  const cy::CycloneConfig c = cy::load_cyclone_config(qos_file_of("cyclonedds"));
  EXPECT_EQ(c.domain_xml.rfind("<CycloneDDS", 0), 0U) << c.domain_xml.substr(0, 40);
  EXPECT_NE(c.domain_xml.find("127.0.0.1"), std::string::npos);
  EXPECT_NE(c.domain_xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_EQ(c.writer(Topic::kSonar).reliability, cy::Reliability::kBestEffort);
  EXPECT_EQ(c.writer(Topic::kGoal).durability, cy::Durability::kTransientLocal);
  EXPECT_DOUBLE_EQ(c.reader(Topic::kCommand).deadline_s, 0.5);
  EXPECT_EQ(c.writer(Topic::kStatus).deadline_s, cy::kInfinite_s);
  EXPECT_EQ(c.writer(Topic::kDebug).reliability, cy::Reliability::kBestEffort);
  EXPECT_EQ(c.reader(Topic::kDebug).deadline_s, cy::kInfinite_s);
}

TEST(CycloneConfig, QosEqualsTheFastDdsProfilesEndpointForEndpoint) {
  const cy::CycloneConfig c = cy::load_cyclone_config(qos_file_of("cyclonedds"));
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(qos_file_of("fastdds").c_str()), tinyxml2::XML_SUCCESS);
  const auto* profiles = doc.RootElement()->FirstChildElement("profiles");
  ASSERT_NE(profiles, nullptr);
  for (Topic t : kTopics) {
    for (bool writer : {true, false}) {
      const std::string name = std::string(to_string(t)) + (writer ? "_writer" : "_reader");
      SCOPED_TRACE(name);
      const cy::EndpointQos f = fastdds_profile(*profiles, name, writer);
      const cy::EndpointQos& q = writer ? c.writer(t) : c.reader(t);
      EXPECT_FALSE(q.exclusive);
      expect_same_qos(q, f, writer);
    }
  }
}

// The hot standby's variant of the cmd endpoints (ownership="exclusive" here,
// cmd_exclusive_writer/_reader there): the same QoS, EXCLUSIVE ownership, a short deadline and
// a manual-by-topic lease (the failover's bound on either vendor's reader); only cmd has one.
TEST(CycloneConfig, ExclusiveCommandVariantEqualsTheFastDdsProfiles) {
  const cy::CycloneConfig c = cy::load_cyclone_config(qos_file_of("cyclonedds"));
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(qos_file_of("fastdds").c_str()), tinyxml2::XML_SUCCESS);
  const auto* profiles = doc.RootElement()->FirstChildElement("profiles");
  ASSERT_NE(profiles, nullptr);
  tr::TransportOptions exclusive;
  exclusive.exclusive_commands = true;
  const tr::TransportOptions shared;
  for (bool writer : {true, false}) {
    const std::string name = tr::qos_profile_name(
        exclusive, Topic::kCommand, writer ? tr::Direction::kWriter : tr::Direction::kReader);
    EXPECT_EQ(name, writer ? "cmd_exclusive_writer" : "cmd_exclusive_reader");
    SCOPED_TRACE(name);
    const cy::EndpointQos f = fastdds_profile(*profiles, name, writer);
    const cy::EndpointQos& q = c.endpoint(Topic::kCommand, writer, exclusive);
    EXPECT_TRUE(q.exclusive);
    expect_same_qos(q, f, writer);
    EXPECT_EQ(q.liveliness, cy::Liveliness::kManualByTopic);
    EXPECT_LT(q.deadline_s, 0.1);  // the failover's bound, with a 50 ms control period
    EXPECT_LT(q.lease_s, 0.1);
    // Without exclusive_commands the shared endpoints stay as they were.
    EXPECT_FALSE(c.endpoint(Topic::kCommand, writer, shared).exclusive);
    EXPECT_EQ(tr::qos_profile_name(shared, Topic::kCommand,
                                   writer ? tr::Direction::kWriter : tr::Direction::kReader),
              writer ? "cmd_writer" : "cmd_reader");
    // Other topics have no exclusive variant: their endpoints are the shared ones.
    EXPECT_FALSE(c.endpoint(Topic::kStatus, writer, exclusive).exclusive);
  }
}

// Writes `text` to a temporary file and returns its path.
class TempFile {
 public:
  explicit TempFile(const std::string& text)
      : path_(::testing::TempDir() + "cyclone_" + std::to_string(++counter_) + ".xml") {
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

std::string load_error(const std::string& text, std::string* path = nullptr) {
  const TempFile f(text);
  if (path != nullptr) {
    *path = f.path();
  }
  try {
    (void)cy::load_cyclone_config(f.path());
  } catch (const tr::TransportError& e) {
    return e.what();
  }
  return "";
}

std::string all_endpoints_but(const std::string& skip, const std::string& extra = "") {
  std::string xml;
  for (Topic t : kTopics) {
    for (const char* kind : {"writer", "reader"}) {
      const std::string key = std::string(kind) + ":" + std::string(to_string(t));
      if (key != skip) {
        xml += std::string("    <") + kind + " topic=\"" + std::string(to_string(t)) +
               "\" reliability=\"reliable\" durability=\"volatile\" history_depth=\"1\"" +
               (key == "writer:cmd" ? extra : "") + "/>\n";
      }
    }
  }
  return xml;
}

std::string file_with(const std::string& endpoints) {
  return "<fuzzynav_cyclonedds>\n  <CycloneDDS/>\n  <qos>\n" + endpoints +
         "  </qos>\n</fuzzynav_cyclonedds>\n";
}

TEST(CycloneConfig, BadFilesNameFileAndLine) {
  std::string path;
  EXPECT_EQ(load_error(file_with(all_endpoints_but(""))), "");

  // <qos> opens on line 3; endpoints start on line 4 in the order sonar w/r, pose w/r, ...
  std::string e = load_error(file_with(all_endpoints_but("", " colour=\"red\"")), &path);
  EXPECT_EQ(e, path + ":10: unknown attribute 'colour' of <writer>");

  e = load_error(file_with(all_endpoints_but("", " deadline_s=\"-1\"")), &path);
  EXPECT_EQ(e, path + ":10: deadline_s: expected a positive number of seconds, got '-1'");

  e = load_error(file_with(all_endpoints_but("", " deadline_s=\"0.1x\"")), &path);
  EXPECT_NE(e.find(path + ":10: deadline_s"), std::string::npos) << e;

  e = load_error(file_with(all_endpoints_but("reader:status")), &path);
  EXPECT_EQ(e, path + ":3: <qos> has no <reader topic=\"status\">");

  e = load_error(file_with(all_endpoints_but("") + "    <reader topic=\"odom\"/>\n"), &path);
  EXPECT_EQ(e,
            path + ":16: unknown topic 'odom' (sonar, pose, goal, cmd, status or planner_debug)");

  e = load_error(
      file_with(all_endpoints_but("") + "    <writer topic=\"sonar\" reliability=\"reliable\" "
                                        "durability=\"volatile\" history_depth=\"1\"/>\n"),
      &path);
  EXPECT_EQ(e, path + ":16: second <writer> for topic 'sonar' (first at line 4)");

  // ownership="exclusive": the cmd topic only, once per kind; a file without it still loads,
  // and only a hot standby asks for it.
  const std::string exclusive_cmd =
      "    <writer topic=\"cmd\" ownership=\"exclusive\" reliability=\"reliable\" "
      "durability=\"volatile\" history_depth=\"1\"/>\n";
  EXPECT_EQ(load_error(file_with(all_endpoints_but("") + exclusive_cmd)), "");
  e = load_error(file_with(all_endpoints_but("") + exclusive_cmd + exclusive_cmd), &path);
  EXPECT_EQ(e, path +
                   ":17: second <writer> for topic 'cmd' with ownership=\"exclusive\" (first at "
                   "line 16)");
  e = load_error(
      file_with(all_endpoints_but("") + "    <reader topic=\"pose\" ownership=\"exclusive\" "
                                        "reliability=\"reliable\" durability=\"volatile\" "
                                        "history_depth=\"1\"/>\n"),
      &path);
  EXPECT_EQ(e, path + ":16: ownership=\"exclusive\" is for the cmd topic only");
  {
    const TempFile f(file_with(all_endpoints_but("")));
    const cy::CycloneConfig c = cy::load_cyclone_config(f.path());
    tr::TransportOptions exclusive;
    exclusive.exclusive_commands = true;
    try {
      (void)c.endpoint(Topic::kCommand, false, exclusive);
      ADD_FAILURE() << "no exclusive reader in the file, yet one was returned";
    } catch (const tr::TransportError& err) {
      EXPECT_NE(std::string(err.what()).find("ownership=\"exclusive\""), std::string::npos)
          << err.what();
    }
  }

  e = load_error(file_with("    <writer topic=\"sonar\" reliability=\"sometimes\"/>\n"), &path);
  EXPECT_EQ(e, path + ":4: reliability: 'sometimes' is not one of best_effort | reliable");

  e = load_error("<fuzzynav_cyclonedds>\n  <qos>\n</fuzzynav_cyclonedds>\n", &path);
  EXPECT_EQ(e.rfind(path + ":2: malformed XML: ", 0), 0U) << e;  // tinyxml2's line

  e = load_error("<dds/>\n", &path);
  EXPECT_EQ(e, path + ":1: expected the root element <fuzzynav_cyclonedds>");

  const std::string missing = "/nonexistent/cyclonedds.xml";
  try {
    (void)cy::load_cyclone_config(missing);
    FAIL();
  } catch (const tr::TransportError& err) {
    EXPECT_EQ(std::string(err.what()).rfind(missing + ":", 0), 0U) << err.what();
  }
}

// Cyclone's own part is checked by Cyclone itself when the transport starts.
TEST(CycloneConfig, CycloneRejectsABadDomainSectionAtStart) {
  std::ostringstream buffer;
  buffer << std::ifstream(qos_file_of("cyclonedds")).rdbuf();
  std::string text = buffer.str();
  const std::string good = "<AllowMulticast>false</AllowMulticast>";
  const auto at = text.find(good);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, good.size(), "<AllowMulticast>sometimes</AllowMulticast>");
  const TempFile f(text);
  TransportOptions o = options_for("cyclonedds", Role::kService, 230);
  o.qos_file = f.path();
  auto t = server::cyclonedds::make_cyclonedds_transport(o);
  try {
    t->start();
    FAIL() << "Cyclone accepted AllowMulticast=sometimes";
  } catch (const tr::TransportError& err) {
    EXPECT_NE(std::string(err.what()).find(f.path() + ": Cyclone DDS rejected"), std::string::npos)
        << err.what();
  }
}

// One Cyclone domain per process and domain id: a second configuration for it is refused by
// name instead of being silently ignored; the same one is shared.
TEST(CycloneConfig, OneConfigurationPerDomainAndProcess) {
  constexpr int kDomain = fuzzynav::testing::domains::kCycloneConfig[0];
  auto first = server::cyclonedds::make_cyclonedds_transport(
      options_for("cyclonedds", Role::kService, kDomain));
  first->start();
  auto same = server::cyclonedds::make_cyclonedds_transport(
      options_for("cyclonedds", Role::kRobot, kDomain));
  EXPECT_NO_THROW(same->start());

  std::ostringstream buffer;
  buffer << std::ifstream(qos_file_of("cyclonedds")).rdbuf();
  std::string text = buffer.str();
  const std::string index = "<MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>";
  ASSERT_NE(text.find(index), std::string::npos);
  text.replace(text.find(index), index.size(),
               "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>");
  const TempFile other(text);
  TransportOptions o = options_for("cyclonedds", Role::kOperator, kDomain);
  o.qos_file = other.path();
  auto third = server::cyclonedds::make_cyclonedds_transport(o);
  try {
    third->start();
    FAIL() << "a second configuration for domain " << kDomain << " was accepted";
  } catch (const tr::TransportError& err) {
    EXPECT_EQ(std::string(err.what()),
              other.path() +
                  ": Cyclone DDS domain 229 already runs in this process with another "
                  "configuration");
  }
  same->stop();
  first->stop();
  // Once the last user is gone the domain can be configured afresh.
  EXPECT_NO_THROW(third->start());
  third->stop();
}

}  // namespace
}  // namespace fuzzynav::interop
