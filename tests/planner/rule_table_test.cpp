// Each rule of the paper's Table 1 (level 1) and Table 2 (level 2) yields its stated
// conclusion when its antecedents hold fully: only that rule fires, so the output is the
// centroid of the conclusion set and that set is the output's best match. fuzzylite itself
// is the reference for the set shapes and the centroid.
#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <array>
#include <memory>

#include "core/planner/fuzzy_planner.hpp"
#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

struct RuleCase {
  const char* rule;  // the paper's wording
  const char* in0_term;
  const char* in1_term;
  const char* conclusion;
};

// A value where `term` has membership 1 (triangle vertex, middle of a trapezoid's top).
double core_point(const fl::Term* term) {
  if (const auto* t = dynamic_cast<const fl::Triangle*>(term)) return t->getVertexB();
  if (const auto* z = dynamic_cast<const fl::Trapezoid*>(term)) {
    return 0.5 * (z->getVertexB() + z->getVertexC());
  }
  ADD_FAILURE() << "unexpected term class " << term->className();
  return 0.0;
}

void check_rules(const std::string& file, const fuzzy::CompiledEngine& compiled,
                 const std::vector<RuleCase>& cases) {
  std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromFile(file));
  ASSERT_NE(engine, nullptr);
  fl::InputVariable* in0 = engine->getInputVariable(0);
  fl::InputVariable* in1 = engine->getInputVariable(1);
  fl::OutputVariable* out = engine->getOutputVariable(0);
  for (const RuleCase& c : cases) {
    SCOPED_TRACE(c.rule);
    const double x0 = core_point(in0->getTerm(c.in0_term));
    const double x1 = core_point(in1->getTerm(c.in1_term));
    // The antecedents hold fully, and no other set of either input is active.
    for (const fl::Term* t : in0->terms()) {
      EXPECT_DOUBLE_EQ(t->membership(x0), t->getName() == c.in0_term ? 1.0 : 0.0) << t->getName();
    }
    for (const fl::Term* t : in1->terms()) {
      EXPECT_DOUBLE_EQ(t->membership(x1), t->getName() == c.in1_term ? 1.0 : 0.0) << t->getName();
    }
    // fuzzynav's compiled engine (what the planner runs) ...
    const std::array<double, 2> inputs{x0, x1};
    std::vector<double> outputs(compiled.output_count());
    fuzzy::Workspace ws = compiled.make_workspace();
    compiled.process(inputs, outputs, ws);
    const double y = outputs[compiled.output_index(out->getName())];
    // ... gives the centroid of the conclusion set alone.
    const fl::Term* conclusion = out->getTerm(c.conclusion);
    const double expected =
        fl::Centroid(100).defuzzify(conclusion, out->getMinimum(), out->getMaximum());
    EXPECT_NEAR(y, expected, 1e-9);
    // And the conclusion is the output set that matches it best.
    for (const fl::Term* t : out->terms()) {
      if (t->getName() != c.conclusion) {
        EXPECT_LT(t->membership(y), conclusion->membership(y)) << t->getName();
      }
    }
    // fuzzylite agrees.
    in0->setValue(x0);
    in1->setValue(x1);
    engine->process();
    EXPECT_NEAR(out->getValue(), y, 1e-9);
  }
}

class PaperTables : public ::testing::Test {
 protected:
  PlannerConfig config_ = testing::shipped_config(PlannerKind::kFuzzy);
  FuzzyPlanner planner_{config_};
};

TEST_F(PaperTables, Table1Level1) {
  check_rules(
      config_.fuzzy.level1_rules, planner_.level1(),
      {
          {"very far and far left -> very safe", "very_far", "far_left", "very_safe"},
          {"very far and quite left -> quite safe", "very_far", "quite_left", "quite_safe"},
          {"very far and forward -> safe", "very_far", "forward", "safe"},
          {"close and forward -> dangerous", "close", "forward", "dangerous"},
          {"very close and forward -> very dangerous", "very_close", "forward", "very_dangerous"},
      });
}

TEST_F(PaperTables, Table2Level2) {
  check_rules(
      config_.fuzzy.level2_rules, planner_.level2(),
      {
          {"very safe and far left -> very small right", "very_safe", "far_left",
           "very_small_right"},
          {"very safe and close left -> small right", "very_safe", "close_left", "small_right"},
          {"dangerous and quite right -> big left", "dangerous", "quite_right", "big_left"},
          {"very dangerous and far left -> small right", "very_dangerous", "far_left",
           "small_right"},
          {"very dangerous and forward -> very big right", "very_dangerous", "forward",
           "very_big_right"},
      });
}

// Level 1's output sets feed level 2's input sets: each level-1 conclusion, at its centroid,
// is fully the same-named level-2 set, so the two levels chain without loss.
TEST_F(PaperTables, LevelsChain) {
  std::unique_ptr<fl::Engine> l1(fl::FllImporter().fromFile(config_.fuzzy.level1_rules));
  std::unique_ptr<fl::Engine> l2(fl::FllImporter().fromFile(config_.fuzzy.level2_rules));
  const fl::OutputVariable* danger_out = l1->getOutputVariable("danger");
  const fl::InputVariable* danger_in = l2->getInputVariable("danger");
  for (const fl::Term* t : danger_out->terms()) {
    const double c = fl::Centroid(100).defuzzify(t, 0.0, 1.0);
    EXPECT_DOUBLE_EQ(danger_in->getTerm(t->getName())->membership(c), 1.0) << t->getName();
  }
}

// Every combination of input sets fires exactly one rule (the rule bases are complete).
TEST_F(PaperTables, RuleBasesAreComplete) {
  for (const std::string& file :
       {config_.fuzzy.level1_rules, config_.fuzzy.level2_rules, config_.fuzzy.goal_level1_rules}) {
    SCOPED_TRACE(file);
    std::unique_ptr<fl::Engine> e(fl::FllImporter().fromFile(file));
    const std::size_t n0 = e->getInputVariable(0)->numberOfTerms();
    const std::size_t n1 = e->getInputVariable(1)->numberOfTerms();
    EXPECT_EQ(e->getRuleBlock(0)->numberOfRules(), n0 * n1);
    for (const fl::Term* a : e->getInputVariable(0)->terms()) {
      for (const fl::Term* b : e->getInputVariable(1)->terms()) {
        e->getInputVariable(0)->setValue(core_point(a));
        e->getInputVariable(1)->setValue(core_point(b));
        e->process();
        EXPECT_TRUE(std::isfinite(e->getOutputVariable(0)->getValue()))
            << a->getName() << " " << b->getName();
      }
    }
  }
}

}  // namespace
}  // namespace fuzzynav::core
