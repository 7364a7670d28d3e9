#pragma once
// The evaluator's vector kernels (internal to core/fuzzy): simd::kernels().max_centroid(...).
//
// Each kernel is written once (centroid_kernel.inc, membership_kernel.inc, norm_passes.inc)
// and compiled for every instruction set of the build: scalar (any CPU, and the only one off
// x86-64), SSE2 (every x86-64) and AVX2 (x86-64). All of them do element-wise IEEE arithmetic
// without contraction and lay out their partial sums alike, so they give the same bits.
//
// CPU dispatch: one table of kernels per instruction set; the first kernel call picks the
// best table the CPU supports (__builtin_cpu_supports) and keeps it. Plain function pointers
// and a target attribute on the AVX2 code, no function multi-versioning: target_clones
// resolves through an ifunc, which the loader runs before ThreadSanitizer is initialised, so
// TSan (and clang) builds had to go without it. The pointers work alike under gcc, clang,
// TSan and ASan.
//
// FUZZYNAV_SIMD=scalar|sse2|avx2 in the environment picks that instruction set instead, when
// the CPU has it (ctest runs the engine suites once more with FUZZYNAV_SIMD=scalar); use()
// switches at run time (tests, benchmarks).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "core/fuzzy/norm.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#else
#include <bit>
#endif

namespace fuzzynav::core::fuzzy::simd {

enum class InstructionSet : std::uint8_t { kScalar, kSse2, kAvx2 };

std::string_view name_of(InstructionSet set) noexcept;
std::optional<InstructionSet> instruction_set_from_name(std::string_view name) noexcept;
// Whether this build has kernels for `set` and this CPU can run them.
bool available(InstructionSet set) noexcept;
// The instruction set the kernels run on.
InstructionSet active() noexcept;
// Run the kernels on `set` from now on (tests, benchmarks); false, nothing changed, when it is
// not available. Threads evaluating meanwhile switch at their next kernel call.
bool use(InstructionSet set) noexcept;

// One instruction set's kernels.
struct Kernels {
  InstructionSet set;
  // Triangle and Trapezoid memberships in groups of four terms of one kind (the layout of
  // CompiledEngine::shape_params_); inputs must not be NaN. Returns whether any result is NaN.
  bool (*shape_memberships)(const double* params, const std::uint32_t* input,
                            const std::uint32_t* term, std::size_t groups, const double* x_of,
                            double* m, double eps) noexcept;
  // The Centroid over samples [lo, hi) (abscissae xs) of Maximum over `implication` (Minimum
  // or AlgebraicProduct) of `count` grouped terms, each a row and a degree, without NaN
  // anywhere; `non_negative`: every row sample and degree is >= 0 (a shorter fold applies).
  double (*max_centroid)(TNorm implication, const double* const* row, const double* degree,
                         int count, const double* xs, std::uint32_t lo, std::uint32_t hi,
                         double eps, bool non_negative) noexcept;
  // The Centroid of S(y, T(m_k, d_k)) folded over the terms in order, every row sample and
  // degree in [0, 1]; false, nothing written, for the Drastic and Nilpotent norms (which have
  // no fused pass).
  bool (*fused_centroid)(TNorm t, SNorm s, const double* const* row, const double* degree,
                         int count, const double* xs, std::uint32_t lo, std::uint32_t hi,
                         double eps, double& centroid) noexcept;
  // v[i] = T(row[i], d), then y[i] = S(y[i], v[i]) over [lo, hi): the two-pass aggregation.
  void (*implication_pass)(TNorm norm, const double* row, double d, double* v, std::uint32_t lo,
                           std::uint32_t hi, double eps) noexcept;
  void (*aggregation_pass)(SNorm norm, double* y, const double* v, std::uint32_t lo,
                           std::uint32_t hi, double eps) noexcept;
};

namespace detail {
extern std::atomic<const Kernels*> active_kernels;  // null until the first call chooses
const Kernels& choose_kernels() noexcept;
}  // namespace detail

// The kernels in use.
inline const Kernels& kernels() noexcept {
  const Kernels* k = detail::active_kernels.load(std::memory_order_relaxed);
  return k != nullptr ? *k : detail::choose_kernels();
}

// d >= eps ? d : +0 without a branch (which terms fire is what a branch predictor cannot learn).
inline double keep_if_at_least(double d, double eps) noexcept {
#if defined(__SSE2__)
  const __m128d vd = _mm_set_sd(d);
  return _mm_cvtsd_f64(_mm_and_pd(_mm_cmpge_sd(vd, _mm_set_sd(eps)), vd));
#else
  const std::uint64_t keep = 0U - static_cast<std::uint64_t>(d >= eps);
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(d) & keep);
#endif
}

}  // namespace fuzzynav::core::fuzzy::simd
