// Randomised differential test: the same inputs, NaN and +-inf included, through
// CompiledEngine and fl::Engine::process() in one process, on every Debian example and on
// synthetic engines that exercise every term type, T-norm, S-norm, hedge, defuzzifier, rule
// weights, lock-range, lock-previous, default values, several outputs and rule blocks.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdlib>
#include <random>
#include <sstream>

#include "core/fuzzy/simd_kernels.hpp"
#include "tests/fuzzy/reference.hpp"

namespace fuzzynav::core::fuzzy::testing {
namespace {

constexpr double kTolerance = 1e-9;  // of the output range
constexpr int kRowsPerEngine = 300;

const std::array<const char*, 7> kTNorms = {
    "Minimum",         "AlgebraicProduct", "BoundedDifference", "DrasticProduct",
    "EinsteinProduct", "HamacherProduct",  "NilpotentMinimum"};
const std::array<const char*, 9> kSNorms = {"Maximum",          "AlgebraicSum",  "BoundedSum",
                                            "DrasticSum",       "EinsteinSum",   "HamacherSum",
                                            "NilpotentMaximum", "NormalizedSum", "UnboundedSum"};
const std::array<const char*, 5> kIntegral = {"Centroid", "Bisector", "MeanOfMaximum",
                                              "SmallestOfMaximum", "LargestOfMaximum"};
const std::array<const char*, 3> kWeightedTypes = {"Automatic", "TakagiSugeno", "Tsukamoto"};

// One term of every type on [-1, 1]; a few with a height.
const char* const kInputTerms =
    "  term: tri Triangle -1.000 -0.500 0.000 0.800\n"
    "  term: trap Trapezoid -0.800 -0.400 0.200 0.600\n"
    "  term: ramp Ramp -0.500 0.500\n"
    "  term: rect Rectangle -0.200 0.300\n"
    "  term: disc Discrete -1.000 0.000 -0.500 1.000 0.000 0.500 0.500 1.000 1.000 0.000\n"
    "  term: cons Constant 0.400\n"
    "  term: lin Linear 0.500 -0.020 0.100\n"
    "  term: sig Sigmoid 0.000 8.000\n"
    "  term: sprod SigmoidProduct -0.500 10.000 -10.000 0.500\n"
    "  term: sdiff SigmoidDifference -0.500 10.000 10.000 0.500\n"
    "  term: conc Concave 0.200 0.600\n"
    "  term: gauss Gaussian 0.000 0.300\n"
    "  term: gprod GaussianProduct -0.200 0.200 0.200 0.300\n"
    "  term: cosi Cosine 0.000 1.000\n"
    "  term: ss SShape -0.500 0.500\n"
    "  term: zs ZShape -0.500 0.500 0.900\n"
    "  term: pis PiShape -0.800 -0.300 0.300 0.800\n"
    "  term: bell Bell 0.000 0.400 2.000\n"
    "  term: spike Spike 0.000 1.000\n"
    "  term: bin Binary 0.000 1.000\n";
const std::array<const char*, 20> kInputTermNames = {
    "tri",  "trap",  "ramp",  "rect", "disc", "cons", "lin", "sig",  "sprod", "sdiff",
    "conc", "gauss", "gprod", "cosi", "ss",   "zs",   "pis", "bell", "spike", "bin"};

// Every type that depends on x only, on [0, 1], for integral defuzzifiers.
const char* const kIntegralTerms =
    "  term: t0 Triangle 0.000 0.100 0.300\n"
    "  term: t1 Trapezoid 0.100 0.200 0.300 0.500 0.700\n"
    "  term: t2 Ramp 0.300 0.600\n"
    "  term: t3 Rectangle 0.400 0.600\n"
    "  term: t4 Discrete 0.000 0.000 0.300 1.000 0.600 0.200 1.000 0.000\n"
    "  term: t5 Constant 0.150\n"
    "  term: t6 Sigmoid 0.700 20.000\n"
    "  term: t7 SigmoidProduct 0.300 30.000 -30.000 0.500\n"
    "  term: t8 SigmoidDifference 0.400 30.000 30.000 0.600\n"
    "  term: t9 Concave 0.800 0.900\n"
    "  term: t10 Gaussian 0.500 0.100\n"
    "  term: t11 GaussianProduct 0.300 0.050 0.400 0.080\n"
    "  term: t12 Cosine 0.600 0.300\n"
    "  term: t13 SShape 0.600 0.900\n"
    "  term: t14 ZShape 0.100 0.400\n"
    "  term: t15 PiShape 0.200 0.300 0.400 0.600\n"
    "  term: t16 Bell 0.800 0.100 3.000\n"
    "  term: t17 Spike 0.500 0.400\n"
    "  term: t18 Binary 0.900 1.000\n";
constexpr int kIntegralTermCount = 19;

const char* const kTsukamotoTerms =
    "  term: w0 Ramp 0.000 1.000\n"
    "  term: w1 Sigmoid 0.500 -10.000\n"
    "  term: w2 SShape 0.200 0.800\n"
    "  term: w3 ZShape 0.200 0.800\n"
    "  term: w4 Concave 0.600 0.900\n";
const char* const kTakagiSugenoTerms =
    "  term: w0 Constant 0.100\n"
    "  term: w1 Linear 0.300 0.050 0.200\n"
    "  term: w2 Constant 0.900\n"
    "  term: w3 Linear -0.200 0.010 0.500\n"
    "  term: w4 Constant 0.500\n";

const std::array<const char*, 8> kHedges = {"",           "very ", "somewhat ", "seldom ",
                                            "extremely ", "not ",  "not very ", "very very "};

std::string synthetic_fll(int i) {
  const char* conj = kTNorms[static_cast<std::size_t>((i * 3) % 7)];
  const char* impl = kTNorms[static_cast<std::size_t>(i % 7)];
  const char* disj = kSNorms[static_cast<std::size_t>((i * 5) % 9)];
  const char* agg = kSNorms[static_cast<std::size_t>((i / 7) % 9)];
  const char* integral = kIntegral[static_cast<std::size_t>(i % 5)];
  const int resolution = (i % 4 == 0) ? 37 : 100 + 50 * (i % 3);
  const char* weighted = (i % 2 == 0) ? "WeightedAverage" : "WeightedSum";
  const char* wtype = kWeightedTypes[static_cast<std::size_t>(i % 3)];
  const bool tsukamoto_terms = (i % 3 != 1);
  auto flag = [&](int bit) { return ((i >> bit) & 1) ? "true" : "false"; };

  std::ostringstream f;
  f << "Engine: synthetic" << i << "\n"
    << "InputVariable: a\n  enabled: true\n  range: -1.000 1.000\n  lock-range: " << flag(0) << "\n"
    << kInputTerms << "InputVariable: b\n  enabled: true\n  range: 0.000 10.000\n"
    << "  lock-range: " << flag(1) << "\n"
    << "  term: low Ramp 6.000 0.000\n  term: mid Triangle 2.000 5.000 8.000\n"
    << "  term: high Ramp 4.000 10.000\n"
    << "OutputVariable: y\n  enabled: true\n  range: 0.000 1.000\n  lock-range: " << flag(2)
    << "\n  aggregation: " << agg << "\n  defuzzifier: " << integral << " " << resolution
    << "\n  default: " << ((i % 5 == 2) ? "0.250" : "nan") << "\n  lock-previous: " << flag(3)
    << "\n"
    << kIntegralTerms << "OutputVariable: z\n  enabled: true\n  range: 0.000 1.000\n"
    << "  lock-range: " << flag(4) << "\n  aggregation: " << ((i % 2) ? "none" : "Maximum")
    << "\n  defuzzifier: " << weighted << " " << wtype
    << "\n  default: " << ((i % 3 == 0) ? "0.500" : "nan") << "\n  lock-previous: " << flag(2)
    << "\n"
    << (tsukamoto_terms ? kTsukamotoTerms : kTakagiSugenoTerms);

  f << "RuleBlock: first\n  enabled: true\n  conjunction: " << conj << "\n  disjunction: " << disj
    << "\n  implication: " << impl << "\n  activation: General\n";
  const std::array<const char*, 3> b_terms = {"low", "mid", "high"};
  const std::array<const char*, 4> weights = {"", " with 0.5", " with 0.9", " with 1.3"};
  for (std::size_t k = 0; k < kInputTermNames.size(); ++k) {
    const char* op = (k % 3 == 1) ? "or" : "and";
    f << "  rule: if a is " << kHedges[k % kHedges.size()] << kInputTermNames[k] << " " << op
      << " b is " << kHedges[(k + 3) % kHedges.size()] << b_terms[k % 3] << " then y is "
      << kHedges[(k * 5) % kHedges.size()] << "t" << (k % kIntegralTermCount) << " and z is "
      << kHedges[(k * 3 + 1) % 4] << "w" << (k % 5) << weights[k % weights.size()] << "\n";
  }
  f << "  rule: if (a is ramp or b is high) and (a is not gauss or b is any) then y is t10\n"
    << "  rule: if a is any and b is somewhat low then z is w2 and y is t3\n"
    << "  rule: if a is not any or b is mid then y is t17\n";
  // A second block reads the first block's output (fl::Aggregated::activationDegree).
  f << "RuleBlock: second\n  enabled: " << ((i % 6 == 5) ? "false" : "true")
    << "\n  conjunction: " << kTNorms[static_cast<std::size_t>((i + 2) % 7)]
    << "\n  disjunction: " << kSNorms[static_cast<std::size_t>((i + 4) % 9)]
    << "\n  implication: " << kTNorms[static_cast<std::size_t>((i + 1) % 7)]
    << "\n  activation: General\n"
    << "  rule: if y is t0 or y is very t10 then z is w1\n"
    << "  rule: if a is tri and y is t2 then y is extremely t16 with 0.7\n";
  return f.str();
}

double draw(std::mt19937_64& rng, double lo, double hi, const std::vector<double>& specials) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = u(rng);
  if (r < 0.08) return fl::nan;
  if (r < 0.12) return fl::inf;
  if (r < 0.16) return -fl::inf;
  if (r < 0.30) {
    return specials[static_cast<std::size_t>(u(rng) * static_cast<double>(specials.size())) %
                    specials.size()];
  }
  const double span = hi - lo;
  return lo - 0.2 * span + 1.4 * span * u(rng);
}

// Inputs: uniform over the range and beyond, NaN, +-inf, and exact term parameters (to hit
// every tolerance branch); rows in sequence, so lock-previous memory is compared too.
void run_random(SideBySide& both, std::uint64_t seed, int rows,
                const std::vector<std::vector<double>>& specials) {
  std::mt19937_64 rng(seed);
  const auto& e = both.compiled();
  std::vector<double> in(e.input_count());
  for (int r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      in[i] = draw(rng, e.input_min(i), e.input_max(i), specials[i]);
    }
    const double worst = both.step(in);
    ASSERT_LE(worst, kTolerance) << "row " << r << " inputs " << fl::Op::join(in, " ")
                                 << "\n fuzzylite " << fl::Op::join(both.fl_outputs(), " ")
                                 << "\n fuzzynav  " << fl::Op::join(both.our_outputs(), " ");
  }
}

std::vector<std::vector<double>> default_specials(const fl::Engine& engine) {
  std::vector<std::vector<double>> result;
  for (const fl::InputVariable* in : engine.inputVariables()) {
    std::vector<double> s = {in->getMinimum(), in->getMaximum(),
                             0.5 * (in->getMinimum() + in->getMaximum())};
    for (const fl::Term* t : in->terms()) {
      for (const std::string& v : fl::Op::split(t->parameters(), " ")) {
        bool ok = true;
        const double x = fl::Op::toScalar(v, fl::nan, &ok);
        if (ok && std::isfinite(x)) {
          s.push_back(x);
          s.push_back(x + 5e-7);  // within fuzzylite's macheps of the parameter
        }
      }
    }
    result.push_back(s);
  }
  return result;
}

// Centroid under one implication and one aggregation, the SIMD kernels' domain: output terms
// within [0, 1] (the fused pass) and one with a height of 1.5 (the two-pass fallback); Gaussian
// inputs so that most of the 72 rules fire at once (more than 64 fired terms: the fraction
// folds renormalise); triangles and trapezoids with heights and infinite parameters (the SIMD
// memberships).
std::string centroid_fll(const char* implication, const char* aggregation, int resolution) {
  std::ostringstream f;
  f << "Engine: centroid\n"
    << "InputVariable: a\n  enabled: true\n  range: 0.000 1.000\n"
    << "  term: a0 Gaussian 0.000 0.300\n  term: a1 Gaussian 0.500 0.200\n"
    << "  term: a2 Triangle 0.200 0.600 0.900\n  term: a3 Gaussian 1.000 0.400\n"
    << "  term: a4 Trapezoid 0.100 0.300 0.400 0.600 0.900\n"
    << "InputVariable: b\n  enabled: true\n  range: -1.000 1.000\n"
    << "  term: b0 Ramp 1.000 -1.000\n  term: b1 Gaussian 0.000 0.500\n"
    << "  term: b2 Bell 0.500 0.500 2.000\n"
    << "  term: b3 Trapezoid -inf -inf -0.500 0.000 0.700\n  term: b4 Triangle 0.200 0.600 inf\n"
    << "  term: b5 Trapezoid 0.000 0.500 inf inf\n  term: b6 Triangle -inf -0.500 0.000 1.200\n"
    << "OutputVariable: y\n  enabled: true\n  range: 0.000 1.000\n"
    << "  aggregation: " << aggregation << "\n  defuzzifier: Centroid " << resolution
    << "\n  default: nan\n"
    << "  term: y0 Gaussian 0.100 0.100\n  term: y1 Triangle 0.100 0.300 0.500\n"
    << "  term: y2 Trapezoid 0.300 0.450 0.550 0.800\n  term: y3 Gaussian 0.800 0.200\n"
    << "  term: y4 Ramp 0.700 1.000\n"
    << "OutputVariable: w\n  enabled: true\n  range: 0.000 1.000\n"
    << "  aggregation: " << aggregation << "\n  defuzzifier: Centroid " << resolution
    << "\n  default: nan\n"
    << "  term: w0 Triangle 0.000 0.300 0.600 1.500\n  term: w1 Gaussian 0.600 0.200\n"
    << "RuleBlock: r\n  enabled: true\n  conjunction: AlgebraicProduct\n"
    << "  disjunction: Maximum\n  implication: " << implication << "\n  activation: General\n";
  const std::array<const char*, 5> weights = {"", " with 0.500", " with 0.900", "", " with 0.200"};
  for (int k = 0; k < 72; ++k) {
    f << "  rule: if a is a" << k % 5 << " and b is b" << (k / 5) % 7 << " then y is y"
      << (k / 7) % 5;
    if (k % 9 == 0) f << " and w is w" << (k / 9) % 2;
    f << weights[static_cast<std::size_t>(k % 5)] << "\n";
  }
  return f.str();
}

// Param: CompileOptions::bit_exact.
class FuzzyDifferential : public ::testing::TestWithParam<bool> {};

TEST_P(FuzzyDifferential, DebianExamplesRandomInputs) {
  const CompileOptions options{GetParam()};
  for (const auto& fll : reference_examples()) {
    SCOPED_TRACE(fll.string());
    SideBySide both(fl_engine_from_file(fll), CompiledEngine::load_file(fll.string(), options));
    const auto specials = default_specials(both.reference());
    run_random(both, std::hash<std::string>{}(fll.string()), kRowsPerEngine, specials);
    if (options.bit_exact) {
      EXPECT_EQ(both.exact(), both.compared());
    }
  }
}

TEST_P(FuzzyDifferential, SyntheticEnginesCoverEveryOperator) {
  const CompileOptions options{GetParam()};
  std::size_t exact = 0;
  std::size_t compared = 0;
  for (int i = 0; i < 63; ++i) {  // 63 = 7 implications x 9 aggregations
    const std::string fll = synthetic_fll(i);
    SCOPED_TRACE("synthetic engine " + std::to_string(i) + ":\n" + fll);
    auto reference = fl_engine_from_fll(fll);
    auto compiled_source = fl_engine_from_fll(fll);
    for (const fl::RuleBlock* block : compiled_source->ruleBlocks()) {
      for (const fl::Rule* rule : block->rules()) {
        ASSERT_TRUE(rule->isLoaded()) << rule->getText();
      }
    }
    SideBySide both(std::move(reference), CompiledEngine::compile(*compiled_source, options));
    const auto specials = default_specials(both.reference());
    run_random(both, 1000 + static_cast<std::uint64_t>(i), kRowsPerEngine, specials);
    exact += both.exact();
    compared += both.compared();
  }
  // Bit-exact engines: identical arithmetic in the same order, every value bit-identical.
  if (options.bit_exact) {
    EXPECT_EQ(exact, compared);
  }
  RecordProperty("bit_identical", std::to_string(exact) + "/" + std::to_string(compared));
}

TEST_P(FuzzyDifferential, CentroidEveryImplicationAndAggregation) {
  const CompileOptions options{GetParam()};
  for (std::size_t t = 0; t < kTNorms.size(); ++t) {
    for (std::size_t s = 0; s < kSNorms.size(); ++s) {
      const std::string fll =
          centroid_fll(kTNorms[t], kSNorms[s], (t + s) % 2 == 0 ? 200 : 101);  // 101: tails
      SCOPED_TRACE(std::string(kTNorms[t]) + " / " + kSNorms[s]);
      SideBySide both(fl_engine_from_fll(fll),
                      CompiledEngine::compile(*fl_engine_from_fll(fll), options));
      run_random(both, 77 + 9 * t + s, 60, default_specials(both.reference()));
      if (options.bit_exact) {
        EXPECT_EQ(both.exact(), both.compared());
      }
    }
  }
}

TEST_P(FuzzyDifferential, DisabledVariablesAndRules) {
  const std::string fll =
      "Engine: disabled\n"
      "InputVariable: a\n  enabled: false\n  range: 0 1\n  term: lo Ramp 1 0\n  term: hi Ramp 0 1\n"
      "InputVariable: b\n  enabled: true\n  range: 0 1\n  term: lo Ramp 1 0\n  term: hi Ramp 0 1\n"
      "OutputVariable: y\n  enabled: true\n  range: 0 1\n  aggregation: Maximum\n"
      "  defuzzifier: Centroid 100\n  default: 0.3\n  lock-previous: true\n"
      "  term: lo Triangle 0 0.25 0.5\n  term: hi Triangle 0.5 0.75 1\n"
      "OutputVariable: off\n  enabled: false\n  range: 0 1\n  aggregation: Maximum\n"
      "  defuzzifier: Centroid 100\n  default: 0.7\n  term: lo Triangle 0 0.25 0.5\n"
      "RuleBlock: r\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: Minimum\n"
      "  rule: if a is hi or b is hi then y is hi and off is lo\n"
      "  rule: if b is lo then y is lo\n";
  auto source = fl_engine_from_fll(fll);
  source->getRuleBlock(0)->getRule(1)->setEnabled(false);
  auto reference = fl_engine_from_fll(fll);
  reference->getRuleBlock(0)->getRule(1)->setEnabled(false);
  SideBySide both(std::move(reference), CompiledEngine::compile(*source, {GetParam()}));
  run_random(both, 7, 200, default_specials(both.reference()));
}

// The grouped Maximum/Centroid path (CompiledEngine::fast_path): rule weights (0, < 1, > 1),
// one-, two- and three-proposition chains, a rule concluding two terms of one output and
// terms of two outputs, two blocks with different implications, a disabled rule and block,
// terms no rule concludes, inputs where nothing fires (default, lock-previous, lock-range),
// and an input term of infinite height, whose infinite degrees leave the fast path.
std::string fast_path_fll(bool infinite_height) {
  std::ostringstream f;
  f << "Engine: fast\n"
    << "InputVariable: a\n  range: -1 1\n  lock-range: true\n"
    << "  term: n Trapezoid -1 -1 -0.6 -0.2\n  term: z Triangle -0.5 0 0.5\n"
    << "  term: p Trapezoid 0.2 0.6 1 1\n  term: r Ramp -1 1\n"
    << "InputVariable: b\n  range: 0 2\n"
    << "  term: lo Triangle 0 0.3 0.9\n  term: mid Triangle 0.6 1 1.4 "
    << (infinite_height ? "inf" : "0.8") << "\n  term: hi Ramp 1.2 1.8\n"
    << "InputVariable: c\n  range: 0 1\n  term: on Triangle 0.2 0.6 1.0\n"
    << "OutputVariable: y\n  range: -1 1\n  lock-range: true\n  aggregation: Maximum\n"
    << "  defuzzifier: Centroid 100\n  default: nan\n  lock-previous: true\n"
    << "  term: l Triangle -1 -0.5 0\n  term: m Triangle -0.3 0 0.3\n"
    << "  term: h Trapezoid 0 0.5 1 1\n  term: never Triangle -1 0 1\n"
    << "OutputVariable: w\n  range: 0 1\n  aggregation: Maximum\n"
    << "  defuzzifier: Centroid 37\n  default: 0.25\n"
    << "  term: w0 Ramp 1 0\n  term: w1 Ramp 0 1\n  term: w2 Triangle 0.3 0.5 0.7 0.6\n"
    << "RuleBlock: first\n  conjunction: Minimum\n  implication: Minimum\n"
    << "  activation: General\n"
    << "  rule: if a is n and b is lo then y is l\n"
    << "  rule: if a is z and b is mid and c is on then y is m with 0.5\n"
    << "  rule: if b is hi then y is h with 1.3\n"
    << "  rule: if a is p and b is lo then y is h and y is m\n"
    << "  rule: if a is r and c is on then y is h with 0\n"
    << "  rule: if a is z then y is l\n"
    << "RuleBlock: second\n  conjunction: Minimum\n  implication: AlgebraicProduct\n"
    << "  activation: General\n"
    << "  rule: if b is mid then w is w1\n"
    << "  rule: if a is n and b is hi and c is on then w is w0 with 0.7\n"
    << "  rule: if b is lo then w is w2\n"
    << "RuleBlock: off\n  enabled: false\n  conjunction: Minimum\n  implication: Minimum\n"
    << "  activation: General\n  rule: if a is z then y is never and w is w0\n";
  return f.str();
}

TEST_P(FuzzyDifferential, FastPathRuleBases) {
  const CompileOptions options{GetParam()};
  for (const bool infinite : {false, true}) {
    const std::string fll = fast_path_fll(infinite);
    SCOPED_TRACE(fll);
    auto source = fl_engine_from_fll(fll);
    source->getRuleBlock(0)->getRule(5)->setEnabled(false);
    auto reference = fl_engine_from_fll(fll);
    reference->getRuleBlock(0)->getRule(5)->setEnabled(false);
    SideBySide both(std::move(reference), CompiledEngine::compile(*source, options));
    EXPECT_EQ(both.compiled().fast_path(), !options.bit_exact);
    run_random(both, infinite ? 11 : 12, 2000, default_specials(both.reference()));
    if (options.bit_exact) {
      EXPECT_EQ(both.exact(), both.compared());
    }
  }
  // The benchmark's paper-like rule base and the Debian Mamdani examples of that shape take it.
  for (const std::string name : {"mamdani/ObstacleAvoidance.fll", "mamdani/SimpleDimmer.fll"}) {
    EXPECT_EQ(CompiledEngine::load_file((kExamples / name).string(), options).fast_path(),
              !options.bit_exact)
        << name;
  }
  const auto paper_like =
      std::filesystem::path(FUZZYNAV_SOURCE_DIR) / "tests/bench/engine/paper_like.fll";
  EXPECT_EQ(CompiledEngine::load_file(paper_like.string(), options).fast_path(),
            !options.bit_exact);
}

// The kernels' instruction sets (simd_kernels.hpp). ctest runs the differential, example and
// FuzzySimd tests once more with FUZZYNAV_SIMD=scalar, the portable kernels (the only ones off
// x86-64); the test below checks that the variable took effect, the one after it that every
// instruction set this CPU has gives the same bits, engine by engine, in both modes.
using simd::InstructionSet;
constexpr std::array<InstructionSet, 3> kInstructionSets = {
    InstructionSet::kAvx2, InstructionSet::kSse2, InstructionSet::kScalar};

TEST(FuzzySimd, EnvironmentPicksTheInstructionSet) {
  const char* env = std::getenv("FUZZYNAV_SIMD");  // NOLINT(concurrency-mt-unsafe)
  if (env == nullptr) {
    // The best the CPU has.
    for (const InstructionSet set : kInstructionSets) {
      if (simd::available(set)) {
        EXPECT_EQ(simd::name_of(simd::active()), simd::name_of(set));
        return;
      }
    }
    FAIL() << "no instruction set available";
  }
  const auto wanted = simd::instruction_set_from_name(env);
  ASSERT_TRUE(wanted.has_value()) << "FUZZYNAV_SIMD=" << env;
  ASSERT_TRUE(simd::available(*wanted)) << env << " is not available on this CPU or build";
  EXPECT_EQ(simd::name_of(simd::active()), env);
}

// Restores the instruction set in use when it goes out of scope.
class KeepInstructionSet {
 public:
  KeepInstructionSet() : set_(simd::active()) {}
  ~KeepInstructionSet() { simd::use(set_); }
  KeepInstructionSet(const KeepInstructionSet&) = delete;
  KeepInstructionSet& operator=(const KeepInstructionSet&) = delete;

 private:
  InstructionSet set_;
};

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b) ||
         (std::isnan(a) && std::isnan(b));
}

// `rows` random rows (as run_random draws them) through `engine` once per available
// instruction set, each from a fresh workspace; every output must have the bits of the first.
void expect_same_bits_on_every_set(const fl::Engine& source, const CompileOptions& options,
                                   std::uint64_t seed, int rows) {
  const CompiledEngine engine = CompiledEngine::compile(source, options);
  const auto specials = default_specials(source);
  std::mt19937_64 rng(seed);
  std::vector<double> inputs(static_cast<std::size_t>(rows) * engine.input_count());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const std::size_t i = k % engine.input_count();
    inputs[k] = draw(rng, engine.input_min(i), engine.input_max(i), specials[i]);
  }
  std::vector<double> first;
  std::string first_set;
  for (const InstructionSet set : kInstructionSets) {
    if (!simd::use(set)) continue;
    Workspace ws = engine.make_workspace();
    std::vector<double> out(static_cast<std::size_t>(rows) * engine.output_count());
    for (std::size_t r = 0; r < static_cast<std::size_t>(rows); ++r) {
      engine.process(
          std::span<const double>(inputs).subspan(r * engine.input_count(), engine.input_count()),
          std::span<double>(out).subspan(r * engine.output_count(), engine.output_count()), ws);
    }
    if (first.empty()) {
      first = out;
      first_set = simd::name_of(set);
      continue;
    }
    for (std::size_t k = 0; k < out.size(); ++k) {
      ASSERT_TRUE(same_bits(out[k], first[k]))
          << simd::name_of(set) << " vs " << first_set << ": row " << k / engine.output_count()
          << " output " << k % engine.output_count() << ": " << out[k] << " vs " << first[k];
    }
  }
}

TEST(FuzzySimd, EveryInstructionSetGivesTheSameBits) {
  const KeepInstructionSet keep;
  std::string sets;
  [[maybe_unused]] int count = 0;
  for (const InstructionSet set : kInstructionSets) {
    if (simd::available(set)) {
      sets += std::string(simd::name_of(set)) + " ";
      ++count;
    }
  }
  RecordProperty("instruction_sets", sets);
#if defined(__x86_64__)
  ASSERT_GE(count, 2) << sets;  // scalar and SSE2 at least: something to compare
#endif
  for (const bool bit_exact : {false, true}) {
    const CompileOptions options{bit_exact};
    SCOPED_TRACE(bit_exact ? "bit-exact" : "default");
    // The Debian examples, the benchmark's paper-like rule base and the planner's.
    auto files = reference_examples();
    const std::filesystem::path source_dir = FUZZYNAV_SOURCE_DIR;
    files.push_back(source_dir / "tests/bench/engine/paper_like.fll");
    for (const auto& entry : std::filesystem::directory_iterator(source_dir / "config/rules")) {
      if (entry.path().extension() == ".fll") files.push_back(entry.path());
    }
    for (const auto& file : files) {
      SCOPED_TRACE(file.string());
      expect_same_bits_on_every_set(*fl_engine_from_file(file), options, 5, 300);
    }
    for (int i = 0; i < 63; ++i) {
      SCOPED_TRACE("synthetic engine " + std::to_string(i));
      expect_same_bits_on_every_set(*fl_engine_from_fll(synthetic_fll(i)), options,
                                    2000 + static_cast<std::uint64_t>(i), 100);
    }
    for (std::size_t t = 0; t < kTNorms.size(); ++t) {
      for (std::size_t s = 0; s < kSNorms.size(); ++s) {
        SCOPED_TRACE(std::string(kTNorms[t]) + " / " + kSNorms[s]);
        const std::string fll = centroid_fll(kTNorms[t], kSNorms[s], (t + s) % 2 == 0 ? 200 : 101);
        expect_same_bits_on_every_set(*fl_engine_from_fll(fll), options, 300 + 9 * t + s, 60);
      }
    }
    for (const bool infinite : {false, true}) {
      expect_same_bits_on_every_set(*fl_engine_from_fll(fast_path_fll(infinite)), options,
                                    infinite ? 13 : 14, 500);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, FuzzyDifferential, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& mode) {
                           return mode.param ? "BitExact" : "Fast";
                         });

}  // namespace
}  // namespace fuzzynav::core::fuzzy::testing
