#pragma once
// One parameter schema for every YAML configuration of fuzzynav: each key carries its type,
// SI unit, inclusive bounds, default and a one-line doc. Defaults are YAML text parsed by the
// same code as the file, so a default outside its own bounds fails when the schema is built.
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fuzzynav::core::params {

enum class ParamType : std::uint8_t {
  kReal,     // finite double within [min, max]
  kInteger,  // whole number within [min, max]
  kBool,     // true/false (YAML 1.1 spellings accepted by yaml-cpp: yes/no/on/off)
  kChoice,   // one of `choices`
  kPath,     // file path; relative paths are resolved against the config file's folder
  kText,     // free text
  kSection,  // any YAML subtree, validated by the caller (e.g. a list of robots)
};

std::string_view to_string(ParamType t) noexcept;

struct ParamSpec {
  std::string key;  // dotted path into nested mappings, e.g. "robot.radius_m"
  ParamType type = ParamType::kReal;
  std::string unit;  // SI unit ("m", "m/s", "rad"); empty when dimensionless
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::string default_value;  // YAML scalar text; ignored when required
  std::string doc;            // one line
  std::vector<std::string> choices;
  bool required = false;
};

// Builders that read like a table row.
ParamSpec real(std::string key, std::string unit, double min, double max, double def,
               std::string doc);
ParamSpec integer(std::string key, std::string unit, std::int64_t min, std::int64_t max,
                  std::int64_t def, std::string doc);
ParamSpec boolean(std::string key, bool def, std::string doc);
ParamSpec choice(std::string key, std::vector<std::string> choices, std::string def,
                 std::string doc);
ParamSpec path(std::string key, std::string def, std::string doc);
ParamSpec text(std::string key, std::string def, std::string doc);
ParamSpec section(std::string key, std::string doc);

class Schema {
 public:
  // Throws std::logic_error on a duplicate key, a key that is also a prefix of another, or a
  // default that does not satisfy the spec: these are programming errors.
  Schema& add(ParamSpec spec);

  const ParamSpec* find(std::string_view key) const noexcept;
  // True when `prefix` names a mapping that holds schema keys ("robot" for "robot.radius_m").
  bool is_prefix(std::string_view prefix) const noexcept;
  std::span<const ParamSpec> specs() const noexcept { return specs_; }
  // Closest known key to a misspelt one (for "did you mean"), empty if none is close.
  std::string closest_key(std::string_view key) const;
  // Reference table (Markdown): key, type, unit, bounds, default, doc.
  std::string markdown() const;

 private:
  std::vector<ParamSpec> specs_;
};

}  // namespace fuzzynav::core::params
