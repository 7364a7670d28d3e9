// The kernels of simd_kernels.hpp, once per instruction set, and the table that picks one.
// Each instruction set is a namespace defining V (the vector type), kWidth (doubles per V)
// and the v* operations; the *.inc files, included in each, are written in terms of those.
#include "core/fuzzy/simd_kernels.hpp"

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <limits>

#if defined(__x86_64__)
#include <immintrin.h>
#define FUZZYNAV_SIMD_X86 1
#else
#define FUZZYNAV_SIMD_X86 0
#endif

namespace fuzzynav::core::fuzzy::simd {
namespace {

// The Centroid's partial sums, sum of y x and sum of y, four of each (see centroid_kernel.inc).
struct CentroidSums {
  double xc[4];
  double ar[4];
};

double centroid_of(const CentroidSums& sums) noexcept {
  const double* xc = sums.xc;
  const double* ar = sums.ar;
  return ((xc[0] + xc[1]) + (xc[2] + xc[3])) / ((ar[0] + ar[1]) + (ar[2] + ar[3]));
}

// Any CPU: one double per "vector". Masks are all-ones or all-zero bit patterns and the
// operations follow the SSE2 instructions' definitions (minpd returns the second operand
// unless the first is smaller, ...), so this computes what the vector code computes, lane by
// lane.
namespace scalar {
using V = double;
constexpr int kWidth = 1;
inline std::uint64_t bits(V a) {
  return std::bit_cast<std::uint64_t>(a);
}
inline V from_bits(std::uint64_t b) {
  return std::bit_cast<V>(b);
}
inline V mask(bool set) {
  return from_bits(0U - static_cast<std::uint64_t>(set));
}
inline V vzero() {
  return 0.0;
}
inline V vset1(double x) {
  return x;
}
inline V vload(const double* p) {
  return *p;
}
inline void vstore(double* p, V v) {
  *p = v;
}
inline void vstoreu(double* p, V v) {
  *p = v;
}
inline V vmin(V a, V b) {
  return a < b ? a : b;
}
inline V vmax(V a, V b) {
  return a > b ? a : b;
}
inline V vmul(V a, V b) {
  return a * b;
}
inline V vadd(V a, V b) {
  return a + b;
}
inline V vsub(V a, V b) {
  return a - b;
}
inline V vdiv(V a, V b) {
  return a / b;
}
inline V vor(V a, V b) {
  return from_bits(bits(a) | bits(b));
}
inline V veq(V a, V b) {
  return mask(a == b);
}
inline V vlt(V a, V b) {
  return mask(a < b);
}
inline V vabs(V a) {
  return from_bits(bits(a) & ~bits(-0.0));
}
// mask ? a : b
inline V vselect(V m, V a, V b) {
  return from_bits((bits(m) & bits(a)) | (~bits(m) & bits(b)));
}
inline V vand(V a, V b) {
  return from_bits(bits(a) & bits(b));
}
// ~a & b
inline V vandnot(V a, V b) {
  return from_bits(~bits(a) & bits(b));
}
inline V vunord(V a, V b) {
  return mask(std::isnan(a) || std::isnan(b));
}
inline bool vany(V m) {
  return bits(m) != 0;
}
inline V vgather(const double* base, const std::uint32_t* index) {
  return base[index[0]];
}
#include "core/fuzzy/centroid_kernel.inc"
#include "core/fuzzy/membership_kernel.inc"
#include "core/fuzzy/norm_passes.inc"
constexpr Kernels kKernels{InstructionSet::kScalar, &shape_memberships, &max_centroid,
                           &fused_centroid,         &implication_pass,  &aggregation_pass};
}  // namespace scalar

#if FUZZYNAV_SIMD_X86
// Every x86-64 CPU.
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
#include "core/fuzzy/norm_passes.inc"
constexpr Kernels kKernels{InstructionSet::kSse2, &shape_memberships, &max_centroid,
                           &fused_centroid,       &implication_pass,  &aggregation_pass};
}  // namespace sse2

// x86-64 CPUs with AVX2: everything in this namespace is compiled for AVX2 (without FMA, so
// nothing is contracted), and only called through its table when the CPU has it. GCC's
// target pragma; clang ignores it and needs its attribute pragma instead.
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
#include "core/fuzzy/norm_passes.inc"
constexpr Kernels kKernels{InstructionSet::kAvx2, &shape_memberships, &max_centroid,
                           &fused_centroid,       &implication_pass,  &aggregation_pass};
}  // namespace avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif  // FUZZYNAV_SIMD_X86

const Kernels& table_of(InstructionSet set) noexcept {
#if FUZZYNAV_SIMD_X86
  if (set == InstructionSet::kAvx2) return avx2::kKernels;
  if (set == InstructionSet::kSse2) return sse2::kKernels;
#endif
  (void)set;
  return scalar::kKernels;
}

InstructionSet best_available() noexcept {
  for (const InstructionSet set : {InstructionSet::kAvx2, InstructionSet::kSse2}) {
    if (available(set)) return set;
  }
  return InstructionSet::kScalar;
}

}  // namespace

namespace detail {

std::atomic<const Kernels*> active_kernels{nullptr};

const Kernels& choose_kernels() noexcept {
  InstructionSet set = best_available();
  // Read once; nothing in the process sets it.
  if (const char* env = std::getenv("FUZZYNAV_SIMD")) {  // NOLINT(concurrency-mt-unsafe)
    const auto wanted = instruction_set_from_name(env);
    if (wanted && available(*wanted)) set = *wanted;
  }
  const Kernels& chosen = table_of(set);
  active_kernels.store(&chosen, std::memory_order_relaxed);
  return chosen;
}

}  // namespace detail

std::string_view name_of(InstructionSet set) noexcept {
  switch (set) {
    case InstructionSet::kScalar:
      return "scalar";
    case InstructionSet::kSse2:
      return "sse2";
    case InstructionSet::kAvx2:
      return "avx2";
  }
  return "?";
}

std::optional<InstructionSet> instruction_set_from_name(std::string_view name) noexcept {
  for (const InstructionSet set :
       {InstructionSet::kScalar, InstructionSet::kSse2, InstructionSet::kAvx2}) {
    if (name == name_of(set)) return set;
  }
  return std::nullopt;
}

bool available(InstructionSet set) noexcept {
  switch (set) {
    case InstructionSet::kScalar:
      return true;
    case InstructionSet::kSse2:
      return FUZZYNAV_SIMD_X86 != 0;
    case InstructionSet::kAvx2:
#if FUZZYNAV_SIMD_X86
      __builtin_cpu_init();  // needed when this runs before the static constructors
      return static_cast<bool>(__builtin_cpu_supports("avx2"));  // int in gcc, bool in clang
#else
      return false;
#endif
  }
  return false;
}

InstructionSet active() noexcept {
  return kernels().set;
}

bool use(InstructionSet set) noexcept {
  if (!available(set)) return false;
  detail::active_kernels.store(&table_of(set), std::memory_order_relaxed);
  return true;
}

}  // namespace fuzzynav::core::fuzzy::simd
