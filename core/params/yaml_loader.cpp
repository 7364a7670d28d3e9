#include "core/params/yaml_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/params/value_parser.hpp"

namespace fuzzynav::core::params {

namespace {

std::string format_error(const std::string& file, int line, const std::string& key,
                         const std::string& reason) {
  // Appends only: GCC 12 reports a false -Wrestrict on `"literal" + std::string` here.
  std::string out = file;
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ");
  if (!key.empty()) out.append(key).append(": ");
  return out.append(reason);
}

std::string node_kind(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
  }
  return "?";
}

std::string bound_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, std::string reason)
    : std::runtime_error(format_error(file, line, key, reason)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

std::vector<std::string> id_list(const ParamValues& values, const std::string& key,
                                 const std::function<std::string(const std::string&)>& problem) {
  const YAML::Node node = values.section(key);
  std::vector<std::string> ids;
  if (!node || node.IsNull()) {
    return ids;
  }
  if (!node.IsSequence()) {
    values.fail(key, "must be a list of robot ids, e.g. [robot1, robot2]");
  }
  for (const YAML::Node& item : node) {
    const std::string id = item.IsScalar() ? item.Scalar() : std::string();
    std::string why = item.IsScalar() ? problem(id) : "not a robot id";
    if (why.empty() && std::find(ids.begin(), ids.end(), id) != ids.end()) {
      why = "robot id '" + id + "' is listed twice";
    }
    if (!why.empty()) {
      throw ConfigError(values.file(), line_of(item), key, why);
    }
    ids.push_back(id);
  }
  return ids;
}

int line_of(const YAML::Node& node) noexcept {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

std::string parent_dir(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

namespace detail {

ParsedValue parse_value(const ParamSpec& spec, const YAML::Node& node, const std::string& file,
                        const std::string& base_dir, int line) {
  auto fail = [&](const std::string& reason) -> ConfigError {
    return ConfigError(file, line, spec.key, reason);
  };
  ParsedValue out;
  if (spec.type == ParamType::kSection) return out;
  if (!node.IsScalar()) {
    throw fail("expected a " + std::string(to_string(spec.type)) + ", got " + node_kind(node));
  }
  const std::string& scalar = node.Scalar();
  switch (spec.type) {
    case ParamType::kReal:
    case ParamType::kInteger: {
      const bool whole = spec.type == ParamType::kInteger;
      try {
        out.number = whole ? static_cast<double>(node.as<long long>()) : node.as<double>();
      } catch (const YAML::Exception&) {
        throw fail(std::string("expected ") + (whole ? "an integer" : "a number") + ", got '" +
                   scalar + "'");
      }
      if (!std::isfinite(out.number)) throw fail("must be finite, got '" + scalar + "'");
      if (out.number < spec.min || out.number > spec.max) {
        throw fail(scalar + (spec.unit.empty() ? "" : " " + spec.unit) + " is out of range [" +
                   bound_text(spec.min) + ", " + bound_text(spec.max) + "]");
      }
      break;
    }
    case ParamType::kBool:
      try {
        out.flag = node.as<bool>();
      } catch (const YAML::Exception&) {
        throw fail("expected true or false, got '" + scalar + "'");
      }
      break;
    case ParamType::kChoice: {
      std::string all;
      for (const std::string& c : spec.choices) {
        if (c == scalar) {
          out.text = scalar;
          return out;
        }
        all += (all.empty() ? "" : "|") + c;
      }
      throw fail("'" + scalar + "' is not one of " + all);
    }
    case ParamType::kPath: {
      if (scalar.empty()) throw fail("empty path");
      std::filesystem::path p(scalar);
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      out.text = p.lexically_normal().string();
      break;
    }
    case ParamType::kText:
      out.text = scalar;
      break;
    case ParamType::kSection:
      break;
  }
  return out;
}

}  // namespace detail

const ParamValues::Value& ParamValues::get(std::string_view key, ParamType type) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("params: no key " + std::string(key));
  const ParamType actual = it->second.type;
  const bool textual =
      type == ParamType::kText && (actual == ParamType::kChoice || actual == ParamType::kPath);
  if (actual != type && !textual) {
    throw std::logic_error("params: key " + std::string(key) + " is a " +
                           std::string(to_string(actual)) + ", read as " +
                           std::string(to_string(type)));
  }
  return it->second;
}

double ParamValues::real(std::string_view key) const {
  const auto it = values_.find(key);
  if (it != values_.end() && it->second.type == ParamType::kInteger) {
    return it->second.number;
  }
  return get(key, ParamType::kReal).number;
}

std::int64_t ParamValues::integer(std::string_view key) const {
  return static_cast<std::int64_t>(get(key, ParamType::kInteger).number);
}

bool ParamValues::boolean(std::string_view key) const {
  return get(key, ParamType::kBool).flag;
}

const std::string& ParamValues::text(std::string_view key) const {
  return get(key, ParamType::kText).text;
}

YAML::Node ParamValues::section(std::string_view key) const {
  return get(key, ParamType::kSection).node;
}

bool ParamValues::is_set(std::string_view key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("params: no key " + std::string(key));
  return it->second.set;
}

int ParamValues::line(std::string_view key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("params: no key " + std::string(key));
  return it->second.line;
}

void ParamValues::fail(std::string_view key, const std::string& reason) const {
  throw ConfigError(file_, line(key), std::string(key), reason);
}

YAML::Node load_yaml_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw ConfigError(path, 0, "", "cannot open file");
  }
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "", e.msg);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, 0, "", "cannot read file");
  }
}

namespace {

struct Walker {
  const Schema& schema;
  const std::string& file;
  const std::string& base_dir;

  template <typename Value>
  void walk(const YAML::Node& map, const std::string& prefix,
            std::map<std::string, Value, std::less<>>& out) const {
    if (!map.IsMap()) {
      throw ConfigError(file, line_of(map), prefix, "expected a mapping, got " + node_kind(map));
    }
    for (const auto& entry : map) {
      const YAML::Node& key_node = entry.first;
      if (!key_node.IsScalar()) {
        throw ConfigError(file, line_of(key_node), prefix, "keys must be plain names");
      }
      const std::string key = prefix.empty() ? key_node.Scalar() : prefix + "." + key_node.Scalar();
      if (const ParamSpec* spec = schema.find(key)) {
        auto& slot = out[key];
        if (slot.set) throw ConfigError(file, line_of(key_node), key, "given twice");
        const detail::ParsedValue parsed =
            detail::parse_value(*spec, entry.second, file, base_dir, line_of(key_node));
        slot.number = parsed.number;
        slot.flag = parsed.flag;
        slot.text = parsed.text;
        slot.node = entry.second;
        slot.line = line_of(key_node);
        slot.set = true;
      } else if (schema.is_prefix(key)) {
        walk(entry.second, key, out);
      } else {
        const std::string near = schema.closest_key(key);
        throw ConfigError(file, line_of(key_node), key,
                          "unknown key" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
    }
  }
};

}  // namespace

ParamValues load_params(const Schema& schema, const YAML::Node& root, const std::string& file,
                        const std::string& base_dir) {
  ParamValues out;
  out.file_ = file;
  out.base_dir_ = base_dir;
  if (root.IsDefined() && !root.IsNull()) {
    Walker{schema, file, base_dir}.walk(root, "", out.values_);
  }
  for (const ParamSpec& spec : schema.specs()) {
    ParamValues::Value& v = out.values_[spec.key];
    v.type = spec.type;
    if (v.set) continue;
    if (spec.required) throw ConfigError(file, line_of(root), spec.key, "required key missing");
    if (spec.type == ParamType::kSection) continue;
    const detail::ParsedValue parsed =
        detail::parse_value(spec, YAML::Load(spec.default_value), file, base_dir, 0);
    v.number = parsed.number;
    v.flag = parsed.flag;
    v.text = parsed.text;
  }
  return out;
}

ParamValues load_params_file(const Schema& schema, const std::string& path) {
  return load_params(schema, load_yaml_file(path), path, parent_dir(path));
}

}  // namespace fuzzynav::core::params
