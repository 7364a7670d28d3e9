// fuzzynav-fis: look at a rule base before trusting it.
//   check FILE                            validate; exit 65 with "FILE:LINE: message"
//   eval FILE --inputs IN.fld [--decimals N]   FLD in, FLD out, laid out as fuzzylite's
//                                        `-of fld -d IN.fld -dheader true -dinputs true`
//   surface FILE -o OUT.svg [--resolution N] [--output NAME]   control surface as SVG
#include <fl/Headers.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/fuzzy/cli/surface_svg.hpp"
#include "core/fuzzy/compiled_engine.hpp"

namespace {

using fuzzynav::core::fuzzy::CompiledEngine;
using fuzzynav::core::fuzzy::LoadError;

constexpr int kExitDataError = 65;  // sysexits EX_DATAERR
constexpr int kExitNoInput = 66;    // sysexits EX_NOINPUT
constexpr int kExitUsage = 64;      // sysexits EX_USAGE

int run_check(const std::string& file) {
  const CompiledEngine engine = CompiledEngine::load_file(file);
  std::cout << file << ": engine <" << engine.name() << ">: " << engine.input_count() << " inputs, "
            << engine.output_count() << " outputs, " << engine.rule_count() << " rules in "
            << engine.rule_block_count() << " rule blocks; evaluation path: "
            << (engine.fast_path() ? "fast (rules grouped per output term)" : "general") << "\n";
  return 0;
}

// Mirrors fl::FldExporter::write(engine, writer, reader): comments skipped, blank lines kept,
// a non-numeric first line taken as a header, rows evaluated in order with one memory.
int run_eval(const std::string& file, const std::string& inputs_path, int decimals) {
  const CompiledEngine engine = CompiledEngine::load_file(file);
  std::ifstream reader(inputs_path);
  if (!reader) {
    std::cerr << inputs_path << ": cannot open file\n";
    return kExitNoInput;
  }
  fl::fuzzylite::setDecimals(decimals);
  auto ws = engine.make_workspace();
  std::vector<double> outputs(engine.output_count());
  std::ostringstream out;
  std::vector<std::string> header;
  for (std::size_t i = 0; i < engine.input_count(); ++i) {
    header.emplace_back(engine.input_name(i));
  }
  for (std::size_t o = 0; o < engine.output_count(); ++o) {
    header.emplace_back(engine.output_name(o));
  }
  out << fl::Op::join(header, " ") << "\n";
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(reader, line)) {
    ++line_number;
    line = fl::Op::trim(line);
    if (!line.empty() && line[0] == '#') continue;
    if (line.empty()) {
      out << "\n";
      continue;
    }
    std::vector<double> values;
    bool numeric = true;
    values = fl::Op::toScalars(line, fl::nan, &numeric);
    if (!numeric) {
      if (line_number == 1) continue;  // header
      std::cerr << inputs_path << ":" << line_number << ": expected numbers, found <" << line
                << ">\n";
      return kExitDataError;
    }
    if (values.size() < engine.input_count()) {
      std::cerr << inputs_path << ":" << line_number << ": engine has " << engine.input_count()
                << " input variables, but the row provides " << values.size() << " values\n";
      return kExitDataError;
    }
    values.resize(engine.input_count());
    engine.process(values, outputs, ws);
    values.insert(values.end(), outputs.begin(), outputs.end());
    out << fl::Op::join(values, " ") << "\n";
  }
  std::cout << out.str();
  return 0;
}

int run_surface(const std::string& file, const std::string& svg_path, int resolution,
                const std::string& output_name) {
  const CompiledEngine engine = CompiledEngine::load_file(file);
  if (engine.input_count() == 0) {
    std::cerr << file << ": engine has no input variables to plot\n";
    return kExitDataError;
  }
  const std::size_t output = output_name.empty() ? 0 : engine.output_index(output_name);
  const std::string svg =
      fuzzynav::core::fuzzy::cli::surface_svg(engine, output, std::max(2, resolution));
  std::ofstream writer(svg_path);
  if (!(writer << svg)) {
    std::cerr << svg_path << ": cannot write file\n";
    return kExitDataError;
  }
  std::cout << svg_path << ": control surface of <" << engine.output_name(output) << "> over "
            << (engine.input_count() == 1 ? "<" + std::string(engine.input_name(0)) + ">"
                                          : "<" + std::string(engine.input_name(0)) + "> x <" +
                                                std::string(engine.input_name(1)) + ">")
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fuzzynav-fis: check, evaluate and plot fuzzy rule bases (FLL, FIS, FCL)"};
  app.require_subcommand(1);

  std::string file;
  auto* check = app.add_subcommand("check", "validate a rule base");
  check->add_option("FILE", file, "rule base (.fll, .fis or .fcl)")->required();

  std::string inputs;
  int decimals = fl::fuzzylite::decimals();
  auto* eval = app.add_subcommand("eval", "evaluate every row of an FLD table");
  eval->add_option("FILE", file, "rule base (.fll, .fis or .fcl)")->required();
  eval->add_option("--inputs", inputs, "FLD file of input values")->required();
  eval->add_option("--decimals", decimals, "decimals of the printed values")
      ->check(CLI::Range(0, 17));

  std::string svg;
  int resolution = 80;
  std::string output_name;
  auto* surface = app.add_subcommand("surface", "plot the control surface as SVG");
  surface->add_option("FILE", file, "rule base (.fll, .fis or .fcl)")->required();
  surface->add_option("-o,--output-file", svg, "SVG file to write")->required();
  surface->add_option("--resolution", resolution, "samples per input axis")
      ->check(CLI::Range(2, 1000));
  surface->add_option("--output", output_name, "output variable to plot (default: the first)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  try {
    if (check->parsed()) return run_check(file);
    if (eval->parsed()) return run_eval(file, inputs, decimals);
    return run_surface(file, svg, resolution, output_name);
  } catch (const LoadError& e) {
    std::cerr << e.what() << "\n";
    return kExitDataError;
  } catch (const std::exception& e) {
    std::cerr << file << ": " << e.what() << "\n";
    return kExitDataError;
  }
}
