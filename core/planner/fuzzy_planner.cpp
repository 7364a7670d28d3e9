#include "core/planner/fuzzy_planner.hpp"

#include <fl/Headers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/fuzzy/importer.hpp"
#include "core/geometry/angle.hpp"

namespace fuzzynav::core {

namespace {

constexpr std::size_t kSlotCount = 16;

// Points outside these bounds cannot bar the way (goal layer 1 gives its floor value there),
// so they are not evaluated.
constexpr double kBarrierPositionMin = -0.05;
constexpr double kBarrierPositionMax = 1.1;
constexpr double kBarrierOffsetMax_m = 0.4;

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

// The recent results of one single-output rule base, keyed by what decides its output: per
// input the flat region, or the exact value outside any. A pure function of its inputs, so
// entries stay valid across steps and callers.
class ResultMemo {
 public:
  static constexpr std::size_t kEntries = 8;

  const double* find(const int (&region)[2], const double (&x)[2]) const noexcept {
    for (std::size_t i = 0; i < used_; ++i) {
      const Entry& e = entries_[i];
      if (matches(e, region, x, 0) && matches(e, region, x, 1)) return &e.out;
    }
    return nullptr;
  }
  void add(const int (&region)[2], const double (&x)[2], double out) noexcept {
    Entry& e = entries_[next_];
    e = Entry{{region[0], region[1]}, {x[0], x[1]}, out};
    next_ = (next_ + 1) % kEntries;
    used_ = std::max(used_, next_ == 0 ? kEntries : next_);
  }

 private:
  struct Entry {
    int region[2];
    double x[2];
    double out;
  };
  static bool matches(const Entry& e, const int (&region)[2], const double (&x)[2],
                      int i) noexcept {
    return e.region[i] == region[i] && (region[i] >= 0 || e.x[i] == x[i]);
  }
  std::array<Entry, kEntries> entries_{};
  std::size_t next_ = 0;
  std::size_t used_ = 0;
};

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

}  // namespace

struct FuzzyPlanner::Slot {
  std::atomic_flag busy;
  fuzzy::Workspace l1;
  fuzzy::Workspace l2;
  fuzzy::Workspace g1;
  fuzzy::Workspace g2;
  ResultMemo m1;
  ResultMemo m2;
};

FuzzyPlanner::RuleBase FuzzyPlanner::load(const std::string& path, const char* in0, const char* in1,
                                          const char* out0, const char* out1) {
  RuleBase rb{fuzzy::CompiledEngine::load_file(path)};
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
  const fuzzy::ImportedEngine imported = fuzzy::import_file(path);
  rb.pure = true;
  for (std::size_t o = 0; o < imported.engine->numberOfOutputVariables(); ++o) {
    rb.pure = rb.pure && !imported.engine->getOutputVariable(o)->isLockPreviousValue();
  }
  for (int i = 0; i < 2; ++i) {
    rb.flat[i] = flat_regions_of(*imported.engine->getInputVariable(inputs[i]));
  }
  return rb;
}

FuzzyPlanner::FuzzyPlanner(const PlannerConfig& config, Options options)
    : LocalPlanner(config),
      level1_(load(config.fuzzy.level1_rules, "distance", "angle", "danger", nullptr)),
      level2_(load(config.fuzzy.level2_rules, "danger", "angle", "steering", nullptr)),
      goal1_(load(config.fuzzy.goal_level1_rules, "offset", "position", "goal_danger", nullptr)),
      goal2_(load(config.fuzzy.goal_level2_rules, "goal_danger", "goal_angle", "goal_steering",
                  "attention")),
      options_(options),
      slots_(std::make_unique<Slot[]>(kSlotCount)) {
  for (std::size_t i = 0; i < kSlotCount; ++i) {
    slots_[i].l1 = level1_.engine.make_workspace();
    slots_[i].l2 = level2_.engine.make_workspace();
    slots_[i].g1 = goal1_.engine.make_workspace();
    slots_[i].g2 = goal2_.engine.make_workspace();
  }
  // The floor of the goal's dangerousness: a point far off the way, half-way to the goal.
  std::array<double, 2> in{};
  in[goal1_.in[0]] = goal1_.in_max[0];
  in[goal1_.in[1]] = 0.5;
  std::array<double, 1> out{};
  goal1_.engine.process(in, out, slots_[0].g1);
  if (!std::isfinite(out[0])) {
    throw fuzzy::LoadError(config.fuzzy.goal_level1_rules, 0,
                           "no rule fires for a point off the way to the goal");
  }
  goal_danger_floor_ = out[0];
}

FuzzyPlanner::~FuzzyPlanner() = default;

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

// A single-output rule base through its memo (when allowed and the rule base is pure).
template <typename RuleBaseT>
double evaluate_once(const RuleBaseT& rb, double x0, double x1, bool reuse, ResultMemo& memo,
                     fuzzy::Workspace& ws) noexcept {
  std::array<double, 1> out{};
  if (!reuse || !rb.pure) {
    evaluate(rb, x0, x1, out, ws);
    return out[0];
  }
  const double x[2] = {std::clamp(x0, rb.in_min[0], rb.in_max[0]),
                       std::clamp(x1, rb.in_min[1], rb.in_max[1])};
  const int region[2] = {rb.flat[0].find(x[0]), rb.flat[1].find(x[1])};
  if (const double* hit = memo.find(region, x)) return *hit;
  evaluate(rb, x[0], x[1], out, ws);
  memo.add(region, x, out[0]);
  return out[0];
}

}  // namespace

PlanResult FuzzyPlanner::plan(const Perception& perception, const PlannerInput& input,
                              PlannerState& /*state*/, Diagnostics& diag) const noexcept {
  PlanResult r;
  Slot* slot = nullptr;
  for (std::size_t i = 0; i < kSlotCount && slot == nullptr; ++i) {
    if (!slots_[i].busy.test_and_set(std::memory_order_acquire)) slot = &slots_[i];
  }
  if (slot == nullptr) {  // more concurrent callers than slots: refuse rather than wait
    r.fired = false;
    return r;
  }

  const FuzzyParams& p = config().fuzzy;
  const double radius_m = input.limits.radius_m;
  const bool reuse = options_.reuse_results;
  const geometry::Vec2 origin{0.0, 0.0};
  double sum_w = 0.0;
  double sum_w_tau = 0.0;
  double max_danger = 0.0;
  double goal_danger = goal_danger_floor_;
  bool fired = true;
  std::array<double, 1> out1{};
  for (const ObstaclePoint& o : perception.obstacles()) {
    const double danger =
        evaluate_once(level1_, o.clearance_m, o.angle_rad, reuse, slot->m1, slot->l1);
    const double tau = evaluate_once(level2_, danger, o.angle_rad, reuse, slot->m2, slot->l2);
    if (!std::isfinite(danger) || !std::isfinite(tau)) {
      fired = false;
      break;
    }
    diag.point_danger[o.reading] = static_cast<float>(danger);
    max_danger = std::max(max_danger, danger);
    const double w = weight_power(danger, p.danger_weight_exponent);
    sum_w += w;
    sum_w_tau += w * tau;

    // Goal unit, layer 1: only points that can bar the straight way are evaluated.
    const geometry::SegmentCoordinates s =
        geometry::segment_coordinates(origin, perception.goal_m, o.position_m);
    const double offset_m = std::abs(s.lateral_m) - radius_m;
    if (s.along > kBarrierPositionMin && s.along < kBarrierPositionMax &&
        offset_m < kBarrierOffsetMax_m) {
      evaluate(goal1_, offset_m, s.along, out1, slot->g1);
      if (std::isfinite(out1[0])) goal_danger = std::max(goal_danger, out1[0]);
    }
  }

  std::array<double, 2> out2{};
  if (fired) {
    evaluate(goal2_, goal_danger, perception.goal_angle_rad, out2, slot->g2);
    fired = std::isfinite(out2[goal2_.out[0]]) && std::isfinite(out2[goal2_.out[1]]);
  }
  slot->busy.clear(std::memory_order_release);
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
