// CompiledEngine::process(): inputs (range locks, memberships), then the fast path
// (fast_path.cpp) or the rule blocks (rule_evaluation.cpp), then each output's defuzzifier
// (integral ones in integral_defuzzifiers.cpp; the weighted ones here) and its bookkeeping.
// Compilation from fl::Engine is in compiler.cpp.
#include "core/fuzzy/compiled_engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/fuzzy/simd_kernels.hpp"

namespace fuzzynav::core::fuzzy {

void Workspace::reset() noexcept {
  std::fill(output_values_.begin(), output_values_.end(), kNaN);
  std::fill(previous_values_.begin(), previous_values_.end(), kNaN);
  std::fill(activated_count_.begin(), activated_count_.end(), 0U);
}

std::size_t CompiledEngine::input_index(std::string_view name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    if (inputs_[i].name == name) return i;
  }
  throw std::out_of_range("engine <" + name_ + "> has no input variable <" + std::string(name) +
                          ">");
}

std::size_t CompiledEngine::output_index(std::string_view name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    if (outputs_[i].name == name) return i;
  }
  throw std::out_of_range("engine <" + name_ + "> has no output variable <" + std::string(name) +
                          ">");
}

Workspace CompiledEngine::make_workspace() const {
  Workspace ws;
  ws.input_values_.assign(inputs_.size(), kNaN);
  ws.term_memberships_.assign(terms_.size() + 1, kNaN);  // + the padding lanes' slot
  ws.output_values_.assign(outputs_.size(), kNaN);
  ws.previous_values_.assign(outputs_.size(), kNaN);
  std::size_t activated = 0;
  for (const auto& out : outputs_) activated += out.activated_capacity;
  ws.activated_.assign(activated, ActivatedTerm{});
  ws.activated_count_.assign(outputs_.size(), 0U);
  ws.stack_.assign(std::max<std::size_t>(1, max_stack_), 0.0);
  ws.samples_.assign(max_resolution_, 0.0);
  ws.samples_right_.assign(max_resolution_, 0.0);
  ws.samples_scratch_.assign(max_resolution_, 0.0);
  ws.firing_.assign(rules_.size() + 1, 0U);
  ws.rule_degrees_.assign(rules_.size(), 0.0);
  ws.term_degree_.assign(terms_.size(), kNaN);
  ws.touched_.assign(terms_.size(), 0U);
  // Grouped terms (at most one per term) or fired terms in order (at most all activations).
  const std::size_t rows = std::max(terms_.size(), activated);
  ws.row_pointers_.assign(rows, nullptr);
  ws.row_degrees_.assign(rows, 0.0);
  ws.fast_degree_.assign(fast_targets_.size(), 0.0);
  return ws;
}

TermContext CompiledEngine::term_context(const Workspace& ws) const noexcept {
  return TermContext{points_, coefficients_, ws.input_values_, eps_};
}

void CompiledEngine::process(std::span<const double> inputs, std::span<double> outputs,
                             Workspace& ws) const noexcept {
  if (inputs.size() != inputs_.size() || outputs.size() != outputs_.size() ||
      ws.input_values_.size() != inputs_.size() || ws.output_values_.size() != outputs_.size() ||
      ws.term_memberships_.size() != terms_.size() + 1 ||
      ws.fast_degree_.size() != fast_targets_.size()) {
    std::fill(outputs.begin(), outputs.end(), kNaN);
    return;
  }
  bool nan_input = false;
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const auto& in = inputs_[i];
    const double x = in.lock_range ? fl_bound(inputs[i], in.minimum, in.maximum) : inputs[i];
    ws.input_values_[i] = x;
    nan_input = nan_input || std::isnan(x);
  }
  const TermContext ctx = term_context(ws);
  bool any_nan = false;
  if (!nan_input) {
    // Triangles and trapezoids in SIMD, the other terms one by one.
    if (!shape_input_.empty()) {
      any_nan = simd::kernels().shape_memberships(
          shape_params_.data(), shape_input_.data(), shape_term_.data(), shape_input_.size() / 4,
          ws.input_values_.data(), ws.term_memberships_.data(), eps_);
    }
    for (const auto& used : input_terms_other_) {
      const Term& term = terms_[used.term];
      const double x = ws.input_values_[used.input];
      const double m =
          term.kind == TermKind::kRamp ? ramp_membership(term, x, eps_) : membership(term, x, ctx);
      ws.term_memberships_[used.term] = m;
      any_nan = any_nan || std::isnan(m);
    }
  } else {
    for (const auto& used : input_terms_used_) {
      const Term& term = terms_[used.term];
      const double x = ws.input_values_[used.input];
      double m;
      if (term.kind == TermKind::kTriangle && !std::isnan(x)) {
        m = triangle_membership(term, x, eps_);
      } else if (term.kind == TermKind::kTrapezoid && !std::isnan(x)) {
        m = trapezoid_membership(term, x, eps_);
      } else {
        m = membership(term, x, ctx);
      }
      ws.term_memberships_[used.term] = m;
      any_nan = any_nan || std::isnan(m);
    }
  }
  ws.nan_memberships_ = any_nan;
  if (fast_ && !any_nan && process_fast(outputs, ws)) return;
  std::fill(ws.activated_count_.begin(), ws.activated_count_.end(), 0U);

  for (const auto& block : blocks_) {
    if (block.enabled) run_block(block, ws);
  }
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    defuzzify(o, ws);
    outputs[o] = ws.output_values_[o];
  }
}

void CompiledEngine::defuzzify(std::size_t o, Workspace& ws) const noexcept {
  const Output& out = outputs_[o];
  if (!out.enabled) return;
  const std::span<const ActivatedTerm> fired(ws.activated_.data() + out.activated_begin,
                                             ws.activated_count_[o]);
  double result = kNaN;
  if (!fired.empty()) {
    result = is_integral(out.defuzzifier) ? integral(out, fired, ws) : weighted(out, fired, ws);
  }
  store_output(o, !fired.empty(), result, ws);
}

double CompiledEngine::weighted(const Output& out, std::span<const ActivatedTerm> fired,
                                const Workspace& ws) const noexcept {
  const TermContext ctx = term_context(ws);
  double sum = 0.0;
  double weights = 0.0;
  for (const ActivatedTerm& a : fired) {
    const double w = a.degree;
    const Term& term = terms_[a.term];
    const double z = out.weighted_type == WeightedType::kTakagiSugeno
                         ? membership(term, w, ctx)
                         : tsukamoto(term, w, out.minimum, out.maximum, ctx);
    sum += w * z;
    weights += w;
  }
  return out.defuzzifier == DefuzzifierKind::kWeightedAverage ? sum / weights : sum;
}

}  // namespace fuzzynav::core::fuzzy
