// The fast path (CompiledEngine::fast_): rule degrees grouped per output term at compile
// time, one max-fold per term, the fired terms straight into the fused Centroid pass.
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/fuzzy/compiled_engine.hpp"
#include "core/fuzzy/simd_kernels.hpp"

namespace fuzzynav::core::fuzzy {

// Per fast target the largest of its rules' degrees (weight x Minimum over kArity loads), or
// 0 when none fires: fl::Op::isGt(degree, 0) is degree >= macheps, and the largest degree
// passes that test exactly when some rule's does, so it is tested once per term. `v > d`
// skips NaN (a rule with a NaN degree does not fire). Returns the largest degree, so the
// caller can see an infinite one.
template <std::uint32_t kArity, bool kWeighted>
double CompiledEngine::fast_degrees(const Workspace& ws, double* degree) const noexcept {
  const double* m = ws.term_memberships_.data();
  const std::uint32_t* load = fast_loads_.data();
  const double* weight = fast_weight_.data();
  const FastTarget* targets = fast_targets_.data();
  const std::size_t count = fast_targets_.size();
  const double eps = eps_;
  double largest = 0.0;
  for (std::size_t t = 0; t < count; ++t) {
    double d = 0.0;
    const std::uint32_t end = targets[t].rule_end;
    for (std::uint32_t r = targets[t].rule_begin; r < end; ++r) {
      const std::uint32_t* l = load + static_cast<std::size_t>(r) * kArity;
      double v = m[l[0]];
      for (std::uint32_t k = 1; k < kArity; ++k) v = m[l[k]] < v ? m[l[k]] : v;
      if constexpr (kWeighted) v = weight[r] * v;
      d = v > d ? v : d;
    }
    d = simd::keep_if_at_least(d, eps);  // the firing test, without a branch
    degree[t] = d;
    largest = d > largest ? d : largest;
  }
  return largest;
}

bool CompiledEngine::process_fast(std::span<double> outputs, Workspace& ws) const noexcept {
  double* degree = ws.fast_degree_.data();
  double largest;
  if (fast_weighted_) {
    largest = fast_arity_ == 1   ? fast_degrees<1, true>(ws, degree)
              : fast_arity_ == 2 ? fast_degrees<2, true>(ws, degree)
                                 : fast_degrees<3, true>(ws, degree);
  } else {
    largest = fast_arity_ == 1   ? fast_degrees<1, false>(ws, degree)
              : fast_arity_ == 2 ? fast_degrees<2, false>(ws, degree)
                                 : fast_degrees<3, false>(ws, degree);
  }
  // T(m, inf) is no longer in [0, 1]; the general path handles it as fuzzylite does.
  if (!(largest <= std::numeric_limits<double>::max())) return false;
  const double** row = ws.row_pointers_.data();
  double* row_degree = ws.row_degrees_.data();
  const FastTarget* targets = fast_targets_.data();
  const double* grid = grid_.data();
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    const FastOutput& fo = fast_outputs_[o];
    // The fired terms, compacted without data-dependent branches, and their joint support.
    std::uint32_t lo = fo.resolution;
    std::uint32_t hi = 0;
    int count = 0;
    const std::uint32_t end = fo.target_end;
    for (std::uint32_t t = fo.target_begin; t < end; ++t) {
      const double d = degree[t];
      const bool fired = d > 0.0;
      const std::uint32_t term_lo = fired ? targets[t].lo : lo;
      const std::uint32_t term_hi = fired ? targets[t].hi : hi;
      row[count] = grid + targets[t].row;
      row_degree[count] = d;
      count += fired ? 1 : 0;
      lo = term_lo < lo ? term_lo : lo;
      hi = term_hi > hi ? term_hi : hi;
    }
    double result = kNaN;  // fuzzylite: 0 / 0 when no sample has membership
    if (count > 0 && lo < hi) {
      const double* xs = grid_x_.data() + fo.x_begin;
      result = simd::kernels().max_centroid(fo.implication, row, row_degree, count, xs, lo, hi,
                                            eps_, fo.non_negative);
    }
    store_output(o, count > 0, result, ws);
    outputs[o] = ws.output_values_[o];
  }
  return true;
}

}  // namespace fuzzynav::core::fuzzy
