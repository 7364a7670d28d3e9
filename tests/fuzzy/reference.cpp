#include "tests/fuzzy/reference.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace fuzzynav::core::fuzzy::testing {

FldTable read_fld(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  FldTable table;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    line = fl::Op::trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (first) {
      first = false;
      bool numeric = true;
      fl::Op::toScalars(line, fl::nan, &numeric);
      if (!numeric) {
        table.header = fl::Op::split(line, " ");
        continue;
      }
    }
    if (table.rows.empty()) {
      const std::string first_value = fl::Op::split(line, " ").front();
      const std::size_t dot = first_value.find('.');
      table.decimals =
          dot == std::string::npos ? 0 : static_cast<int>(first_value.size() - dot - 1);
    }
    table.rows.push_back(fl::Op::toScalars(line));
  }
  return table;
}

std::vector<std::filesystem::path> reference_examples() {
  std::vector<std::filesystem::path> result;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kExamples)) {
    const auto& p = entry.path();
    if (p.extension() != ".fll") continue;
    auto fld = p;
    fld.replace_extension(".fld");
    if (!std::filesystem::exists(fld)) continue;
    std::ifstream in(p);
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find(" Function ") != std::string::npos) continue;
    result.push_back(p);
  }
  std::sort(result.begin(), result.end());
  return result;
}

std::unique_ptr<fl::Engine> fl_engine_from_file(const std::filesystem::path& path) {
  fl::fuzzylite::setLogging(false);
  const auto ext = path.extension();
  std::unique_ptr<fl::Importer> importer;
  if (ext == ".fis") {
    importer = std::make_unique<fl::FisImporter>();
  } else if (ext == ".fcl") {
    importer = std::make_unique<fl::FclImporter>();
  } else {
    importer = std::make_unique<fl::FllImporter>();
  }
  return std::unique_ptr<fl::Engine>(importer->fromFile(path.string()));
}

std::unique_ptr<fl::Engine> fl_engine_from_fll(const std::string& fll) {
  fl::fuzzylite::setLogging(false);
  return std::unique_ptr<fl::Engine>(fl::FllImporter().fromString(fll));
}

double relative_difference(double a, double b, double range) {
  if (std::isnan(a) || std::isnan(b))
    return std::isnan(a) && std::isnan(b) ? 0.0 : std::numeric_limits<double>::infinity();
  if (a == b) return 0.0;
  if (std::isinf(a) || std::isinf(b)) return std::numeric_limits<double>::infinity();
  return std::abs(a - b) / (range > 0.0 && std::isfinite(range) ? range : 1.0);
}

SideBySide::SideBySide(std::unique_ptr<fl::Engine> reference, CompiledEngine compiled)
    : reference_(std::move(reference)),
      compiled_(std::move(compiled)),
      ws_(compiled_.make_workspace()),
      fl_out_(compiled_.output_count()),
      our_out_(compiled_.output_count()) {}

double SideBySide::step(const std::vector<double>& inputs) {
  for (std::size_t i = 0; i < compiled_.input_count(); ++i) {
    reference_->getInputVariable(i)->setValue(inputs[i]);
  }
  reference_->process();
  compiled_.process(std::span<const double>(inputs.data(), compiled_.input_count()), our_out_, ws_);
  double worst = 0.0;
  for (std::size_t o = 0; o < compiled_.output_count(); ++o) {
    fl_out_[o] = reference_->getOutputVariable(o)->getValue();
    const double range = compiled_.output_max(o) - compiled_.output_min(o);
    const double d = relative_difference(our_out_[o], fl_out_[o], range);
    worst = std::max(worst, d);
    ++compared_;
    const bool same =
        (std::isnan(our_out_[o]) && std::isnan(fl_out_[o])) || our_out_[o] == fl_out_[o];
    if (same) ++exact_;
  }
  return worst;
}

}  // namespace fuzzynav::core::fuzzy::testing
