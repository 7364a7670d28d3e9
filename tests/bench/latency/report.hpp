#pragma once
// What a mode produces: Markdown tables (printed, and --md), one JSON document (--json) and
// histograms (--svg-dir). Modes fill a Report; main() writes it out.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "tests/bench/latency/distribution.hpp"

namespace fuzzynav::sim {
class JsonWriter;
}

namespace fuzzynav::bench {

// A small ordered JSON value (objects keep insertion order, so files diff well).
class Json {
 public:
  Json() = default;
  Json(double v) : value_(v) {}                              // NOLINT
  Json(int v) : value_(static_cast<double>(v)) {}            // NOLINT
  Json(std::int64_t v) : value_(static_cast<double>(v)) {}   // NOLINT
  Json(std::uint64_t v) : value_(static_cast<double>(v)) {}  // NOLINT
  Json(bool v) : value_(v) {}                                // NOLINT
  Json(std::string v) : value_(std::move(v)) {}              // NOLINT
  Json(const char* v) : value_(std::string(v)) {}            // NOLINT
  static Json object();
  static Json array();

  // Object member (created on first use; a null value becomes an object).
  Json& operator[](const std::string& key);
  // Array element appended (a null value becomes an array).
  void push(Json v);
  // Compact JSON text (sim_client's JsonWriter: escaping, and null for non-finite numbers).
  [[nodiscard]] std::string dump() const;

 private:
  struct Object {
    std::vector<std::pair<std::string, Json>> members;
  };
  struct Array {
    std::vector<Json> items;
  };
  void write_to(sim::JsonWriter& w) const;
  std::variant<std::monostate, double, bool, std::string, Object, Array> value_;
};

[[nodiscard]] Json to_json(const Percentiles& p);
// A repeated measurement's spread as members of `j`: median, min, max (null where not finite),
// failed_runs (NaN figures, counted as +infinity) and values (per run, in run order), each
// name after `prefix` (e2e's fleet row: "fleet_median", ...).
void add_spread(Json& j, const RunSpread& s, const std::string& prefix = "");

struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct Report {
  std::string mode;
  std::vector<Table> tables;
  std::vector<std::string> notes;  // printed under the tables (warnings, verdicts)
  Json json = Json::object();
  std::vector<std::pair<std::string, Distribution>> histograms;  // name (file stem), data
  bool targets_met = true;

  [[nodiscard]] std::string markdown() const;
};

// Figures for tables: fixed decimals, "n/a" for NaN.
[[nodiscard]] std::string fmt_num(double v, int decimals = 1);
// A spread for a verdict row: "min 0.98, max 1.31; runs 1.05, 0.98, 1.31" (n/a: a run without
// a figure).
[[nodiscard]] std::string fmt_spread(const RunSpread& s, int decimals = 1);

// Writes the Markdown, JSON and SVG outputs that were asked for; throws on I/O errors.
void write_outputs(const Report& report, const std::string& md_path, const std::string& json_path,
                   const std::string& svg_dir);

}  // namespace fuzzynav::bench
