#pragma once
// Loads a YAML mapping against a Schema. The whole file is validated before anything is
// returned: unknown keys, wrong types, values out of bounds and YAML syntax errors all throw
// ConfigError with "FILE:LINE: key: what" (yaml-cpp marks give the line).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/params/config_error.hpp"
#include "core/params/schema.hpp"

namespace fuzzynav::core::params {

// The validated values of one file; immutable once loaded. Reading a key that is not in the
// schema, or with the wrong type, throws std::logic_error (a programming error).
class ParamValues {
 public:
  double real(std::string_view key) const;
  std::int64_t integer(std::string_view key) const;
  bool boolean(std::string_view key) const;
  // kChoice, kText and kPath (already resolved against the file's folder).
  const std::string& text(std::string_view key) const;
  YAML::Node section(std::string_view key) const;  // null node when absent

  bool is_set(std::string_view key) const;  // given in the file (not defaulted)
  int line(std::string_view key) const;     // 1-based line in the file; 0 when defaulted
  const std::string& file() const noexcept { return file_; }
  const std::string& base_dir() const noexcept { return base_dir_; }

  // For cross-key checks by the caller (e.g. low threshold below high threshold).
  [[noreturn]] void fail(std::string_view key, const std::string& reason) const;

 private:
  friend ParamValues load_params(const Schema&, const YAML::Node&, const std::string&,
                                 const std::string&);
  struct Value {
    ParamType type = ParamType::kReal;
    double number = 0.0;
    bool flag = false;
    std::string text;
    YAML::Node node;
    int line = 0;
    bool set = false;
  };
  const Value& get(std::string_view key, ParamType type) const;

  std::string file_;
  std::string base_dir_;
  std::map<std::string, Value, std::less<>> values_;
};

// Parses `path` as YAML; a missing file or a syntax error becomes a ConfigError.
YAML::Node load_yaml_file(const std::string& path);

// Validates `root` (a mapping, or null for "all defaults") against the schema. `file` names
// the source in errors; relative kPath values are resolved against `base_dir`.
ParamValues load_params(const Schema& schema, const YAML::Node& root, const std::string& file,
                        const std::string& base_dir);

// load_yaml_file + load_params with base_dir = the file's folder.
ParamValues load_params_file(const Schema& schema, const std::string& path);

// The folder of `path` ("." when it has none).
std::string parent_dir(const std::string& path);

// Line (1-based) of a YAML node, 0 when it has no mark.
int line_of(const YAML::Node& node) noexcept;

// A section key (kSection) holding a YAML list of distinct ids, e.g. [robot1, robot2]; absent
// or null: none. `problem(id)` says why an id is refused ("" when it is fine); a non-scalar
// item, a repeated id or a refused one is a ConfigError at the item's line.
std::vector<std::string> id_list(const ParamValues& values, const std::string& key,
                                 const std::function<std::string(const std::string&)>& problem);

}  // namespace fuzzynav::core::params
