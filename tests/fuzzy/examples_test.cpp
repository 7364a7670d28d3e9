// Every Debian fuzzylite example with a reference table: compiled engine vs the .fld table
// (within its printed precision) and vs fl::Engine::process() in this process (1e-9 of range).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/fuzzy/reference.hpp"

namespace fuzzynav::core::fuzzy::testing {
namespace {

constexpr double kTolerance = 1e-9;  // of the output range

// How far output `o` moves when the inputs move by half a printed unit: the table's inputs
// are rounded, so its outputs are only defined to within this. Evaluated on a copy of the
// reference engine so that its memory (lock-previous) is untouched.
double input_rounding_spread(fl::Engine& reference, const std::vector<double>& row,
                             std::size_t inputs, std::size_t o, int decimals) {
  std::unique_ptr<fl::Engine> probe(reference.clone());
  const double h = 0.5 * std::pow(10.0, -decimals);
  auto eval = [&](std::size_t i, double delta) {
    for (std::size_t k = 0; k < inputs; ++k) {
      probe->getInputVariable(k)->setValue(row[k] + (k == i ? delta : 0.0));
    }
    probe->process();
    return probe->getOutputVariable(o)->getValue();
  };
  const double center = eval(0, 0.0);
  double spread = 0.0;
  for (std::size_t i = 0; i < inputs; ++i) {
    for (const double delta : {-h, h}) spread = std::max(spread, std::abs(eval(i, delta) - center));
  }
  return spread;
}

class FuzzyExamples : public ::testing::TestWithParam<bool> {};

// Param: CompileOptions::bit_exact. Bit-exact engines must reproduce fl::Engine::process()
// to the last bit; the default (fast) ones to 1e-9 of the output range.
TEST_P(FuzzyExamples, MatchFldReferenceAndFuzzylite) {
  const CompileOptions options{GetParam()};
  const auto examples = reference_examples();
  ASSERT_GE(examples.size(), 15U);
  for (const auto& fll : examples) {
    SCOPED_TRACE(fll.string());
    auto fld = fll;
    fld.replace_extension(".fld");
    const FldTable table = read_fld(fld);
    SideBySide both(fl_engine_from_file(fll), CompiledEngine::load_file(fll.string(), options));
    const auto& e = both.compiled();
    ASSERT_EQ(table.header.size(), e.input_count() + e.output_count());
    ASSERT_FALSE(table.rows.empty());
    for (const auto& row : table.rows) {
      ASSERT_EQ(row.size(), e.input_count() + e.output_count());
      const double worst = both.step(row);
      ASSERT_LE(worst, kTolerance) << "inputs " << fl::Op::join(row, " ");
      for (std::size_t o = 0; o < e.output_count(); ++o) {
        const double expected = row[e.input_count() + o];
        const double got = both.our_outputs()[o];
        // The table is printed with `decimals` digits; allow one unit in the last place.
        const double range = e.output_max(o) - e.output_min(o);
        const double printed = std::pow(10.0, -table.decimals);
        const double diff = relative_difference(got, expected, 1.0);
        if (diff <= printed + kTolerance * range) continue;
        const double spread =
            input_rounding_spread(both.reference(), row, e.input_count(), o, table.decimals);
        ASSERT_LE(diff, printed + kTolerance * range + spread)
            << e.output_name(o) << " at " << fl::Op::join(row, " ");
      }
    }
    if (options.bit_exact) {
      EXPECT_EQ(both.exact(), both.compared());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, FuzzyExamples, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& mode) {
                           return mode.param ? "BitExact" : "Fast";
                         });

}  // namespace
}  // namespace fuzzynav::core::fuzzy::testing
