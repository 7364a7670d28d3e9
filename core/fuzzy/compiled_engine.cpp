#include "core/fuzzy/compiled_engine.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fuzzynav::core::fuzzy {

namespace {
std::string compose_what(const std::string& file, std::size_t line, const std::string& message) {
  if (file.empty()) return message;
  if (line == 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ": " + message;
}
}  // namespace

LoadError::LoadError(std::string file, std::size_t line, std::string message, std::string token,
                     std::string context)
    : std::runtime_error(compose_what(file, line, message)),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)),
      token_(std::move(token)),
      context_(std::move(context)) {}

namespace {

struct CentroidSums {
  double xc[4];
  double ar[4];
};

// The SIMD kernels, compiled twice from one source: for SSE2 (every x86-64) and for AVX2
// (chosen at run time). Both lay out the partial sums alike, so both give the same values.
namespace sse2 {
using V = __m128d;
constexpr int kWidth = 2;
inline V vzero() {
  return _mm_setzero_pd();
}
inline V vset1(double x) {
  return _mm_set1_pd(x);
}
inline V vload(const double* p) {
  return _mm_loadu_pd(p);
}
inline void vstore(double* p, V v) {
  _mm_store_pd(p, v);
}
inline void vstoreu(double* p, V v) {
  _mm_storeu_pd(p, v);
}
inline V vmin(V a, V b) {
  return _mm_min_pd(a, b);
}
inline V vmax(V a, V b) {
  return _mm_max_pd(a, b);
}
inline V vmul(V a, V b) {
  return _mm_mul_pd(a, b);
}
inline V vadd(V a, V b) {
  return _mm_add_pd(a, b);
}
inline V vsub(V a, V b) {
  return _mm_sub_pd(a, b);
}
inline V vdiv(V a, V b) {
  return _mm_div_pd(a, b);
}
inline V vor(V a, V b) {
  return _mm_or_pd(a, b);
}
inline V veq(V a, V b) {
  return _mm_cmpeq_pd(a, b);
}
inline V vlt(V a, V b) {
  return _mm_cmplt_pd(a, b);
}
inline V vabs(V a) {
  return _mm_andnot_pd(_mm_set1_pd(-0.0), a);
}
// mask ? a : b, per lane (mask lanes all ones or all zeros).
inline V vselect(V mask, V a, V b) {
  return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
}
inline V vand(V a, V b) {
  return _mm_and_pd(a, b);
}
// ~a & b
inline V vandnot(V a, V b) {
  return _mm_andnot_pd(a, b);
}
inline V vunord(V a, V b) {
  return _mm_cmpunord_pd(a, b);
}
inline bool vany(V mask) {
  return _mm_movemask_pd(mask) != 0;
}
inline V vgather(const double* base, const std::uint32_t* index) {
  return _mm_set_pd(base[index[1]], base[index[0]]);
}
#include "core/fuzzy/centroid_kernel.inc"
#include "core/fuzzy/membership_kernel.inc"
}  // namespace sse2

// GCC's target pragma; clang ignores it and needs its attribute pragma instead.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
namespace avx2 {
using V = __m256d;
constexpr int kWidth = 4;
inline V vzero() {
  return _mm256_setzero_pd();
}
inline V vset1(double x) {
  return _mm256_set1_pd(x);
}
inline V vload(const double* p) {
  return _mm256_loadu_pd(p);
}
inline void vstore(double* p, V v) {
  _mm256_store_pd(p, v);
}
inline void vstoreu(double* p, V v) {
  _mm256_storeu_pd(p, v);
}
inline V vmin(V a, V b) {
  return _mm256_min_pd(a, b);
}
inline V vmax(V a, V b) {
  return _mm256_max_pd(a, b);
}
inline V vmul(V a, V b) {
  return _mm256_mul_pd(a, b);
}
inline V vadd(V a, V b) {
  return _mm256_add_pd(a, b);
}
inline V vsub(V a, V b) {
  return _mm256_sub_pd(a, b);
}
inline V vdiv(V a, V b) {
  return _mm256_div_pd(a, b);
}
inline V vor(V a, V b) {
  return _mm256_or_pd(a, b);
}
inline V veq(V a, V b) {
  return _mm256_cmp_pd(a, b, _CMP_EQ_OQ);
}
inline V vlt(V a, V b) {
  return _mm256_cmp_pd(a, b, _CMP_LT_OQ);
}
inline V vabs(V a) {
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a);
}
inline V vselect(V mask, V a, V b) {
  return _mm256_blendv_pd(b, a, mask);
}
inline V vand(V a, V b) {
  return _mm256_and_pd(a, b);
}
inline V vandnot(V a, V b) {
  return _mm256_andnot_pd(a, b);
}
inline V vunord(V a, V b) {
  return _mm256_cmp_pd(a, b, _CMP_UNORD_Q);
}
inline bool vany(V mask) {
  return _mm256_movemask_pd(mask) != 0;
}
inline V vgather(const double* base, const std::uint32_t* index) {
  return _mm256_set_pd(base[index[3]], base[index[2]], base[index[1]], base[index[0]]);
}
#include "core/fuzzy/centroid_kernel.inc"
#include "core/fuzzy/membership_kernel.inc"
}  // namespace avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

const bool kHasAvx2 = __builtin_cpu_supports("avx2");

bool shape_memberships(const double* params, const std::uint32_t* input, const std::uint32_t* term,
                       std::size_t groups, const double* x_of, double* m, double eps) noexcept {
  return kHasAvx2 ? avx2::shape_memberships(params, input, term, groups, x_of, m, eps)
                  : sse2::shape_memberships(params, input, term, groups, x_of, m, eps);
}

template <TNorm T, SNorm S, int K = 0>
CentroidSums fused_centroid_kernel(const double* const* row, const double* degree, int count,
                                   const double* xs, std::uint32_t lo, std::uint32_t hi,
                                   double eps) noexcept {
  return kHasAvx2 ? avx2::fused_centroid_kernel<T, S, K>(row, degree, count, xs, lo, hi, eps)
                  : sse2::fused_centroid_kernel<T, S, K>(row, degree, count, xs, lo, hi, eps);
}

// Max-Min or Max-Product over `count` grouped terms, the count fixed at compile time for the
// common small ones when every row sample and degree is non-negative (see fold_vec).
template <TNorm T>
CentroidSums max_centroid(const double* const* row, const double* degree, int count,
                          const double* xs, std::uint32_t lo, std::uint32_t hi, double eps,
                          bool non_negative) noexcept {
  constexpr SNorm kMax = SNorm::kMaximum;
  if (!non_negative) return fused_centroid_kernel<T, kMax>(row, degree, count, xs, lo, hi, eps);
  switch (count) {
    case 1:
      return fused_centroid_kernel<T, kMax, 1>(row, degree, count, xs, lo, hi, eps);
    case 2:
      return fused_centroid_kernel<T, kMax, 2>(row, degree, count, xs, lo, hi, eps);
    case 3:
      return fused_centroid_kernel<T, kMax, 3>(row, degree, count, xs, lo, hi, eps);
    case 4:
      return fused_centroid_kernel<T, kMax, 4>(row, degree, count, xs, lo, hi, eps);
    default:
      return fused_centroid_kernel<T, kMax>(row, degree, count, xs, lo, hi, eps);
  }
}

template <TNorm T>
bool fused_centroid_for(SNorm s, const double* const* row, const double* degree, int count,
                        const double* xs, std::uint32_t lo, std::uint32_t hi, double eps,
                        CentroidSums& sums) noexcept {
  switch (s) {
    case SNorm::kMaximum:
      sums = fused_centroid_kernel<T, SNorm::kMaximum>(row, degree, count, xs, lo, hi, eps);
      return true;
    case SNorm::kAlgebraicSum:
      sums = fused_centroid_kernel<T, SNorm::kAlgebraicSum>(row, degree, count, xs, lo, hi, eps);
      return true;
    case SNorm::kBoundedSum:
      sums = fused_centroid_kernel<T, SNorm::kBoundedSum>(row, degree, count, xs, lo, hi, eps);
      return true;
    case SNorm::kEinsteinSum:
      sums = fused_centroid_kernel<T, SNorm::kEinsteinSum>(row, degree, count, xs, lo, hi, eps);
      return true;
    case SNorm::kHamacherSum:
      sums = fused_centroid_kernel<T, SNorm::kHamacherSum>(row, degree, count, xs, lo, hi, eps);
      return true;
    case SNorm::kNormalizedSum:
      sums = fused_centroid_kernel<T, SNorm::kNormalizedSum>(row, degree, count, xs, lo, hi, eps);
      return true;
    case SNorm::kUnboundedSum:
      sums = fused_centroid_kernel<T, SNorm::kUnboundedSum>(row, degree, count, xs, lo, hi, eps);
      return true;
    case SNorm::kDrasticSum:
    case SNorm::kNilpotentMaximum:
      return false;
  }
  return false;
}

// The fused pass for (t, s) when there is one; false for the tolerance-branching Drastic and
// Nilpotent norms, which keep the two-pass path.
bool fused_centroid(TNorm t, SNorm s, const double* const* row, const double* degree, int count,
                    const double* xs, std::uint32_t lo, std::uint32_t hi, double eps,
                    CentroidSums& sums) noexcept {
  switch (t) {
    case TNorm::kMinimum:
      return fused_centroid_for<TNorm::kMinimum>(s, row, degree, count, xs, lo, hi, eps, sums);
    case TNorm::kAlgebraicProduct:
      return fused_centroid_for<TNorm::kAlgebraicProduct>(s, row, degree, count, xs, lo, hi, eps,
                                                          sums);
    case TNorm::kBoundedDifference:
      return fused_centroid_for<TNorm::kBoundedDifference>(s, row, degree, count, xs, lo, hi, eps,
                                                           sums);
    case TNorm::kEinsteinProduct:
      return fused_centroid_for<TNorm::kEinsteinProduct>(s, row, degree, count, xs, lo, hi, eps,
                                                         sums);
    case TNorm::kHamacherProduct:
      return fused_centroid_for<TNorm::kHamacherProduct>(s, row, degree, count, xs, lo, hi, eps,
                                                         sums);
    case TNorm::kDrasticProduct:
    case TNorm::kNilpotentMinimum:
      return false;
  }
  return false;
}

double centroid_of(const CentroidSums& sums) noexcept {
  const double* xc = sums.xc;
  const double* ar = sums.ar;
  return ((xc[0] + xc[1]) + (xc[2] + xc[3])) / ((ar[0] + ar[1]) + (ar[2] + ar[3]));
}

// v[i] = T(row[i], d) and y[i] = S(y[i], v[i]) over [lo, hi), one loop per norm so each
// vectorises; built for AVX2 too (element-wise IEEE arithmetic, no contraction: the values
// are the same on either path).
template <TNorm N>
void t_pass(const double* row, double d, double* v, std::uint32_t lo, std::uint32_t hi,
            double eps) noexcept {
  for (std::uint32_t i = lo; i < hi; ++i) v[i] = apply(N, row[i], d, eps);
}
template <SNorm N>
void s_pass(double* y, const double* v, std::uint32_t lo, std::uint32_t hi, double eps) noexcept {
  for (std::uint32_t i = lo; i < hi; ++i) y[i] = apply(N, y[i], v[i], eps);
}

// Function multi-versioning resolves through an ifunc that the loader runs before TSan is
// initialised: TSan builds (and clang's fuzz builds) get the default version only.
#if defined(__SANITIZE_THREAD__) || defined(__clang__)
#define FUZZYNAV_CLONES
#else
#define FUZZYNAV_CLONES [[gnu::target_clones("avx2", "default")]]
#endif
FUZZYNAV_CLONES void implication_pass(TNorm norm, const double* row, double d, double* v,
                                      std::uint32_t lo, std::uint32_t hi, double eps) noexcept {
  switch (norm) {
    case TNorm::kMinimum:
      return t_pass<TNorm::kMinimum>(row, d, v, lo, hi, eps);
    case TNorm::kAlgebraicProduct:
      return t_pass<TNorm::kAlgebraicProduct>(row, d, v, lo, hi, eps);
    case TNorm::kBoundedDifference:
      return t_pass<TNorm::kBoundedDifference>(row, d, v, lo, hi, eps);
    case TNorm::kDrasticProduct:
      return t_pass<TNorm::kDrasticProduct>(row, d, v, lo, hi, eps);
    case TNorm::kEinsteinProduct:
      return t_pass<TNorm::kEinsteinProduct>(row, d, v, lo, hi, eps);
    case TNorm::kHamacherProduct:
      return t_pass<TNorm::kHamacherProduct>(row, d, v, lo, hi, eps);
    case TNorm::kNilpotentMinimum:
      return t_pass<TNorm::kNilpotentMinimum>(row, d, v, lo, hi, eps);
  }
}

FUZZYNAV_CLONES void aggregation_pass(SNorm norm, double* y, const double* v, std::uint32_t lo,
                                      std::uint32_t hi, double eps) noexcept {
  switch (norm) {
    case SNorm::kMaximum:
      return s_pass<SNorm::kMaximum>(y, v, lo, hi, eps);
    case SNorm::kAlgebraicSum:
      return s_pass<SNorm::kAlgebraicSum>(y, v, lo, hi, eps);
    case SNorm::kBoundedSum:
      return s_pass<SNorm::kBoundedSum>(y, v, lo, hi, eps);
    case SNorm::kDrasticSum:
      return s_pass<SNorm::kDrasticSum>(y, v, lo, hi, eps);
    case SNorm::kEinsteinSum:
      return s_pass<SNorm::kEinsteinSum>(y, v, lo, hi, eps);
    case SNorm::kHamacherSum:
      return s_pass<SNorm::kHamacherSum>(y, v, lo, hi, eps);
    case SNorm::kNilpotentMaximum:
      return s_pass<SNorm::kNilpotentMaximum>(y, v, lo, hi, eps);
    case SNorm::kNormalizedSum:
      return s_pass<SNorm::kNormalizedSum>(y, v, lo, hi, eps);
    case SNorm::kUnboundedSum:
      return s_pass<SNorm::kUnboundedSum>(y, v, lo, hi, eps);
  }
}

}  // namespace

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
      any_nan = shape_memberships(shape_params_.data(), shape_input_.data(), shape_term_.data(),
                                  shape_input_.size() / 4, ws.input_values_.data(),
                                  ws.term_memberships_.data(), eps_);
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

void CompiledEngine::store_output(std::size_t o, bool fired, double result,
                                  Workspace& ws) const noexcept {
  const Output& out = outputs_[o];
  double& value = ws.output_values_[o];
  double& previous = ws.previous_values_[o];
  if (is_finite(value)) previous = value;
  if (!fired) result = out.lock_previous && !std::isnan(previous) ? previous : out.default_value;
  value = out.lock_range ? fl_bound(result, out.minimum, out.maximum) : result;
}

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
  const __m128d eps = _mm_set_sd(eps_);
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
    // d >= eps ? d : 0 as a mask: which terms fire is what a branch predictor cannot learn.
    const __m128d vd = _mm_set_sd(d);
    d = _mm_cvtsd_f64(_mm_and_pd(_mm_cmpge_sd(vd, eps), vd));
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
      const CentroidSums sums =
          fo.implication == TNorm::kMinimum
              ? max_centroid<TNorm::kMinimum>(row, row_degree, count, xs, lo, hi, eps_,
                                              fo.non_negative)
              : max_centroid<TNorm::kAlgebraicProduct>(row, row_degree, count, xs, lo, hi, eps_,
                                                       fo.non_negative);
      result = centroid_of(sums);
    }
    store_output(o, count > 0, result, ws);
    outputs[o] = ws.output_values_[o];
  }
  return true;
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

int CompiledEngine::group(const Output& out, std::span<const ActivatedTerm> fired, bool right,
                          Workspace& ws) const noexcept {
  // Maximum of Minimum (or of AlgebraicProduct over non-negative rows) distributes over the
  // fired terms: max_k min(m, d_k) == min(m, max_k d_k) exactly in floating point. Group the
  // degrees per term and sweep each term's support once; the result is bit-identical to
  // fuzzylite's per-sample fold. NaN degrees or memberships break the identity (fl::Op::max
  // skips NaN), so they take the general path.
  if (right || !out.has_aggregation || out.aggregation != SNorm::kMaximum) return -1;
  const TNorm implication = fired.front().implication;
  if (implication != TNorm::kMinimum && implication != TNorm::kAlgebraicProduct) return -1;
  for (const ActivatedTerm& a : fired) {
    const RowInfo& info = row_info_[a.term];
    if (a.implication != implication || std::isnan(a.degree) || info.has_nan ||
        (implication == TNorm::kAlgebraicProduct && !info.non_negative)) {
      return -1;
    }
  }
  return group_degrees(fired, ws);
}

int CompiledEngine::group_degrees(std::span<const ActivatedTerm> fired, Workspace& ws) noexcept {
  int touched = 0;
  for (const ActivatedTerm& a : fired) {
    double& d = ws.term_degree_[a.term];
    if (std::isnan(d)) {
      ws.touched_[static_cast<std::size_t>(touched++)] = a.term;
      d = a.degree;
    } else {
      d = d > a.degree ? d : a.degree;
    }
  }
  return touched;
}

void CompiledEngine::aggregate(const Output& out, std::span<const ActivatedTerm> fired, bool right,
                               std::uint32_t lo, std::uint32_t hi, double* y,
                               Workspace& ws) const noexcept {
  const auto resolution = static_cast<std::size_t>(out.resolution);
  const double* rows = grid_.data() + (right ? out.right_begin : out.grid_begin);
  auto row_of = [&](std::uint32_t term) { return rows + (term - out.term_begin) * resolution; };

  const int touched = group(out, fired, right, ws);
  if (touched >= 0) {
    const TNorm implication = fired.front().implication;
    std::fill(y + lo, y + hi, 0.0);
    for (int k = 0; k < touched; ++k) {
      const std::uint32_t t = ws.touched_[k];
      const double d = ws.term_degree_[t];
      ws.term_degree_[t] = kNaN;
      const RowInfo& info = row_info_[t];
      const std::uint32_t b = std::max(lo, info.lo);
      const std::uint32_t e = std::min(hi, info.hi);
      const double* row = row_of(t);
      if (implication == TNorm::kMinimum) {
        for (std::uint32_t i = b; i < e; ++i) {
          const double v = row[i] < d ? row[i] : d;
          y[i] = y[i] > v ? y[i] : v;
        }
      } else {
        for (std::uint32_t i = b; i < e; ++i) {
          const double v = row[i] * d;
          y[i] = y[i] > v ? y[i] : v;
        }
      }
    }
    return;
  }

  // fuzzylite folds each sample over the fired terms in order: mu = S(mu, T(m, d)). Running
  // the fold term by term over all samples performs the same operations on every sample in
  // the same order, with the norm switches hoisted out of the sample loop.
  std::fill(y + lo, y + hi, 0.0);
  double* v = ws.samples_scratch_.data();
  for (const ActivatedTerm& a : fired) {
    implication_pass(a.implication, row_of(a.term), a.degree, v, lo, hi, eps_);
    aggregation_pass(out.aggregation, y, v, lo, hi, eps_);
  }
}

double CompiledEngine::centroid_grouped(const Output& out, TNorm implication, int touched,
                                        std::uint32_t lo, std::uint32_t hi,
                                        Workspace& ws) const noexcept {
  // Aggregation (the grouped Max-Min / Max-Product of group()) and the centroid sums in one
  // fused pass, so the aggregated membership is never stored. group() has excluded NaN, the
  // one case where the kernel's selections and fl::Op::min / max differ.
  const auto resolution = static_cast<std::size_t>(out.resolution);
  const double* rows = grid_.data() + out.grid_begin;
  const double* xs = grid_x_.data() + out.x_begin;
  const double** row = ws.row_pointers_.data();
  double* degree = ws.row_degrees_.data();
  bool non_negative = true;
  for (int k = 0; k < touched; ++k) {
    const std::uint32_t t = ws.touched_[static_cast<std::size_t>(k)];
    row[k] = rows + (t - out.term_begin) * resolution;
    degree[k] = ws.term_degree_[t];
    ws.term_degree_[t] = kNaN;
    non_negative = non_negative & row_info_[t].non_negative & (degree[k] >= 0.0);
  }
  // Grouped, at most one term per output term: the fused Max-Min / Max-Product pass.
  const CentroidSums sums =
      implication == TNorm::kMinimum
          ? max_centroid<TNorm::kMinimum>(row, degree, touched, xs, lo, hi, eps_, non_negative)
          : max_centroid<TNorm::kAlgebraicProduct>(row, degree, touched, xs, lo, hi, eps_,
                                                   non_negative);
  return centroid_of(sums);
}

bool CompiledEngine::centroid_max(const Output& out, std::span<const ActivatedTerm> fired,
                                  Workspace& ws, double& result) const noexcept {
  // The common Mamdani case, Maximum over Minimum or AlgebraicProduct: the checks of group(),
  // the grouping and the support range in two short sweeps. Samples where every fired term is
  // zero aggregate to max(0, T(0, d)) = 0 (fl::Op::max skips a NaN product) and are skipped.
  if (!out.has_aggregation || out.aggregation != SNorm::kMaximum) return false;
  const TNorm implication = fired.front().implication;
  const bool product = implication == TNorm::kAlgebraicProduct;
  if (!product && implication != TNorm::kMinimum) return false;
  std::uint32_t lo = static_cast<std::uint32_t>(std::max(0, out.resolution));
  std::uint32_t hi = 0;
  bool exact = true;
  for (const ActivatedTerm& a : fired) {
    const RowInfo& info = row_info_[a.term];
    exact = exact & (a.implication == implication) & !std::isnan(a.degree) & !info.has_nan &
            (!product | info.non_negative);
    lo = std::min(lo, info.lo);
    hi = std::max(hi, info.hi);
  }
  if (lo >= hi && exact) {
    result = kNaN;  // fuzzylite: 0 / 0
    return true;
  }
  if (!exact) return false;
  result = centroid_grouped(out, implication, group_degrees(fired, ws), lo, hi, ws);
  return true;
}

bool CompiledEngine::centroid_fused(const Output& out, std::span<const ActivatedTerm> fired,
                                    std::uint32_t lo, std::uint32_t hi, Workspace& ws,
                                    double& result) const noexcept {
  // Preconditions of fused_centroid_kernel: one implication, degrees and rows in [0, 1].
  if (!out.has_aggregation) return false;
  const TNorm implication = fired.front().implication;
  const auto resolution = static_cast<std::size_t>(out.resolution);
  const double* rows = grid_.data() + out.grid_begin;
  const double** row = ws.row_pointers_.data();
  double* degree = ws.row_degrees_.data();
  for (std::size_t k = 0; k < fired.size(); ++k) {
    const ActivatedTerm& a = fired[k];
    if (a.implication != implication || !(a.degree >= 0.0 && a.degree <= 1.0) ||
        !row_info_[a.term].unit) {
      return false;
    }
    row[k] = rows + (a.term - out.term_begin) * resolution;
    degree[k] = a.degree;
  }
  CentroidSums sums;
  if (!fused_centroid(implication, out.aggregation, row, degree, static_cast<int>(fired.size()),
                      grid_x_.data() + out.x_begin, lo, hi, eps_, sums)) {
    return false;
  }
  result = centroid_of(sums);
  return true;
}

double CompiledEngine::integral(const Output& out, std::span<const ActivatedTerm> fired,
                                Workspace& ws) const noexcept {
  if (!out.finite_range) return kNaN;
  const double minimum = out.minimum;
  const double maximum = out.maximum;
  const auto resolution = static_cast<std::uint32_t>(std::max(0, out.resolution));
  const double* xs = grid_x_.data() + out.x_begin;
  double* y = ws.samples_.data();

  switch (out.defuzzifier) {
    case DefuzzifierKind::kCentroid: {
      if (!bit_exact_) {
        double result;
        if (centroid_max(out, fired, ws, result)) return result;
      }
      // Samples where every fired term is exactly zero aggregate to the value below; when it
      // is zero they add nothing to either sum and are skipped.
      double zero = 0.0;
      for (const ActivatedTerm& a : fired) {
        zero = apply(out.aggregation, zero, apply(a.implication, 0.0, a.degree, eps_), eps_);
      }
      std::uint32_t lo = 0;
      std::uint32_t hi = resolution;
      if (zero == 0.0) {
        lo = resolution;
        hi = 0;
        for (const ActivatedTerm& a : fired) {
          lo = std::min(lo, row_info_[a.term].lo);
          hi = std::max(hi, row_info_[a.term].hi);
        }
        if (lo >= hi) return kNaN;  // fuzzylite: 0 / 0
      }
      if (!bit_exact_) {
        double result;
        if (centroid_fused(out, fired, lo, hi, ws, result)) return result;
      }
      aggregate(out, fired, false, lo, hi, y, ws);
      if (bit_exact_) {
        double xcentroid = 0.0;
        double area = 0.0;
        for (std::uint32_t i = lo; i < hi; ++i) {
          xcentroid += y[i] * xs[i];
          area += y[i];
        }
        return xcentroid / area;
      }
      // Four independent partial sums (see CompileOptions::bit_exact).
      double xc[4] = {0.0, 0.0, 0.0, 0.0};
      double ar[4] = {0.0, 0.0, 0.0, 0.0};
      std::uint32_t i = lo;
      for (; i + 4 <= hi; i += 4) {
        for (std::uint32_t l = 0; l < 4; ++l) {
          xc[l] += y[i + l] * xs[i + l];
          ar[l] += y[i + l];
        }
      }
      for (std::uint32_t l = 0; i < hi; ++i, ++l) {
        xc[l] += y[i] * xs[i];
        ar[l] += y[i];
      }
      return ((xc[0] + xc[1]) + (xc[2] + xc[3])) / ((ar[0] + ar[1]) + (ar[2] + ar[3]));
    }
    case DefuzzifierKind::kBisector: {
      double* yr = ws.samples_right_.data();
      aggregate(out, fired, false, 0, resolution, y, ws);
      aggregate(out, fired, true, 0, resolution, yr, ws);
      const double dx = (maximum - minimum) / out.resolution;
      int counter = out.resolution;
      int left = 0;
      int right = 0;
      double left_area = 0.0;
      double right_area = 0.0;
      double x_left = minimum;
      double x_right = maximum;
      while (counter-- > 0) {
        if (is_le(left_area, right_area, eps_)) {
          x_left = minimum + (left + 0.5) * dx;
          left_area += y[left];
          ++left;
        } else {
          x_right = maximum - (right + 0.5) * dx;
          right_area += yr[right];
          ++right;
        }
      }
      return (left_area * x_right + right_area * x_left) / (left_area + right_area);
    }
    case DefuzzifierKind::kMeanOfMaximum: {
      aggregate(out, fired, false, 0, resolution, y, ws);
      double ymax = -1.0;
      double xsmallest = minimum;
      double xlargest = maximum;
      bool same_plateau = false;
      for (std::uint32_t i = 0; i < resolution; ++i) {
        if (is_gt(y[i], ymax, eps_)) {
          ymax = y[i];
          xsmallest = xs[i];
          xlargest = xs[i];
          same_plateau = true;
        } else if (same_plateau && is_eq(y[i], ymax, eps_)) {
          xlargest = xs[i];
        } else if (is_lt(y[i], ymax, eps_)) {
          same_plateau = false;
        }
      }
      return 0.5 * (xlargest + xsmallest);
    }
    case DefuzzifierKind::kSmallestOfMaximum: {
      aggregate(out, fired, false, 0, resolution, y, ws);
      double ymax = -1.0;
      double xsmallest = minimum;
      for (std::uint32_t i = 0; i < resolution; ++i) {
        if (is_gt(y[i], ymax, eps_)) {
          xsmallest = xs[i];
          ymax = y[i];
        }
      }
      return xsmallest;
    }
    case DefuzzifierKind::kLargestOfMaximum: {
      aggregate(out, fired, false, 0, resolution, y, ws);
      double ymax = -1.0;
      double xlargest = maximum;
      for (std::uint32_t i = 0; i < resolution; ++i) {
        if (is_ge(y[i], ymax, eps_)) {
          ymax = y[i];
          xlargest = xs[i];
        }
      }
      return xlargest;
    }
    case DefuzzifierKind::kWeightedAverage:
    case DefuzzifierKind::kWeightedSum:
      break;
  }
  return kNaN;
}

}  // namespace fuzzynav::core::fuzzy
