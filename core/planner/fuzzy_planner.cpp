#include "core/planner/fuzzy_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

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

struct FuzzyPlanner::Slot {
  std::atomic_flag busy;
  fuzzy::Workspace l1;
  fuzzy::Workspace l2;
  fuzzy::Workspace g1;
  fuzzy::Workspace g2;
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
  return rb;
}

FuzzyPlanner::FuzzyPlanner(const PlannerConfig& config)
    : LocalPlanner(config),
      level1_(load(config.fuzzy.level1_rules, "distance", "angle", "danger", nullptr)),
      level2_(load(config.fuzzy.level2_rules, "danger", "angle", "steering", nullptr)),
      goal1_(load(config.fuzzy.goal_level1_rules, "offset", "position", "goal_danger", nullptr)),
      goal2_(load(config.fuzzy.goal_level2_rules, "goal_danger", "goal_angle", "goal_steering",
                  "attention")),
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
  const geometry::Vec2 origin{0.0, 0.0};
  double sum_w = 0.0;
  double sum_w_tau = 0.0;
  double max_danger = 0.0;
  double goal_danger = goal_danger_floor_;
  bool fired = true;
  std::array<double, 1> out1{};
  for (const ObstaclePoint& o : perception.obstacles()) {
    evaluate(level1_, o.clearance_m, o.angle_rad, out1, slot->l1);
    const double danger = out1[0];
    evaluate(level2_, danger, o.angle_rad, out1, slot->l2);
    const double tau = out1[0];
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
