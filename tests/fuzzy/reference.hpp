#pragma once
// Shared helpers of the fuzzy-engine tests: the Debian fuzzylite examples, FLD tables and a
// side-by-side runner of fl::Engine and CompiledEngine.
#include <fl/Headers.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/fuzzy/compiled_engine.hpp"

namespace fuzzynav::core::fuzzy::testing {

inline const std::filesystem::path kExamples = "/usr/share/doc/fuzzylite/examples";

struct FldTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int decimals = 0;  // printed precision of the values, from the first row
};

FldTable read_fld(const std::filesystem::path& path);

// Examples with a .fld reference beside them and no Function term, sorted.
std::vector<std::filesystem::path> reference_examples();

std::unique_ptr<fl::Engine> fl_engine_from_file(const std::filesystem::path& path);
std::unique_ptr<fl::Engine> fl_engine_from_fll(const std::string& fll);

// Both engines evaluated on the same inputs, keeping state (lock-previous) across calls.
class SideBySide {
 public:
  SideBySide(std::unique_ptr<fl::Engine> reference, CompiledEngine compiled);
  // Runs one row; returns the worst |difference| / output range (NaN vs number = infinity).
  double step(const std::vector<double>& inputs);
  const std::vector<double>& fl_outputs() const { return fl_out_; }
  const std::vector<double>& our_outputs() const { return our_out_; }
  const CompiledEngine& compiled() const { return compiled_; }
  fl::Engine& reference() { return *reference_; }
  std::size_t exact() const { return exact_; }
  std::size_t compared() const { return compared_; }

 private:
  std::unique_ptr<fl::Engine> reference_;
  CompiledEngine compiled_;
  Workspace ws_;
  std::vector<double> fl_out_;
  std::vector<double> our_out_;
  std::size_t exact_ = 0;
  std::size_t compared_ = 0;
};

// |a - b| / range, with NaN == NaN and equal infinities as 0.
double relative_difference(double a, double b, double range);

}  // namespace fuzzynav::core::fuzzy::testing
