// Edge-case tables per term type (after fuzzylite's test/TestTerm.cpp): NaN, +-inf, the
// parameters themselves and points within macheps of them, against fl::Term::membership and
// fl::Term::tsukamoto on the same parameters.
#include "core/fuzzy/term.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "tests/fuzzy/reference.hpp"

namespace fuzzynav::core::fuzzy::testing {
namespace {

struct TermCase {
  TermKind kind;
  const char* parameters;  // fuzzylite's configure() text; the last extra one is the height
};

const TermCase kCases[] = {
    {TermKind::kTriangle, "-1 0 1"},
    {TermKind::kTriangle, "-inf 0 1"},
    {TermKind::kTriangle, "-1 0 inf 0.5"},
    {TermKind::kTriangle, "0 0 0"},
    {TermKind::kTrapezoid, "-1 -0.5 0.5 1"},
    {TermKind::kTrapezoid, "-inf -0.5 0.5 inf"},
    {TermKind::kTrapezoid, "0 0 1 1 0.7"},
    {TermKind::kRamp, "-1 1"},
    {TermKind::kRamp, "1 -1"},
    {TermKind::kRamp, "0.5 0.5"},
    {TermKind::kRamp, "-inf inf"},
    {TermKind::kRectangle, "-0.5 0.5"},
    {TermKind::kRectangle, "-inf 0 0.3"},
    {TermKind::kDiscrete, "-1 0 -0.5 1 0 0.2 0.5 1 1 0"},
    {TermKind::kDiscrete, "0 0.5"},
    {TermKind::kDiscrete, "0 0 1 1 0.5 0.2 0.6"},  // unsorted, as fuzzylite leaves it
    {TermKind::kSigmoid, "0 10"},
    {TermKind::kSigmoid, "0 -inf"},
    {TermKind::kSigmoid, "0.2 0 0.5"},
    {TermKind::kSigmoidProduct, "-0.5 10 -10 0.5"},
    {TermKind::kSigmoidDifference, "-0.5 10 10 0.5 0.8"},
    {TermKind::kConcave, "0.2 0.6"},
    {TermKind::kConcave, "0.6 0.2"},
    {TermKind::kConcave, "0.5 0.5"},
    {TermKind::kGaussian, "0 0.3"},
    {TermKind::kGaussian, "0 0"},
    {TermKind::kGaussianProduct, "-0.2 0.2 0.2 0.3"},
    {TermKind::kCosine, "0 1"},
    {TermKind::kCosine, "0 0"},
    {TermKind::kSShape, "-0.5 0.5"},
    {TermKind::kSShape, "0.5 -0.5"},
    {TermKind::kZShape, "-0.5 0.5 0.6"},
    {TermKind::kPiShape, "-1 -0.3 0.3 1"},
    {TermKind::kPiShape, "0 0 0 0"},
    {TermKind::kBell, "0 0.4 2"},
    {TermKind::kBell, "0 0 2"},
    {TermKind::kSpike, "0 1"},
    {TermKind::kSpike, "0 0"},
    {TermKind::kBinary, "0 1"},
    {TermKind::kBinary, "0 -inf"},
    {TermKind::kBinary, "0 0"},
    {TermKind::kConstant, "0.4"},
    {TermKind::kConstant, "nan"},
};

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

// Our tagged struct from the fuzzylite term, reading only its public parameter text.
Term from_parameters(TermKind kind, const fl::Term& t, std::vector<DiscretePoint>& points) {
  Term r;
  r.kind = kind;
  r.height = t.getHeight();
  if (kind == TermKind::kDiscrete) {
    const auto& d = dynamic_cast<const fl::Discrete&>(t);
    r.pool_begin = static_cast<std::uint32_t>(points.size());
    r.pool_count = static_cast<std::uint32_t>(d.xy().size());
    points.insert(points.end(), d.xy().begin(), d.xy().end());
    return r;
  }
  const auto values = fl::Op::toScalars(t.parameters());
  for (std::size_t i = 0; i < values.size() && i < r.p.size(); ++i) r.p[i] = values[i];
  if (kind == TermKind::kTriangle) r.p[3] = 0.0;  // the 4th value printed is the height
  return r;
}

TEST(FuzzyTerms, EdgeCaseTablesMatchFuzzylite) {
  const double eps = fl::fuzzylite::macheps();
  for (const TermCase& c : kCases) {
    const std::string cls(name_of(c.kind));
    SCOPED_TRACE(cls + " " + c.parameters);
    std::unique_ptr<fl::Term> reference(
        fl::FactoryManager::instance()->term()->constructObject(cls));
    reference->configure(c.parameters);
    std::vector<DiscretePoint> points;
    const Term ours = from_parameters(c.kind, *reference, points);
    const TermContext ctx{points, {}, {}, eps};

    std::vector<double> xs = {fl::nan, fl::inf, -fl::inf, 0.0,    -0.0, 1.0,  -1.0,
                              0.25,    -0.75,   1e300,    -1e300, 5e-7, -5e-7};
    for (const double p : fl::Op::toScalars(c.parameters)) {
      for (const double d : {0.0, 5e-7, -5e-7, 2e-6, -2e-6}) xs.push_back(p + d);
    }
    for (const double x : xs) {
      EXPECT_TRUE(same(membership(ours, x, ctx), reference->membership(x)))
          << "x=" << x << " ours=" << membership(ours, x, ctx)
          << " fuzzylite=" << reference->membership(x);
    }
    for (const double w : {0.0, 1.0, 0.5, 0.25, 1e-7, 1.0 - 1e-7, fl::nan, 2.0, -1.0}) {
      EXPECT_TRUE(same(tsukamoto(ours, w, -1.0, 1.0, ctx), reference->tsukamoto(w, -1.0, 1.0)))
          << "w=" << w << " ours=" << tsukamoto(ours, w, -1.0, 1.0, ctx)
          << " fuzzylite=" << reference->tsukamoto(w, -1.0, 1.0);
    }
  }
}

TEST(FuzzyTerms, NamesRoundTrip) {
  for (int k = 0; k <= static_cast<int>(TermKind::kBinary); ++k) {
    const auto kind = static_cast<TermKind>(k);
    ASSERT_EQ(term_kind_from_name(name_of(kind)), kind);
    std::unique_ptr<fl::Term> t(
        fl::FactoryManager::instance()->term()->constructObject(std::string(name_of(kind))));
    EXPECT_EQ(t->className(), name_of(kind));
  }
  EXPECT_FALSE(term_kind_from_name("Function").has_value());
}

}  // namespace
}  // namespace fuzzynav::core::fuzzy::testing
