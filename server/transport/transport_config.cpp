#include "server/transport/transport_config.hpp"

#include <filesystem>

#include "core/params/config_error.hpp"
#include "server/transport/config_search.hpp"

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
}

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
  if (role != Role::kService) {
    o.participant_name = std::string("fuzzynav_") + std::string(to_string(role));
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
