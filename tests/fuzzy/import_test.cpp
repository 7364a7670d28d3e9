// Import through FIS and FCL, malformed files, zero allocation per evaluation, and the small
// parts of the public API.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/fuzzy/importer.hpp"
#include "tests/fuzzy/reference.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::core::fuzzy::testing {
namespace {

// The .fis and .fcl twins of each example load and agree with fuzzylite's engine of the same
// file; and they agree with the .fll engine wherever fuzzylite's readings of the two files
// agree. (Some twins are other engines: FIS cannot hold a hybrid engine, and the AllTerms
// twins carry Centroid 100 for 200; there the test still demands the fuzzylite answer.)
TEST(FuzzyImport, FisAndFclTwinsAgreeWithFll) {
  int twins = 0;
  int identical_twins = 0;
  int refused = 0;
  for (const auto& fll : reference_examples()) {
    const FldTable table = read_fld(std::filesystem::path(fll).replace_extension(".fld"));
    for (const char* ext : {".fis", ".fcl"}) {
      const auto twin = std::filesystem::path(fll).replace_extension(ext);
      if (!std::filesystem::exists(twin)) continue;
      SCOPED_TRACE(twin.string());
      ++twins;
      // A twin whose rules fuzzylite cannot parse (FIS has no output variables in antecedents,
      // so Laundry.fis holds "if  then ...") is refused at load instead of silently dropped.
      auto reference = fl_engine_from_file(twin);
      bool all_loaded = true;
      for (const fl::RuleBlock* block : reference->ruleBlocks()) {
        for (const fl::Rule* rule : block->rules()) all_loaded = all_loaded && rule->isLoaded();
      }
      if (!all_loaded) {
        EXPECT_THROW((void)CompiledEngine::load_file(twin.string()), LoadError);
        ++refused;
        continue;
      }
      SideBySide original(fl_engine_from_file(fll), CompiledEngine::load_file(fll.string()));
      SideBySide both(std::move(reference), CompiledEngine::load_file(twin.string()));
      ASSERT_EQ(both.compiled().input_count(), original.compiled().input_count());
      ASSERT_EQ(both.compiled().output_count(), original.compiled().output_count());
      double worst = 0.0;
      for (const auto& row : table.rows) {
        ASSERT_LE(both.step(row), 1e-9);
        ASSERT_LE(original.step(row), 1e-9);
        for (std::size_t o = 0; o < both.compiled().output_count(); ++o) {
          const double range = both.compiled().output_max(o) - both.compiled().output_min(o);
          const double ours =
              relative_difference(both.our_outputs()[o], original.our_outputs()[o], range);
          const double theirs =
              relative_difference(both.fl_outputs()[o], original.fl_outputs()[o], range);
          ASSERT_LE(ours, theirs + 1e-9) << both.compiled().output_name(o);
          worst = std::max(worst, ours);
        }
      }
      if (worst <= 1e-9) ++identical_twins;
    }
  }
  EXPECT_GE(twins, 28);
  EXPECT_GE(identical_twins, 18);  // the rest differ in fuzzylite too (resolution, hybrid)
  EXPECT_LE(refused, 3);
  RecordProperty("twins_equal_to_fll", std::to_string(identical_twins) + "/" +
                                           std::to_string(twins) + ", refused " +
                                           std::to_string(refused));
}

class MalformedFiles : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / "fuzzynav_malformed";
    std::filesystem::create_directories(dir);
    const auto path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // Loads `text` as `name` and returns what() of the LoadError.
  std::string error_of(const std::string& name, const std::string& text) {
    const std::string path = write(name, text);
    try {
      (void)CompiledEngine::load_file(path);
    } catch (const LoadError& e) {
      EXPECT_EQ(e.file(), path);
      return e.what();
    }
    ADD_FAILURE() << "no LoadError for\n" << text;
    return {};
  }
  std::string path_of(const std::string& name) {
    return (std::filesystem::temp_directory_path() / "fuzzynav_malformed" / name).string();
  }
};

const std::string kHead =
    "Engine: bad\n"                  // 1
    "InputVariable: x\n"             // 2
    "  range: 0 1\n"                 // 3
    "  term: lo Ramp 1 0\n"          // 4
    "  term: hi Ramp 0 1\n"          // 5
    "OutputVariable: y\n"            // 6
    "  range: 0 1\n"                 // 7
    "  aggregation: Maximum\n"       // 8
    "  defuzzifier: Centroid 100\n"  // 9
    "  term: a Triangle 0 0.5 1\n";  // 10
const std::string kBlock =
    "RuleBlock: r\n"            // 11
    "  conjunction: Minimum\n"  // 12
    "  disjunction: Maximum\n"  // 13
    "  implication: Minimum\n"  // 14
    "  activation: General\n";  // 15

TEST_F(MalformedFiles, TheUnbrokenFileLoads) {
  const std::string path = write("good.fll", kHead + kBlock + "  rule: if x is lo then y is a\n");
  EXPECT_EQ(CompiledEngine::load_file(path).rule_count(), 1U);
}

TEST_F(MalformedFiles, UnknownTermClass) {
  const std::string text = kHead + "  term: b Blob 1 2\n" + kBlock;
  const std::string what = error_of("term.fll", text);
  EXPECT_EQ(what.rfind(path_of("term.fll") + ":11: ", 0), 0U) << what;
  EXPECT_NE(what.find("Blob"), std::string::npos) << what;
}

TEST_F(MalformedFiles, FunctionTermRefused) {
  const std::string text = kHead + "  term: f Function x*x\n" + kBlock;
  const std::string what = error_of("function.fll", text);
  EXPECT_EQ(what.rfind(path_of("function.fll") + ":11: ", 0), 0U) << what;
  EXPECT_NE(what.find("Function"), std::string::npos) << what;
}

TEST_F(MalformedFiles, RuleWithUnknownTerm) {
  const std::string text =
      kHead + kBlock + "  rule: if x is lo then y is a\n" + "  rule: if x is medium then y is a\n";
  const std::string what = error_of("rule.fll", text);
  EXPECT_EQ(what.rfind(path_of("rule.fll") + ":17: ", 0), 0U) << what;
  EXPECT_NE(what.find("medium"), std::string::npos) << what;
}

TEST_F(MalformedFiles, UnknownKey) {
  const std::string text = kHead + "  colour: blue\n" + kBlock;
  const std::string what = error_of("key.fll", text);
  EXPECT_EQ(what.rfind(path_of("key.fll") + ":11: ", 0), 0U) << what;
}

TEST_F(MalformedFiles, MissingColon) {
  const std::string text = kHead + kBlock + "  rule if x is lo then y is a\n";
  const std::string what = error_of("colon.fll", text);
  EXPECT_EQ(what.rfind(path_of("colon.fll") + ":16: ", 0), 0U) << what;
}

TEST_F(MalformedFiles, UnsupportedActivationAndNorm) {
  std::string text = kHead + kBlock + "  rule: if x is lo then y is a\n";
  text.replace(text.find("activation: General"), 19, "activation: Highest 2");
  std::string what = error_of("activation.fll", text);
  EXPECT_EQ(what.rfind(path_of("activation.fll") + ":15: ", 0), 0U) << what;
  EXPECT_NE(what.find("Highest"), std::string::npos) << what;

  text = kHead + kBlock + "  rule: if x is lo then y is a\n";
  text.replace(text.find("aggregation: Maximum"), 20, "aggregation: none");
  what = error_of("aggregation.fll", text);
  EXPECT_NE(what.find("aggregation"), std::string::npos) << what;
  EXPECT_EQ(what.rfind(path_of("aggregation.fll") + ":", 0), 0U) << what;
}

TEST_F(MalformedFiles, MissingFileAndUnknownFormat) {
  try {
    (void)CompiledEngine::load_file("/nonexistent/rules.fll");
    ADD_FAILURE();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/rules.fll: cannot open file");
  }
  const std::string what = error_of("rules.txt", kHead);
  EXPECT_NE(what.find("unknown rule base format"), std::string::npos) << what;
}

TEST(FuzzyEngineApi, NamesIndicesAndRanges) {
  const auto e = CompiledEngine::load_file((kExamples / "mamdani/Laundry.fll").string());
  EXPECT_EQ(e.name(), "Laundry");
  ASSERT_EQ(e.input_count(), 2U);
  ASSERT_EQ(e.output_count(), 2U);
  EXPECT_EQ(e.input_index("Dirt"), 1U);
  EXPECT_EQ(e.output_name(e.output_index("Cycle")), "Cycle");
  EXPECT_THROW((void)e.input_index("Nope"), std::out_of_range);
  try {
    (void)e.output_index("Nope");
  } catch (const std::out_of_range& ex) {
    EXPECT_NE(std::string(ex.what()).find("Nope"), std::string::npos);
  }
  EXPECT_EQ(e.input_min(0), 0.0);
  EXPECT_EQ(e.input_max(0), 6.0);
  // Wrong sizes are a caller bug; the answer is NaN, never a crash.
  auto ws = e.make_workspace();
  std::vector<double> in(1, 1.0);
  std::vector<double> out(2, 0.0);
  e.process(in, out, ws);
  EXPECT_TRUE(std::isnan(out[0]) && std::isnan(out[1]));
}

TEST(FuzzyEngineApi, LockPreviousKeepsLastValidOutputUntilReset) {
  const std::string fll =
      "Engine: memory\nInputVariable: x\n  range: 0 1\n  term: hi Rectangle 0.5 1\n"
      "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n"
      "  default: 0.1\n  lock-previous: true\n  term: a Triangle 0.6 0.8 1\n"
      "RuleBlock: r\n  implication: Minimum\n  rule: if x is hi then y is a\n";
  const auto e = CompiledEngine::compile(*fl_engine_from_fll(fll));
  auto ws = e.make_workspace();
  double y = 0.0;
  const double lo = 0.2;
  const double hi = 0.9;
  e.process({&lo, 1}, {&y, 1}, ws);
  EXPECT_DOUBLE_EQ(y, 0.1);  // nothing fired, no previous: default
  e.process({&hi, 1}, {&y, 1}, ws);
  const double fired = y;
  EXPECT_NEAR(fired, 0.8, 1e-3);
  e.process({&lo, 1}, {&y, 1}, ws);
  EXPECT_EQ(y, fired);  // locked
  ws.reset();
  e.process({&lo, 1}, {&y, 1}, ws);
  EXPECT_DOUBLE_EQ(y, 0.1);
}

// The real-time contract: no heap allocation in process(), for every example.
TEST(FuzzyRealTime, ProcessNeverAllocates) {
  for (const auto& fll : reference_examples()) {
    SCOPED_TRACE(fll.string());
    const auto e = CompiledEngine::load_file(fll.string());
    auto ws = e.make_workspace();
    std::mt19937_64 rng(3);
    std::vector<std::vector<double>> rows(64, std::vector<double>(e.input_count()));
    for (auto& row : rows) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        std::uniform_real_distribution<double> u(e.input_min(i), e.input_max(i));
        row[i] = u(rng);
      }
    }
    rows[0].assign(e.input_count(), fl::nan);
    rows[1].assign(e.input_count(), fl::inf);
    std::vector<double> out(e.output_count());
    const fuzzynav::testing::AllocationScope scope;
    for (int k = 0; k < 10000; ++k)
      e.process(rows[static_cast<std::size_t>(k) % rows.size()], out, ws);
    EXPECT_EQ(scope.allocations(), 0U);
  }
}

TEST(FuzzyImport, FindLineMatchesWholeWords) {
  const std::string text = "a: x\nterm: lo Ramp\nterm: low Ramp\n";
  EXPECT_EQ(find_line(text, "low"), 3U);
  EXPECT_EQ(find_line(text, "lo"), 2U);
  EXPECT_EQ(find_line(text, "Ramp", "low"), 3U);
  EXPECT_EQ(find_line(text, "missing"), 0U);
}

}  // namespace
}  // namespace fuzzynav::core::fuzzy::testing
