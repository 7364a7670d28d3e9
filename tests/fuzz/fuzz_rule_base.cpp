// Rule-base import and compile from arbitrary text, then evaluation against fuzzylite.
//
// Input: rule-base text (FLL, or FIS when it starts with "[System]", or FCL when it holds
// FUNCTION_BLOCK), optionally followed by a NUL byte and bytes that choose the input values.
// Without them every input is set to its minimum, middle and maximum in turn.
//
// Properties: loading throws nothing but LoadError, whose text names the file; an engine that
// compiles evaluates like fl::Engine::process(): bit for bit with CompileOptions::bit_exact,
// and within 1e-9 of the output range without it (the documented tolerance).
#include <fl/Headers.h>
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/fuzzy/compiled_engine.hpp"
#include "core/fuzzy/importer.hpp"
#include "core/fuzzy/load_error.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using fuzzynav::core::fuzzy::CompiledEngine;
using fuzzynav::core::fuzzy::CompileOptions;
using fuzzynav::core::fuzzy::LoadError;
using fuzzynav::fuzz::number;

constexpr std::size_t kMaxText = 32 * 1024;

std::string_view extension_for(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text.substr(first).starts_with("[System]")) return "fis";
  if (text.find("FUNCTION_BLOCK") != std::string_view::npos) return "fcl";
  return "fll";
}

double choose_value(FuzzedDataProvider& fdp, double lo, double hi) {
  const auto pick = fdp.ConsumeIntegral<std::uint8_t>();
  if (pick < std::size(fuzzynav::fuzz::kSpecialValues)) return fuzzynav::fuzz::kSpecialValues[pick];
  if (pick < 16) return fdp.ConsumeFloatingPoint<double>();
  if (pick < 24) return pick % 2 == 0 ? lo : hi;
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi && std::isfinite(hi - lo))) {
    return fdp.ConsumeFloatingPointInRange<double>(-1e3, 1e3);
  }
  return fdp.ConsumeFloatingPointInRange<double>(lo, hi);
}

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

bool close(double a, double b, double range) {
  if (same(a, b)) return true;
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  const double scale = std::isfinite(range) && range > 0.0 ? range : 1.0;
  return std::abs(a - b) <= 1e-9 * scale;
}

class Evaluation {
 public:
  Evaluation(fl::Engine& reference, const CompiledEngine& exact, const CompiledEngine& fast)
      : reference_(reference),
        exact_(exact),
        fast_(fast),
        exact_ws_(exact.make_workspace()),
        fast_ws_(fast.make_workspace()),
        exact_out_(exact.output_count()),
        fast_out_(fast.output_count()) {
    FUZZ_CHECK(exact.input_count() == reference.numberOfInputVariables() &&
                   exact.output_count() == reference.numberOfOutputVariables(),
               "compiled engine and fl::Engine disagree on the number of variables");
  }

  void run(const std::vector<double>& inputs) {
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      reference_.getInputVariable(i)->setValue(inputs[i]);
    }
    bool reference_ok = true;
    try {
      reference_.process();
    } catch (const std::exception&) {
      reference_ok = false;  // fuzzylite refuses; our engine must still return
    }
    exact_.process(inputs, exact_out_, exact_ws_);
    fast_.process(inputs, fast_out_, fast_ws_);
    if (!reference_ok) {
      // fuzzylite's state after a throw is not defined: start both sides afresh.
      reference_.restart();
      exact_ws_.reset();
      fast_ws_.reset();
      return;
    }
    for (std::size_t o = 0; o < exact_out_.size(); ++o) {
      const double expected = reference_.getOutputVariable(o)->getValue();
      const double range = exact_.output_max(o) - exact_.output_min(o);
      std::string where =
          "output " + std::to_string(o) + " <" + std::string(exact_.output_name(o)) + ">, inputs";
      for (const double x : inputs) where += " " + number(x);
      FUZZ_CHECK(same(exact_out_[o], expected), "bit_exact: " + number(exact_out_[o]) +
                                                    " but fuzzylite " + number(expected) + " (" +
                                                    where + ")");
      FUZZ_CHECK(close(fast_out_[o], expected, range), "fast: " + number(fast_out_[o]) +
                                                           " but fuzzylite " + number(expected) +
                                                           " (" + where + ")");
    }
  }

 private:
  fl::Engine& reference_;
  const CompiledEngine& exact_;
  const CompiledEngine& fast_;
  fuzzynav::core::fuzzy::Workspace exact_ws_;
  fuzzynav::core::fuzzy::Workspace fast_ws_;
  std::vector<double> exact_out_;
  std::vector<double> fast_out_;
};

void evaluate(fl::Engine& reference, const CompiledEngine& exact, const CompiledEngine& fast,
              std::span<const std::uint8_t> choices, bool have_choices) {
  Evaluation evaluation(reference, exact, fast);
  std::vector<double> inputs(exact.input_count());
  if (!have_choices) {
    for (const double t : {0.0, 0.5, 1.0}) {
      for (std::size_t i = 0; i < inputs.size(); ++i) {
        inputs[i] = exact.input_min(i) + t * (exact.input_max(i) - exact.input_min(i));
      }
      evaluation.run(inputs);
    }
    return;
  }
  FuzzedDataProvider fdp(choices.data(), choices.size());
  for (int row = 0; row < 4 && fdp.remaining_bytes() > 0; ++row) {
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      inputs[i] = choose_value(fdp, exact.input_min(i), exact.input_max(i));
    }
    evaluation.run(inputs);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  fl::fuzzylite::setLogging(false);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = bytes.find('\0');
  const std::string_view text = bytes.substr(0, nul);
  if (text.size() > kMaxText) return -1;
  const bool have_choices = nul != std::string_view::npos;
  const std::span<const std::uint8_t> choices =
      have_choices ? std::span<const std::uint8_t>(data + nul + 1, size - nul - 1)
                   : std::span<const std::uint8_t>{};

  const std::string path =
      fuzzynav::fuzz::write_scratch("rule_base." + std::string(extension_for(text)), text);
  try {
    // What CompiledEngine::load_file does, keeping the fl::Engine as the reference.
    fuzzynav::core::fuzzy::ImportedEngine imported = fuzzynav::core::fuzzy::import_file(path);
    FUZZ_CHECK(imported.engine != nullptr, "import_file returned no engine");
    const CompiledEngine exact =
        CompiledEngine::compile(*imported.engine, CompileOptions{.bit_exact = true});
    const CompiledEngine fast = CompiledEngine::compile(*imported.engine, CompileOptions{});
    evaluate(*imported.engine, exact, fast, choices, have_choices);
  } catch (const LoadError& e) {
    // compile() errors carry no file (load_file adds it); import errors must name it.
    FUZZ_CHECK(e.file().empty() || fuzzynav::fuzz::names_file(e.what(), path),
               std::string("LoadError does not name the file: ") + e.what());
    FUZZ_CHECK(!e.message().empty(), "LoadError without a message");
  } catch (const std::exception& e) {
    fuzzynav::fuzz::fail(__FILE__, __LINE__,
                         std::string("loading threw something else than LoadError: ") + e.what());
  }
  return 0;
}
