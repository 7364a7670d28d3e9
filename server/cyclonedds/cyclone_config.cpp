#include "server/cyclonedds/cyclone_config.hpp"

#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

namespace fuzzynav::server::cyclonedds {

namespace {

using transport::kTopics;
using transport::Topic;
using transport::TransportError;

class Parser {
 public:
  explicit Parser(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw TransportError(path_ + ":" + std::to_string(line) + ": " + what);
  }

  double seconds(const tinyxml2::XMLAttribute& a) const {
    const std::string_view text = a.Value();
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v <= 0.0) {
      fail(a.GetLineNum(), std::string(a.Name()) +
                               ": expected a positive number of seconds, got '" +
                               std::string(text) + "'");
    }
    return v;
  }

  std::int32_t depth(const tinyxml2::XMLAttribute& a) const {
    const std::string_view text = a.Value();
    std::int32_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || v < 1 || v > 1000) {
      fail(a.GetLineNum(),
           "history_depth: expected an integer in [1, 1000], got '" + std::string(text) + "'");
    }
    return v;
  }

  template <class Enum, std::size_t N>
  Enum choice(const tinyxml2::XMLAttribute& a,
              const std::array<std::pair<std::string_view, Enum>, N>& options) const {
    std::string allowed;
    for (const auto& [name, value] : options) {
      if (name == a.Value()) {
        return value;
      }
      allowed += (allowed.empty() ? "" : " | ") + std::string(name);
    }
    fail(a.GetLineNum(), std::string(a.Name()) + ": '" + a.Value() + "' is not one of " + allowed);
  }

  EndpointQos endpoint(const tinyxml2::XMLElement& e) const {
    EndpointQos q;
    q.present = true;
    q.line = e.GetLineNum();
    bool has_reliability = false;
    bool has_durability = false;
    bool has_depth = false;
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a != nullptr; a = a->Next()) {
      const std::string_view name = a->Name();
      if (name == "topic") {
        continue;
      }
      if (name == "ownership") {
        q.exclusive = choice(*a, std::array{std::pair{std::string_view("shared"), false},
                                            std::pair{std::string_view("exclusive"), true}});
        continue;
      }
      if (name == "reliability") {
        q.reliability = choice(
            *a, std::array{std::pair{std::string_view("best_effort"), Reliability::kBestEffort},
                           std::pair{std::string_view("reliable"), Reliability::kReliable}});
        has_reliability = true;
      } else if (name == "max_blocking_s") {
        q.max_blocking_s = seconds(*a);
      } else if (name == "durability") {
        q.durability = choice(
            *a, std::array{
                    std::pair{std::string_view("volatile"), Durability::kVolatile},
                    std::pair{std::string_view("transient_local"), Durability::kTransientLocal}});
        has_durability = true;
      } else if (name == "history_depth") {
        q.history_depth = depth(*a);
        has_depth = true;
      } else if (name == "deadline_s") {
        q.deadline_s = seconds(*a);
      } else if (name == "liveliness") {
        q.liveliness = choice(
            *a,
            std::array{std::pair{std::string_view("automatic"), Liveliness::kAutomatic},
                       std::pair{std::string_view("manual_by_participant"),
                                 Liveliness::kManualByParticipant},
                       std::pair{std::string_view("manual_by_topic"), Liveliness::kManualByTopic}});
      } else if (name == "lease_s") {
        q.lease_s = seconds(*a);
      } else {
        fail(a->GetLineNum(),
             "unknown attribute '" + std::string(name) + "' of <" + e.Name() + ">");
      }
    }
    if (!has_reliability || !has_durability || !has_depth) {
      fail(q.line, std::string("<") + e.Name() +
                       "> needs reliability, durability and history_depth (QoS is explicit here)");
    }
    return q;
  }

  Topic topic(const tinyxml2::XMLElement& e) const {
    const char* name = e.Attribute("topic");
    if (name == nullptr) {
      fail(e.GetLineNum(), std::string("<") + e.Name() + "> needs a topic attribute");
    }
    for (Topic t : kTopics) {
      if (transport::to_string(t) == name) {
        return t;
      }
    }
    fail(e.GetLineNum(), std::string("unknown topic '") + name +
                             "' (sonar, pose, goal, cmd, status or planner_debug)");
  }

  void qos(const tinyxml2::XMLElement& section, CycloneConfig& config) const {
    for (const tinyxml2::XMLElement* e = section.FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string_view kind = e->Name();
      if (kind != "writer" && kind != "reader") {
        fail(e->GetLineNum(), "unknown element <" + std::string(kind) + "> in <qos>");
      }
      const Topic t = topic(*e);
      const EndpointQos q = endpoint(*e);
      if (q.exclusive && t != Topic::kCommand) {
        fail(e->GetLineNum(), "ownership=\"exclusive\" is for the cmd topic only");
      }
      auto& table = kind == "writer" ? (q.exclusive ? config.exclusive_writers : config.writers)
                                     : (q.exclusive ? config.exclusive_readers : config.readers);
      EndpointQos& slot = table[static_cast<std::size_t>(t)];
      if (slot.present) {
        fail(e->GetLineNum(), "second <" + std::string(kind) + "> for topic '" +
                                  e->Attribute("topic") + "'" +
                                  (q.exclusive ? " with ownership=\"exclusive\"" : "") +
                                  " (first at line " + std::to_string(slot.line) + ")");
      }
      slot = q;
    }
    for (Topic t : kTopics) {
      for (const auto* kind : {"writer", "reader"}) {
        const auto& table = std::strcmp(kind, "writer") == 0 ? config.writers : config.readers;
        if (!table[static_cast<std::size_t>(t)].present) {
          fail(section.GetLineNum(), std::string("<qos> has no <") + kind + " topic=\"" +
                                         std::string(transport::to_string(t)) + "\">");
        }
      }
    }
  }

 private:
  std::string path_;
};

}  // namespace

const EndpointQos& CycloneConfig::endpoint(Topic t, bool writer,
                                           const transport::TransportOptions& options) const {
  const auto i = static_cast<std::size_t>(t);
  if (t != Topic::kCommand || !options.exclusive_commands) {
    return writer ? writers[i] : readers[i];
  }
  const EndpointQos& q = writer ? exclusive_writers[i] : exclusive_readers[i];
  if (!q.present) {
    throw TransportError(path + ": no <" + (writer ? "writer" : "reader") +
                         " topic=\"cmd\" ownership=\"exclusive\"> for the hot standby "
                         "(dds.ownership_strength / dds.command_ownership)");
  }
  return q;
}

CycloneConfig load_cyclone_config(const std::string& path) {
  const Parser parser(path);
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    const int line = doc.ErrorLineNum();
    throw TransportError(path + ":" + std::to_string(line) + ": " +
                         (doc.ErrorID() == tinyxml2::XML_ERROR_FILE_NOT_FOUND
                              ? std::string("cannot open the Cyclone DDS configuration")
                              : "malformed XML: " + std::string(doc.ErrorStr())));
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string_view(root->Name()) != "fuzzynav_cyclonedds") {
    parser.fail(root == nullptr ? 1 : root->GetLineNum(),
                "expected the root element <fuzzynav_cyclonedds>");
  }
  CycloneConfig config;
  config.path = path;
  const tinyxml2::XMLElement* qos = nullptr;
  for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const std::string_view name = e->Name();
    if (name == "CycloneDDS" && config.domain_xml.empty()) {
      tinyxml2::XMLPrinter printer(nullptr, /*compact=*/true);
      e->Accept(&printer);
      config.domain_xml = printer.CStr();
    } else if (name == "qos" && qos == nullptr) {
      qos = e;
    } else {
      parser.fail(e->GetLineNum(), "unexpected element <" + std::string(name) +
                                       "> (one <CycloneDDS> and one <qos> are allowed)");
    }
  }
  if (config.domain_xml.empty()) {
    parser.fail(root->GetLineNum(), "no <CycloneDDS> element (Cyclone's own configuration)");
  }
  if (qos == nullptr) {
    parser.fail(root->GetLineNum(), "no <qos> element");
  }
  parser.qos(*qos, config);
  return config;
}

}  // namespace fuzzynav::server::cyclonedds
