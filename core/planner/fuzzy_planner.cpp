#include "core/planner/fuzzy_planner.hpp"

#include <fl/Headers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/fuzzy/importer.hpp"
#include "core/geometry/angle.hpp"

namespace fuzzynav::core {

namespace {

// Where the goal unit's floor is taken: a point off the way, half-way to the goal.
constexpr double kFloorPosition = 0.5;

// danger^exponent; whole exponents (the usual case) by multiplication, cheaper than pow().
double weight_power(double x, double exponent) noexcept {
  const double whole = std::round(exponent);
  if (whole != exponent || whole < 0.0 || whole > 16.0) return std::pow(x, exponent);
  double r = 1.0;
  for (int i = 0; i < static_cast<int>(whole); ++i) r *= x;
  return r;
}

}  // namespace

int FuzzyPlanner::FlatRegions::find(double x) const noexcept {
  for (std::size_t i = 0; i < count; ++i) {
    if (x >= lo[i] && x <= hi[i]) return static_cast<int>(i);
  }
  return -1;
}

namespace {

using Evaluation = FuzzyPlanner::Evaluation;

// Whether `e` holds the result for the clamped inputs `x` in flat regions `region`.
bool matches(const Evaluation& e, const int (&region)[2], const double (&x)[2]) noexcept {
  for (int i = 0; i < 2; ++i) {
    if (e.region[i] != region[i] || (region[i] < 0 && !(e.in[i] == x[i]))) return false;
  }
  return true;
}

Evaluation make_evaluation(const int (&region)[2], const double (&x)[2], double out) noexcept {
  return Evaluation{{x[0], x[1]},
                    out,
                    {static_cast<std::int8_t>(region[0]), static_cast<std::int8_t>(region[1])}};
}

// Flat regions of one input variable: between consecutive term vertices (and the range
// ends) every term is linear, so a term equal at both ends of such an interval is constant
// on it. Only piecewise-linear term types are understood; any other gives no regions.
FuzzyPlanner::FlatRegions flat_regions_of(const fl::InputVariable& v) {
  FuzzyPlanner::FlatRegions r;
  std::vector<double> cuts{v.getMinimum(), v.getMaximum()};
  for (std::size_t t = 0; t < v.numberOfTerms(); ++t) {
    const fl::Term* term = v.getTerm(t);
    if (const auto* tri = dynamic_cast<const fl::Triangle*>(term)) {
      cuts.insert(cuts.end(), {tri->getVertexA(), tri->getVertexB(), tri->getVertexC()});
    } else if (const auto* trap = dynamic_cast<const fl::Trapezoid*>(term)) {
      cuts.insert(cuts.end(),
                  {trap->getVertexA(), trap->getVertexB(), trap->getVertexC(), trap->getVertexD()});
    } else if (const auto* rect = dynamic_cast<const fl::Rectangle*>(term)) {
      cuts.insert(cuts.end(), {rect->getStart(), rect->getEnd()});
    } else {
      return r;
    }
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  for (std::size_t k = 0; k + 1 < cuts.size() && r.count < r.lo.size(); ++k) {
    const double lo = cuts[k];
    const double hi = cuts[k + 1];
    if (lo < v.getMinimum() || hi > v.getMaximum() || !std::isfinite(lo) || !std::isfinite(hi)) {
      continue;
    }
    const double mid = 0.5 * (lo + hi);
    bool flat = true;
    for (std::size_t t = 0; t < v.numberOfTerms() && flat; ++t) {
      const fl::Term* term = v.getTerm(t);
      const double m = term->membership(mid);
      flat = term->membership(lo) == m && term->membership(hi) == m;
    }
    if (!flat) continue;
    if (r.count > 0 && r.hi[r.count - 1] == lo) {  // merge adjacent flat intervals with
      // equal memberships (a plateau split by another term's vertex outside its support)
      const double prev_mid = 0.5 * (r.lo[r.count - 1] + r.hi[r.count - 1]);
      bool same = true;
      for (std::size_t t = 0; t < v.numberOfTerms() && same; ++t) {
        same = v.getTerm(t)->membership(prev_mid) == v.getTerm(t)->membership(mid);
      }
      if (same) {
        r.hi[r.count - 1] = hi;
        continue;
      }
    }
    r.lo[r.count] = lo;
    r.hi[r.count] = hi;
    ++r.count;
  }
  return r;
}

// Where a term's membership is not zero, widened to infinity at its variable's range ends
// (inputs are clamped into range) and by one ulp where the end itself has membership (the
// box's intervals are open). Unknown term types: everywhere.
void term_support(const fl::Term& term, double min, double max, double& lo, double& hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  lo = -kInf;
  hi = kInf;
  if (const auto* tri = dynamic_cast<const fl::Triangle*>(&term)) {
    lo = tri->getVertexA();
    hi = tri->getVertexC();
  } else if (const auto* trap = dynamic_cast<const fl::Trapezoid*>(&term)) {
    lo = trap->getVertexA();
    hi = trap->getVertexD();
  } else if (const auto* rect = dynamic_cast<const fl::Rectangle*>(&term)) {
    lo = rect->getStart();
    hi = rect->getEnd();
  } else {
    return;
  }
  if (!(lo > min)) {
    lo = -kInf;
  } else if (term.membership(lo) != 0.0) {
    lo = std::nextafter(lo, -kInf);
  }
  if (!(hi < max)) {
    hi = kInf;
  } else if (term.membership(hi) != 0.0) {
    hi = std::nextafter(hi, kInf);
  }
}

// The union of the supports of the propositions on `v` in an antecedent; false when it has
// none. A hedged proposition counts as everywhere.
bool antecedent_support(const fl::Expression* e, const fl::InputVariable* v, double& lo,
                        double& hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (e == nullptr) return false;
  if (e->type() == fl::Expression::Proposition) {
    const auto* p = static_cast<const fl::Proposition*>(e);
    if (p->variable != v) return false;
    double a = -kInf;
    double b = kInf;
    if (p->hedges.empty() && p->term != nullptr) {
      term_support(*p->term, v->getMinimum(), v->getMaximum(), a, b);
    }
    lo = std::min(lo, a);
    hi = std::max(hi, b);
    return true;
  }
  const auto* op = static_cast<const fl::Operator*>(e);
  const bool left = antecedent_support(op->left, v, lo, hi);
  const bool right = antecedent_support(op->right, v, lo, hi);
  return left || right;
}

FuzzyPlanner::BarrierBox barrier_box_of(fl::Engine& engine, const char* offset_name,
                                        const char* position_name, double position_floor) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  fl::InputVariable* v[2] = {engine.getInputVariable(offset_name),
                             engine.getInputVariable(position_name)};
  v[0]->setValue(v[0]->getMaximum());
  v[1]->setValue(position_floor);
  // What the rule base says when nothing bars the way.
  std::vector<const fl::Term*> floor_terms;
  for (std::size_t b = 0; b < engine.numberOfRuleBlocks(); ++b) {
    const fl::RuleBlock* block = engine.getRuleBlock(b);
    for (std::size_t k = 0; k < block->numberOfRules(); ++k) {
      const fl::Rule* rule = block->getRule(k);
      if (!rule->isLoaded() || !(rule->getAntecedent()->activationDegree(
                                     block->getConjunction(), block->getDisjunction()) > 0.0)) {
        continue;
      }
      for (const fl::Proposition* c : rule->getConsequent()->conclusions()) {
        floor_terms.push_back(c->term);
      }
    }
  }
  FuzzyPlanner::BarrierBox box{{kInf, kInf}, {-kInf, -kInf}};  // empty
  for (std::size_t b = 0; b < engine.numberOfRuleBlocks(); ++b) {
    const fl::RuleBlock* block = engine.getRuleBlock(b);
    for (std::size_t k = 0; k < block->numberOfRules(); ++k) {
      const fl::Rule* rule = block->getRule(k);
      if (!rule->isLoaded()) continue;
      bool raises = false;  // concludes something else than the floor
      for (const fl::Proposition* c : rule->getConsequent()->conclusions()) {
        raises = raises ||
                 std::find(floor_terms.begin(), floor_terms.end(), c->term) == floor_terms.end();
      }
      if (!raises) continue;
      for (int i = 0; i < 2; ++i) {
        double lo = kInf;
        double hi = -kInf;
        if (!antecedent_support(rule->getAntecedent()->getExpression(), v[i], lo, hi)) {
          lo = -kInf;  // the rule does not look at this input
          hi = kInf;
        }
        box.lo[i] = std::min(box.lo[i], lo);
        box.hi[i] = std::max(box.hi[i], hi);
      }
    }
  }
  return box;
}

// The compiled engine of a rule file; compile errors name the file and line, as
// CompiledEngine::load_file's do.
fuzzy::CompiledEngine compile_rules(const std::string& path, const fl::Engine& engine,
                                    const std::string& text) {
  try {
    return fuzzy::CompiledEngine::compile(engine);
  } catch (const fuzzy::LoadError& e) {
    const std::size_t line = fuzzy::find_line(text, e.token(), e.context());
    throw fuzzy::LoadError(path, line, e.message(), e.token(), e.context());
  }
}

}  // namespace

const double* FuzzyPlanner::ResultMemo::find(const int (&region)[2],
                                             const double (&x)[2]) const noexcept {
  for (std::size_t i = 0; i < used_; ++i) {
    if (matches(entries_[i], region, x)) return &entries_[i].out;
  }
  return nullptr;
}

void FuzzyPlanner::ResultMemo::add(const Evaluation& e) noexcept {
  entries_[next_] = e;
  next_ = (next_ + 1) % kEntries;
  used_ = std::max(used_, next_ == 0 ? kEntries : next_);
}

struct FuzzyPlanner::Rules {
  RuleBase level1;
  RuleBase level2;
  RuleBase goal1;
  RuleBase goal2;
  BarrierBox barrier;
};

FuzzyPlanner::RuleBase FuzzyPlanner::load(const std::string& path, const fl::Engine& engine,
                                          const std::string& text, const char* in0, const char* in1,
                                          const char* out0, const char* out1) {
  RuleBase rb{compile_rules(path, engine, text)};
  const char* inputs[2] = {in0, in1};
  const char* outputs[2] = {out0, out1};
  try {
    for (int i = 0; i < 2; ++i) {
      rb.in[i] = rb.engine.input_index(inputs[i]);
      rb.in_min[i] = rb.engine.input_min(rb.in[i]);
      rb.in_max[i] = rb.engine.input_max(rb.in[i]);
      if (outputs[i] != nullptr) rb.out[i] = rb.engine.output_index(outputs[i]);
    }
  } catch (const std::out_of_range& e) {
    throw fuzzy::LoadError(path, 0, std::string("the planner needs ") + e.what());
  }
  if (rb.engine.input_count() != 2 || rb.engine.output_count() != (out1 != nullptr ? 2U : 1U)) {
    throw fuzzy::LoadError(path, 0,
                           "the planner needs exactly the inputs " + std::string(in0) + ", " + in1 +
                               " and the outputs it names");
  }
  // The terms, for the flat regions (the compiled engine keeps only flat arrays).
  rb.pure = true;
  for (std::size_t o = 0; o < engine.numberOfOutputVariables(); ++o) {
    rb.pure = rb.pure && !engine.getOutputVariable(o)->isLockPreviousValue();
  }
  for (int i = 0; i < 2; ++i) {
    rb.flat[i] = flat_regions_of(*engine.getInputVariable(inputs[i]));
  }
  return rb;
}

FuzzyPlanner::Rules FuzzyPlanner::load_rules(const FuzzyParams& params) {
  const auto load_file = [](const std::string& path, const char* in0, const char* in1,
                            const char* out0, const char* out1) {
    const fuzzy::ImportedEngine file = fuzzy::import_file(path);
    return load(path, *file.engine, file.text, in0, in1, out0, out1);
  };
  RuleBase level1 = load_file(params.level1_rules, "distance", "angle", "danger", nullptr);
  RuleBase level2 = load_file(params.level2_rules, "danger", "angle", "steering", nullptr);
  // Goal layer 1's imported engine also gives the barrier box.
  const fuzzy::ImportedEngine goal1_file = fuzzy::import_file(params.goal_level1_rules);
  RuleBase goal1 = load(params.goal_level1_rules, *goal1_file.engine, goal1_file.text, "offset",
                        "position", "goal_danger", nullptr);
  RuleBase goal2 = load_file(params.goal_level2_rules, "goal_danger", "goal_angle", "goal_steering",
                             "attention");
  const BarrierBox barrier =
      barrier_box_of(*goal1_file.engine, "offset", "position", kFloorPosition);
  return Rules{std::move(level1), std::move(level2), std::move(goal1), std::move(goal2), barrier};
}

FuzzyPlanner::FuzzyPlanner(const PlannerConfig& config, Options options)
    : FuzzyPlanner(config, options, load_rules(config.fuzzy)) {}

FuzzyPlanner::FuzzyPlanner(const PlannerConfig& config, Options options, Rules rules)
    : LocalPlanner(config),
      level1_(std::move(rules.level1)),
      level2_(std::move(rules.level2)),
      goal1_(std::move(rules.goal1)),
      goal2_(std::move(rules.goal2)),
      options_(options),
      barrier_(rules.barrier) {
  // The floor of the goal's dangerousness: a point far off the way, half-way to the goal.
  std::array<double, 2> in{};
  in[goal1_.in[0]] = goal1_.in_max[0];
  in[goal1_.in[1]] = kFloorPosition;
  std::array<double, 1> out{};
  fuzzy::Workspace ws = goal1_.engine.make_workspace();
  goal1_.engine.process(in, out, ws);
  if (!std::isfinite(out[0])) {
    throw fuzzy::LoadError(config.fuzzy.goal_level1_rules, 0,
                           "no rule fires for a point off the way to the goal");
  }
  goal_danger_floor_ = out[0];
}

FuzzyPlanner::~FuzzyPlanner() = default;

FuzzyPlanner::State::State(const FuzzyPlanner& maker)
    : LocalState(maker),
      workspaces{maker.level1_.engine.make_workspace(), maker.level2_.engine.make_workspace(),
                 maker.goal1_.engine.make_workspace(), maker.goal2_.engine.make_workspace()} {}

std::unique_ptr<LocalState> FuzzyPlanner::make_local_state() const {
  return std::unique_ptr<LocalState>(new State(*this));
}

void FuzzyPlanner::reset_local(LocalState& state) const noexcept {
  auto& s = static_cast<State&>(state);
  s.evaluations = {};
  s.shared = {};
  for (fuzzy::Workspace& ws : s.workspaces) ws.reset();
}

namespace {

// Evaluates a two-input rule base with its inputs clamped into range (fuzzylite gives no
// membership outside a variable's range, so clamping keeps "very far" very far).
template <typename RuleBaseT>
void evaluate(const RuleBaseT& rb, double x0, double x1, std::span<double> out,
              fuzzy::Workspace& ws) noexcept {
  std::array<double, 2> in{};
  in[rb.in[0]] = std::clamp(x0, rb.in_min[0], rb.in_max[0]);
  in[rb.in[1]] = std::clamp(x1, rb.in_min[1], rb.in_max[1]);
  rb.engine.process(in, out, ws);
}

// A single-output rule base through the reading's own memo (`local`, may be null), then the
// shared one (when allowed and the rule base is pure).
template <typename RuleBaseT>
double evaluate_once(const RuleBaseT& rb, double x0, double x1, bool reuse, Evaluation* local,
                     FuzzyPlanner::ResultMemo& memo, fuzzy::Workspace& ws) noexcept {
  std::array<double, 1> out{};
  if (!reuse || !rb.pure) {
    evaluate(rb, x0, x1, out, ws);
    return out[0];
  }
  const double x[2] = {std::clamp(x0, rb.in_min[0], rb.in_max[0]),
                       std::clamp(x1, rb.in_min[1], rb.in_max[1])};
  // The same inputs as last step (a far point of a fixed sensor): no region search.
  if (local != nullptr && local->region[0] >= -1 && local->in[0] == x[0] && local->in[1] == x[1]) {
    return local->out;
  }
  const int region[2] = {rb.flat[0].find(x[0]), rb.flat[1].find(x[1])};
  if (local != nullptr && matches(*local, region, x)) {
    local->in[0] = x[0];  // same regions: same output, and next time an exact match
    local->in[1] = x[1];
    return local->out;
  }
  // The shared memo serves what repeats across readings: inputs flat in both (e.g. far and
  // behind); a reading's own exact repeats are its local memo's (when it has one).
  const bool shared = (region[0] >= 0 && region[1] >= 0) || local == nullptr;
  if (const double* hit = shared ? memo.find(region, x) : nullptr) {
    if (local != nullptr) *local = make_evaluation(region, x, *hit);
    return *hit;
  }
  evaluate(rb, x[0], x[1], out, ws);
  const Evaluation e = make_evaluation(region, x, out[0]);
  if (shared) memo.add(e);
  if (local != nullptr) *local = e;
  return out[0];
}

// geometry::segment_coordinates from the robot to the goal, with the per-segment part (a
// square root and two divisions) done once per step instead of once per point; the same
// expressions, so the same bits.
class WayFrame {
 public:
  explicit WayFrame(const geometry::Vec2& goal_m) noexcept
      : length_(goal_m.norm()), u_(length_ > 0.0 ? geometry::Vec2(goal_m / length_) : goal_m) {}
  geometry::SegmentCoordinates coordinates(const geometry::Vec2& q) const noexcept {
    if (length_ <= 0.0) return {0.0, q.norm()};
    return {q.dot(u_) / length_, u_.x() * q.y() - u_.y() * q.x()};
  }

 private:
  double length_;
  geometry::Vec2 u_;
};

}  // namespace

PlanResult FuzzyPlanner::plan(const Perception& perception, const PlannerInput& input,
                              LocalState& local, Diagnostics& diag) const noexcept {
  PlanResult r;
  auto& state = static_cast<State&>(local);
  fuzzy::Workspace& ws_level1 = state.workspaces[0];
  fuzzy::Workspace& ws_level2 = state.workspaces[1];
  fuzzy::Workspace& ws_goal1 = state.workspaces[2];
  fuzzy::Workspace& ws_goal2 = state.workspaces[3];
  const FuzzyParams& p = config().fuzzy;
  const double radius_m = input.limits.radius_m;
  const bool reuse = options_.reuse_results;
  const WayFrame way(perception.goal_m);
  double sum_w = 0.0;
  double sum_w_tau = 0.0;
  double max_danger = 0.0;
  double goal_danger = goal_danger_floor_;
  bool fired = true;
  std::array<double, 1> out1{};
  for (const ObstaclePoint& o : perception.obstacles()) {
    std::array<Evaluation, 2>* memo =
        o.reading < state.evaluations.size() ? &state.evaluations[o.reading] : nullptr;
    const double danger = evaluate_once(level1_, o.clearance_m, o.angle_rad, reuse,
                                        memo ? &(*memo)[0] : nullptr, state.shared[0], ws_level1);
    const double tau = evaluate_once(level2_, danger, o.angle_rad, reuse,
                                     memo ? &(*memo)[1] : nullptr, state.shared[1], ws_level2);
    if (!std::isfinite(danger) || !std::isfinite(tau)) {
      fired = false;
      break;
    }
    if (o.reading < diag.point_danger.size()) {
      diag.point_danger[o.reading] = static_cast<float>(danger);
      diag.point_steering[o.reading] = static_cast<float>(tau);
    }
    max_danger = std::max(max_danger, danger);
    const double w = weight_power(danger, p.danger_weight_exponent);
    sum_w += w;
    sum_w_tau += w * tau;

    // Goal unit, layer 1: only points that can bar the straight way are evaluated (the box
    // derived from the rule base at load, see barrier_box_of).
    const geometry::SegmentCoordinates s = way.coordinates(o.position_m);
    const double offset_m = std::abs(s.lateral_m) - radius_m;
    if (offset_m > barrier_.lo[0] && offset_m < barrier_.hi[0] && s.along > barrier_.lo[1] &&
        s.along < barrier_.hi[1]) {
      evaluate(goal1_, offset_m, s.along, out1, ws_goal1);
      if (std::isfinite(out1[0])) goal_danger = std::max(goal_danger, out1[0]);
    }
  }

  std::array<double, 2> out2{};
  if (fired) {
    evaluate(goal2_, goal_danger, perception.goal_angle_rad, out2, ws_goal2);
    fired = std::isfinite(out2[goal2_.out[0]]) && std::isfinite(out2[goal2_.out[1]]);
  }
  if (!fired) {
    r.fired = false;
    return r;
  }

  const double tau_goal = out2[goal2_.out[0]];
  const double attention = std::clamp(out2[goal2_.out[1]], 0.0, 1.0);
  const double tau_avoid = sum_w > 0.0 ? sum_w_tau / sum_w : 0.0;
  const double weight = attention + max_danger;
  r.request.steering =
      weight > 1e-9 ? (attention * tau_goal + max_danger * tau_avoid) / weight : tau_goal;
  r.request.speed_fraction = 1.0 - p.danger_speed_gain * max_danger;
  r.mode = max_danger > attention ? PlannerMode::kAvoiding : PlannerMode::kGoalSeeking;
  diag.max_danger = max_danger;
  diag.goal_danger = goal_danger;
  diag.goal_attention = attention;
  return r;
}

}  // namespace fuzzynav::core
