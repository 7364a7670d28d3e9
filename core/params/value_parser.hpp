#pragma once
// Internal to fuzzynav::params: the one scalar parser used for file values and for defaults.
#include <yaml-cpp/yaml.h>

#include <string>

#include "core/params/schema.hpp"

namespace fuzzynav::core::params::detail {

struct ParsedValue {
  double number = 0.0;
  bool flag = false;
  std::string text;
};

// Throws ConfigError(file, line, spec.key, what) when `node` does not satisfy `spec`; `line`
// is the key's line (a null value has no useful mark of its own).
ParsedValue parse_value(const ParamSpec& spec, const YAML::Node& node, const std::string& file,
                        const std::string& base_dir, int line);

}  // namespace fuzzynav::core::params::detail
