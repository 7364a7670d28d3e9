// Included by simd_kernels.cpp once per instruction set, inside a namespace that defines
// V, kWidth and the v* operations. Not a header: no include guard on purpose.
//
// The general fused centroid pass: each sample folds the fired terms in firing order,
// y = S(y, T(m_k, d_k)), exactly as fuzzylite does, and adds into the four partial sums.
// Preconditions (checked by the caller): every degree and every row sample lies in [0, 1],
// so no norm can produce NaN and the selections below equal fl::Op::min / max. (Max-Min and
// Max-Product over grouped terms need less: no NaN anywhere, see CompiledEngine::group.)
//
// When the fold would divide per term (EinsteinSum aggregation, EinsteinProduct
// implication), y is carried as a fraction Y / Z and divided once per sample: the same
// rational function of the same values, rounded differently (a few ulps), and the loop is
// no longer bound by the divider (two divisions per sample and term before).
template <TNorm T>
inline V t_vec(V m, V d, V eps) {
  if constexpr (T == TNorm::kMinimum) {
    return vmin(m, d);
  } else if constexpr (T == TNorm::kAlgebraicProduct) {
    return vmul(m, d);
  } else if constexpr (T == TNorm::kBoundedDifference) {
    return vmax(vzero(), vsub(vadd(m, d), vset1(1.0)));
  } else if constexpr (T == TNorm::kEinsteinProduct) {
    const V p = vmul(m, d);
    return vdiv(p, vsub(vset1(2.0), vsub(vadd(m, d), p)));
  } else {
    static_assert(T == TNorm::kHamacherProduct);
    const V s = vadd(m, d);
    const V p = vmul(m, d);
    // is_eq(a + b, 0, eps) without NaN: a + b == 0 or |a + b| < eps.
    const V zero = vor(veq(s, vzero()), vlt(vabs(s), eps));
    return vselect(zero, vzero(), vdiv(p, vsub(s, p)));
  }
}

template <SNorm S>
inline V s_vec(V y, V v, V eps) {
  if constexpr (S == SNorm::kMaximum) {
    return vmax(y, v);
  } else if constexpr (S == SNorm::kAlgebraicSum) {
    return vsub(vadd(y, v), vmul(y, v));
  } else if constexpr (S == SNorm::kBoundedSum) {
    return vmin(vset1(1.0), vadd(y, v));
  } else if constexpr (S == SNorm::kEinsteinSum) {
    return vdiv(vadd(y, v), vadd(vset1(1.0), vmul(y, v)));
  } else if constexpr (S == SNorm::kHamacherSum) {
    const V p = vmul(y, v);
    const V one = vset1(1.0);
    const V q = vsub(p, one);
    const V unit = vor(veq(p, one), vlt(vabs(q), eps));
    const V r = vdiv(vsub(vadd(y, v), vmul(vmul(vset1(2.0), y), v)), vsub(one, p));
    return vselect(unit, one, r);
  } else if constexpr (S == SNorm::kNormalizedSum) {
    const V s = vadd(y, v);
    return vdiv(s, vmax(vset1(1.0), s));
  } else {
    static_assert(S == SNorm::kUnboundedSum);
    return vadd(y, v);
  }
}

// Whether (T, S) folds as a fraction; see above.
template <TNorm T, SNorm S>
inline constexpr bool kRationalFold =
    S == SNorm::kEinsteinSum ||
    (T == TNorm::kEinsteinProduct && (S == SNorm::kAlgebraicSum || S == SNorm::kMaximum));

// The aggregated membership of kN vectors starting at sample `offset`. The term loop is the
// outer one so that the kN independent dependency chains (a fraction update is a multiply and
// an add deep) overlap instead of stalling one after another.
template <TNorm T, SNorm S, int kN, int K>
inline void fold_vec(const double* const* row, const double* degree, int terms,
                     std::uint32_t offset, V eps, V* y) {
  const int count = K > 0 ? K : terms;  // K > 0: the term count is known at compile time
  if constexpr (kRationalFold<T, S>) {
    V num[kN];
    V den[kN];
    for (int j = 0; j < kN; ++j) {
      num[j] = vzero();
      den[j] = vset1(1.0);
    }
    for (int k = 0; k < count; ++k) {
      const V d = vset1(degree[k]);
      const double* r = row[k] + offset;
      for (int j = 0; j < kN; ++j) {
        const V m = vload(r + j * kWidth);
        if constexpr (T == TNorm::kEinsteinProduct) {
          // v = p / q with q = 2 - (m + d - m d) in [1, 2].
          const V p = vmul(m, d);
          const V q = vsub(vset1(2.0), vsub(vadd(m, d), p));
          if constexpr (S == SNorm::kEinsteinSum) {
            // (Y/Z + p/q) / (1 + Y p / (Z q)) = (Y q + p Z) / (Z q + Y p)
            const V n = vadd(vmul(num[j], q), vmul(p, den[j]));
            den[j] = vadd(vmul(den[j], q), vmul(num[j], p));
            num[j] = n;
          } else if constexpr (S == SNorm::kAlgebraicSum) {
            // Y/Z + p/q - Y p / (Z q) = (Y (q - p) + p Z) / (Z q)
            num[j] = vadd(vmul(num[j], vsub(q, p)), vmul(p, den[j]));
            den[j] = vmul(den[j], q);
          } else {
            // max(Y/Z, p/q) with positive denominators: compare cross products.
            const V take = vlt(vmul(num[j], q), vmul(p, den[j]));
            num[j] = vselect(take, p, num[j]);
            den[j] = vselect(take, q, den[j]);
          }
        } else {
          // EinsteinSum of v: (Y/Z + v) / (1 + Y v / Z) = (Y + v Z) / (Z + Y v)
          const V v = t_vec<T>(m, d, eps);
          const V n = vadd(num[j], vmul(v, den[j]));
          den[j] = vadd(den[j], vmul(num[j], v));
          num[j] = n;
        }
      }
      // Z grows by at most 3x per term: renormalise now and then so it cannot overflow.
      if ((k & 63) == 63) {
        for (int j = 0; j < kN; ++j) {
          num[j] = vdiv(num[j], den[j]);
          den[j] = vset1(1.0);
        }
      }
    }
    for (int j = 0; j < kN; ++j) y[j] = vdiv(num[j], den[j]);
  } else if constexpr (K > 0) {
    // Only max_centroid() fixes K, for Maximum over Minimum / AlgebraicProduct, and only
    // when every row sample and degree is non-negative: then T(m, d) >= 0 (or -0), and
    // S(0, v) = max(0, v) selects v itself, so the fold starts from the first term.
    static_assert(S == SNorm::kMaximum);
    const V d0 = vset1(degree[0]);
    for (int j = 0; j < kN; ++j) y[j] = t_vec<T>(vload(row[0] + offset + j * kWidth), d0, eps);
    for (int k = 1; k < count; ++k) {
      const V d = vset1(degree[k]);
      const double* r = row[k] + offset;
      for (int j = 0; j < kN; ++j) y[j] = vmax(y[j], t_vec<T>(vload(r + j * kWidth), d, eps));
    }
  } else {
    for (int j = 0; j < kN; ++j) y[j] = vzero();
    for (int k = 0; k < count; ++k) {
      const V d = vset1(degree[k]);
      const double* r = row[k] + offset;
      for (int j = 0; j < kN; ++j) {
        y[j] = s_vec<S>(y[j], t_vec<T>(vload(r + j * kWidth), d, eps), eps);
      }
    }
  }
}

// Sixteen samples per step in four groups of four; group g of a step adds into partial sums
// 4g..4g+3, the 4-sample tail into group 0, the last < 4 samples into lanes 0..2. Every
// instruction set lays the sums out alike, so they give the same values. K > 0 fixes the
// number of terms at compile time (fully unrolled term loop). Not inlined into the entry
// points below: inlined, the fast path ran more instructions per evaluation (callgrind).
template <TNorm T, SNorm S, int K = 0>
[[gnu::noinline]] CentroidSums fused_centroid_kernel(const double* const* row, const double* degree,
                                                     int count, const double* xs, std::uint32_t lo,
                                                     std::uint32_t hi, double eps) noexcept {
  constexpr int kN4 = 4 / kWidth;
  constexpr int kN16 = 16 / kWidth;
  const V veps = vset1(eps);
  V xc[kN16];
  V ar[kN16];
  for (int j = 0; j < kN16; ++j) xc[j] = ar[j] = vzero();
  std::uint32_t i = lo;
  for (; i + 16 <= hi; i += 16) {
    V y[kN16];
    fold_vec<T, S, kN16, K>(row, degree, count, i, veps, y);
    for (int j = 0; j < kN16; ++j) {
      xc[j] = vadd(xc[j], vmul(y[j], vload(xs + i + j * kWidth)));
      ar[j] = vadd(ar[j], y[j]);
    }
  }
  for (; i + 4 <= hi; i += 4) {
    V y[kN4];
    fold_vec<T, S, kN4, K>(row, degree, count, i, veps, y);
    for (int j = 0; j < kN4; ++j) {
      xc[j] = vadd(xc[j], vmul(y[j], vload(xs + i + j * kWidth)));
      ar[j] = vadd(ar[j], y[j]);
    }
  }
  // Partial sum l (0..3) of the result gathers lane l of the four groups: (g0 + g1) + (g2 +
  // g3), lane-wise in vectors (vector q + g kN4 holds lanes q kWidth.. of group g).
  CentroidSums s;
  for (int q = 0; q < kN4; ++q) {
    vstoreu(s.xc + q * kWidth,
            vadd(vadd(xc[q], xc[kN4 + q]), vadd(xc[2 * kN4 + q], xc[3 * kN4 + q])));
    vstoreu(s.ar + q * kWidth,
            vadd(vadd(ar[q], ar[kN4 + q]), vadd(ar[2 * kN4 + q], ar[3 * kN4 + q])));
  }
  // The last < 4 samples in scalar, fuzzylite's own fold (the same values without NaN).
  for (std::uint32_t l = 0; i < hi; ++i, ++l) {
    double y = 0.0;
    for (int k = 0; k < count; ++k) y = apply(S, y, apply(T, row[k][i], degree[k], eps), eps);
    s.xc[l] += y * xs[i];
    s.ar[l] += y;
  }
  return s;
}

// Max-Min or Max-Product over `count` grouped terms, the count fixed at compile time for the
// common small ones when every row sample and degree is non-negative (see fold_vec).
template <TNorm T>
CentroidSums max_centroid_of(const double* const* row, const double* degree, int count,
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

// Kernels::max_centroid (simd_kernels.hpp).
double max_centroid(TNorm implication, const double* const* row, const double* degree, int count,
                    const double* xs, std::uint32_t lo, std::uint32_t hi, double eps,
                    bool non_negative) noexcept {
  return centroid_of(
      implication == TNorm::kMinimum
          ? max_centroid_of<TNorm::kMinimum>(row, degree, count, xs, lo, hi, eps, non_negative)
          : max_centroid_of<TNorm::kAlgebraicProduct>(row, degree, count, xs, lo, hi, eps,
                                                      non_negative));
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
bool fused_centroid_sums(TNorm t, SNorm s, const double* const* row, const double* degree,
                         int count, const double* xs, std::uint32_t lo, std::uint32_t hi,
                         double eps, CentroidSums& sums) noexcept {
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

// Kernels::fused_centroid (simd_kernels.hpp).
bool fused_centroid(TNorm t, SNorm s, const double* const* row, const double* degree, int count,
                    const double* xs, std::uint32_t lo, std::uint32_t hi, double eps,
                    double& centroid) noexcept {
  CentroidSums sums;
  if (!fused_centroid_sums(t, s, row, degree, count, xs, lo, hi, eps, sums)) return false;
  centroid = centroid_of(sums);
  return true;
}
