// Rule blocks: antecedent degrees (folded chains or the postfix interpreter), rule weights,
// fuzzylite's firing test and the fired conclusions with their hedges, in rule order.
#include <cstddef>
#include <cstdint>

#include "core/fuzzy/compiled_engine.hpp"

namespace fuzzynav::core::fuzzy {

double CompiledEngine::rule_activation(const Rule& rule, const RuleBlock& block,
                                       Workspace& ws) const noexcept {
  const double* m = ws.term_memberships_.data();
  const std::uint32_t* load = loads_.data() + rule.load_begin;
  const std::uint32_t n = rule.load_count;
  double v;
  if (rule.shape == Shape::kConjunction) {
    v = m[load[0]];
    if (block.conjunction == TNorm::kMinimum && !ws.nan_memberships_) {
      // Without NaN, fl::Op::min is exactly this selection (and compiles to minsd).
      for (std::uint32_t k = 1; k < n; ++k) v = m[load[k]] < v ? m[load[k]] : v;
    } else if (block.conjunction == TNorm::kMinimum) {
      for (std::uint32_t k = 1; k < n; ++k) v = fl_min(v, m[load[k]]);
    } else {
      for (std::uint32_t k = 1; k < n; ++k) v = apply(block.conjunction, v, m[load[k]], eps_);
    }
  } else if (rule.shape == Shape::kDisjunction) {
    v = m[load[0]];
    if (block.disjunction == SNorm::kMaximum) {
      for (std::uint32_t k = 1; k < n; ++k) v = fl_max(v, m[load[k]]);
    } else {
      for (std::uint32_t k = 1; k < n; ++k) v = apply(block.disjunction, v, m[load[k]], eps_);
    }
  } else {
    v = antecedent(rule, block, ws);
  }
  return rule.weight * v;
}

void CompiledEngine::run_block(const RuleBlock& block, Workspace& ws) const noexcept {
  // fl::Op::isGt(degree, 0.0) reduces to degree >= macheps. fuzzylite computes the degree of
  // a disabled rule too, but never fires it.
  if (block.reads_outputs) {
    // A later antecedent may read what an earlier rule fired: strictly rule by rule.
    for (std::uint32_t r = block.rule_begin; r < block.rule_end; ++r) {
      const Rule& rule = rules_[r];
      if (!rule.enabled) continue;
      const double degree = rule_activation(rule, block, ws);
      if (degree >= eps_) fire(rule, block, degree, ws);
    }
    return;
  }
  // Otherwise all degrees first, collecting the firing rules without a branch (which rules
  // fire is what a branch predictor cannot learn), then fire them in rule order.
  std::uint32_t* firing = ws.firing_.data();
  double* degrees = ws.rule_degrees_.data();
  std::uint32_t count = 0;
  if (block.min_pairs && !ws.nan_memberships_ && block.rule_begin < block.rule_end) {
    // The common case: every rule "a is x and b is y" under Minimum, no NaN membership.
    // Flat weight and enabled arrays, bounds and eps in locals: the stores below may alias
    // any double or uint32 the compiler would otherwise reload every iteration.
    const double* m = ws.term_memberships_.data();
    const std::uint32_t* load = loads_.data() + rules_[block.rule_begin].load_begin;
    const double* weight = rule_weight_.data();
    const std::uint8_t* enabled = rule_enabled_.data();
    const double eps = eps_;
    const std::uint32_t end = block.rule_end;
    for (std::uint32_t r = block.rule_begin; r < end; ++r, load += 2) {
      const double a = m[load[0]];
      const double b = m[load[1]];
      const double degree = weight[r] * (a < b ? a : b);
      degrees[r] = degree;
      firing[count] = r;
      count += static_cast<std::uint32_t>(enabled[r] & (degree >= eps));
    }
  } else {
    for (std::uint32_t r = block.rule_begin; r < block.rule_end; ++r) {
      const Rule& rule = rules_[r];
      const double degree = rule_activation(rule, block, ws);
      degrees[r] = degree;
      firing[count] = r;
      count += static_cast<std::uint32_t>(rule.enabled & (degree >= eps_));
    }
  }
  for (std::uint32_t k = 0; k < count; ++k) {
    fire(rules_[firing[k]], block, degrees[firing[k]], ws);
  }
}

double CompiledEngine::apply_hedges(std::uint32_t begin, std::uint32_t count,
                                    double x) const noexcept {
  // fuzzylite applies a proposition's hedges from the innermost (last written) outwards.
  for (std::uint32_t h = begin + count; h > begin; --h) x = apply(hedges_[h - 1], x, eps_);
  return x;
}

double CompiledEngine::proposition_degree(const Proposition& p,
                                          const Workspace& ws) const noexcept {
  const bool enabled = p.is_output ? outputs_[p.variable].enabled : inputs_[p.variable].enabled;
  if (!enabled) return 0.0;
  if (p.ends_with_any) return apply_hedges(p.hedge_begin, p.hedge_count - 1, 1.0);
  double result;
  if (p.is_output) {
    // fl::Aggregated::activationDegree over what has fired so far in this call.
    const auto& out = outputs_[p.variable];
    const ActivatedTerm* fired = ws.activated_.data() + out.activated_begin;
    const std::uint32_t n = ws.activated_count_[p.variable];
    result = 0.0;
    for (std::uint32_t k = 0; k < n; ++k) {
      if (fired[k].term != p.term) continue;
      result = out.has_aggregation ? apply(out.aggregation, result, fired[k].degree, eps_)
                                   : result + fired[k].degree;
    }
  } else {
    result = ws.term_memberships_[p.term];
  }
  return apply_hedges(p.hedge_begin, p.hedge_count, result);
}

double CompiledEngine::antecedent(const Rule& rule, const RuleBlock& block,
                                  Workspace& ws) const noexcept {
  double* stack = ws.stack_.data();
  std::size_t top = 0;
  for (std::uint32_t k = rule.code_begin; k < rule.code_begin + rule.code_count; ++k) {
    const Instruction& ins = code_[k];
    switch (ins.op) {
      case OpCode::kProposition:
        stack[top++] = proposition_degree(propositions_[ins.proposition], ws);
        break;
      case OpCode::kAnd: {
        const double right = stack[--top];
        stack[top - 1] = apply(block.conjunction, stack[top - 1], right, eps_);
        break;
      }
      case OpCode::kOr: {
        const double right = stack[--top];
        stack[top - 1] = apply(block.disjunction, stack[top - 1], right, eps_);
        break;
      }
    }
  }
  return stack[0];
}

void CompiledEngine::fire(const Rule& rule, const RuleBlock& block, double degree,
                          Workspace& ws) const noexcept {
  // fl::Consequent::modify: hedges of one conclusion carry over to the next ones.
  for (std::uint32_t c = rule.conclusion_begin; c < rule.conclusion_begin + rule.conclusion_count;
       ++c) {
    const Conclusion& conclusion = conclusions_[c];
    const Output& out = outputs_[conclusion.output];
    if (!out.enabled) continue;
    degree = apply_hedges(conclusion.hedge_begin, conclusion.hedge_count, degree);
    std::uint32_t& n = ws.activated_count_[conclusion.output];
    ws.activated_[out.activated_begin + n] =
        ActivatedTerm{conclusion.term, degree, block.implication, block.has_implication};
    ++n;
  }
}

}  // namespace fuzzynav::core::fuzzy
