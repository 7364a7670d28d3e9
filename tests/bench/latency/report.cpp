#include "tests/bench/latency/report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "sim_client/report/json_writer.hpp"

namespace fuzzynav::bench {

Json Json::object() {
  Json j;
  j.value_ = Object{};
  return j;
}

Json Json::array() {
  Json j;
  j.value_ = Array{};
  return j;
}

Json& Json::operator[](const std::string& key) {
  if (std::holds_alternative<std::monostate>(value_)) {
    value_ = Object{};
  }
  auto& members = std::get<Object>(value_).members;
  for (auto& [k, v] : members) {
    if (k == key) {
      return v;
    }
  }
  members.emplace_back(key, Json{});
  return members.back().second;
}

void Json::push(Json v) {
  if (std::holds_alternative<std::monostate>(value_)) {
    value_ = Array{};
  }
  std::get<Array>(value_).items.push_back(std::move(v));
}

std::string Json::dump() const {
  std::ostringstream out;
  sim::JsonWriter w(out);
  write_to(w);
  out << '\n';
  return out.str();
}

void Json::write_to(sim::JsonWriter& w) const {
  if (std::holds_alternative<std::monostate>(value_)) {
    w.value(std::numeric_limits<double>::quiet_NaN());  // written as null
  } else if (const auto* d = std::get_if<double>(&value_)) {
    w.value(*d);
  } else if (const auto* b = std::get_if<bool>(&value_)) {
    w.value(*b);
  } else if (const auto* s = std::get_if<std::string>(&value_)) {
    w.value(std::string_view(*s));
  } else if (const auto* o = std::get_if<Object>(&value_)) {
    w.begin_object();
    for (const auto& [key, member] : o->members) {
      w.key(key);
      member.write_to(w);
    }
    w.end_object();
  } else if (const auto* a = std::get_if<Array>(&value_)) {
    w.begin_array();
    for (const Json& item : a->items) {
      item.write_to(w);
    }
    w.end_array();
  }
}

Json to_json(const Percentiles& p) {
  Json j = Json::object();
  j["count"] = p.count;
  j["p50_us"] = p.p50_us;
  j["p99_us"] = p.p99_us;
  j["p999_us"] = p.p999_us;
  j["max_us"] = p.max_us;
  return j;
}

void add_spread(Json& j, const RunSpread& s, const std::string& prefix) {
  j[prefix + "median"] = s.median;
  j[prefix + "min"] = s.min;
  j[prefix + "max"] = s.max;
  j[prefix + "failed_runs"] = static_cast<std::uint64_t>(s.failed);
  Json values = Json::array();
  for (const double v : s.values) {
    values.push(v);
  }
  j[prefix + "values"] = values;
}

std::string fmt_num(double v, int decimals) {
  if (!std::isfinite(v)) {
    return "n/a";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string fmt_spread(const RunSpread& s, int decimals) {
  std::string out =
      "min " + fmt_num(s.min, decimals) + ", max " + fmt_num(s.max, decimals) + "; runs";
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    out += (i == 0 ? " " : ", ") + fmt_num(s.values[i], decimals);
  }
  return out;
}

std::string Report::markdown() const {
  std::ostringstream md;
  md << "## fuzzynav-bench " << mode << "\n\n";
  for (const Table& t : tables) {
    if (!t.title.empty()) {
      md << "### " << t.title << "\n\n";
    }
    md << "|";
    for (const auto& h : t.header) {
      md << " " << h << " |";
    }
    md << "\n|";
    for (std::size_t i = 0; i < t.header.size(); ++i) {
      md << (i == 0 ? "---|" : "---:|");
    }
    md << "\n";
    for (const auto& row : t.rows) {
      md << "|";
      for (const auto& cell : row) {
        md << " " << cell << " |";
      }
      md << "\n";
    }
    md << "\n";
  }
  for (const auto& n : notes) {
    md << "- " << n << "\n";
  }
  if (!notes.empty()) {
    md << "\n";
  }
  return md.str();
}

namespace {

void write_file(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) {
    std::filesystem::create_directories(p.parent_path());
  }
  std::ofstream out(path);
  out << text;
  if (!out) {
    throw std::runtime_error(path + ": cannot write");
  }
}

}  // namespace

void write_outputs(const Report& report, const std::string& md_path, const std::string& json_path,
                   const std::string& svg_dir) {
  if (!md_path.empty()) {
    write_file(md_path, report.markdown());
  }
  if (!json_path.empty()) {
    write_file(json_path, report.json.dump());
  }
  if (!svg_dir.empty()) {
    for (const auto& [name, dist] : report.histograms) {
      write_file(svg_dir + "/" + report.mode + "_" + name + ".svg", histogram_svg(dist, name));
    }
  }
}

}  // namespace fuzzynav::bench
