#include "core/params/schema.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/params/config_error.hpp"
#include "core/params/value_parser.hpp"

namespace fuzzynav::core::params {

std::string_view to_string(ParamType t) noexcept {
  switch (t) {
    case ParamType::kReal:
      return "real";
    case ParamType::kInteger:
      return "integer";
    case ParamType::kBool:
      return "bool";
    case ParamType::kChoice:
      return "choice";
    case ParamType::kPath:
      return "path";
    case ParamType::kText:
      return "text";
    case ParamType::kSection:
      return "section";
  }
  return "?";
}

namespace {

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

ParamSpec make(std::string key, ParamType type, std::string unit, double min, double max,
               std::string def, std::string doc) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = type;
  s.unit = std::move(unit);
  s.min = min;
  s.max = max;
  s.default_value = std::move(def);
  s.doc = std::move(doc);
  return s;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

ParamSpec real(std::string key, std::string unit, double min, double max, double def,
               std::string doc) {
  return make(std::move(key), ParamType::kReal, std::move(unit), min, max, number_text(def),
              std::move(doc));
}

ParamSpec integer(std::string key, std::string unit, std::int64_t min, std::int64_t max,
                  std::int64_t def, std::string doc) {
  return make(std::move(key), ParamType::kInteger, std::move(unit), static_cast<double>(min),
              static_cast<double>(max), std::to_string(def), std::move(doc));
}

ParamSpec boolean(std::string key, bool def, std::string doc) {
  return make(std::move(key), ParamType::kBool, "", 0, 0, def ? "true" : "false", std::move(doc));
}

ParamSpec choice(std::string key, std::vector<std::string> choices, std::string def,
                 std::string doc) {
  ParamSpec s = make(std::move(key), ParamType::kChoice, "", 0, 0, std::move(def), std::move(doc));
  s.choices = std::move(choices);
  return s;
}

ParamSpec path(std::string key, std::string def, std::string doc) {
  return make(std::move(key), ParamType::kPath, "", 0, 0, std::move(def), std::move(doc));
}

ParamSpec text(std::string key, std::string def, std::string doc) {
  return make(std::move(key), ParamType::kText, "", 0, 0, std::move(def), std::move(doc));
}

ParamSpec section(std::string key, std::string doc) {
  return make(std::move(key), ParamType::kSection, "", 0, 0, "", std::move(doc));
}

Schema& Schema::add(ParamSpec spec) {
  if (spec.key.empty()) throw std::logic_error("params schema: empty key");
  for (const ParamSpec& s : specs_) {
    const bool clash =
        s.key == spec.key || s.key.starts_with(spec.key + ".") || spec.key.starts_with(s.key + ".");
    if (clash) throw std::logic_error("params schema: key clash: " + s.key + " / " + spec.key);
  }
  if (!spec.required && spec.type != ParamType::kSection) {
    try {
      (void)detail::parse_value(spec, YAML::Load(spec.default_value), "<schema default>", ".", 0);
    } catch (const ConfigError& e) {
      throw std::logic_error(std::string("params schema: bad default: ") + e.what());
    }
  }
  specs_.push_back(std::move(spec));
  return *this;
}

const ParamSpec* Schema::find(std::string_view key) const noexcept {
  for (const ParamSpec& s : specs_) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

bool Schema::is_prefix(std::string_view prefix) const noexcept {
  for (const ParamSpec& s : specs_) {
    if (s.key.size() > prefix.size() && s.key.starts_with(prefix) && s.key[prefix.size()] == '.')
      return true;
  }
  return false;
}

std::string Schema::closest_key(std::string_view key) const {
  std::string best;
  std::size_t best_distance = 4;  // farther than 3 edits is no longer a typo
  for (const ParamSpec& s : specs_) {
    const std::size_t d = edit_distance(key, s.key);
    if (d < best_distance) {
      best_distance = d;
      best = s.key;
    }
  }
  return best;
}

std::string Schema::markdown() const {
  std::ostringstream out;
  out << "| key | type | unit | range | default | meaning |\n|---|---|---|---|---|---|\n";
  for (const ParamSpec& s : specs_) {
    std::string range;
    if (s.type == ParamType::kReal || s.type == ParamType::kInteger) {
      range.append("[")
          .append(number_text(s.min))
          .append(", ")
          .append(number_text(s.max))
          .append("]");
    } else if (s.type == ParamType::kChoice) {
      for (const std::string& c : s.choices) range.append(range.empty() ? "" : " \\| ").append(c);
    }
    out << "| `" << s.key << "` | " << to_string(s.type) << " | " << s.unit << " | " << range
        << " | " << (s.required ? "(required)" : s.default_value) << " | " << s.doc << " |\n";
  }
  return out.str();
}

}  // namespace fuzzynav::core::params
