// Included by compiled_engine.cpp once per instruction set, inside a namespace that defines
// V, kWidth and the v* operations. Not a header: no include guard on purpose.
//
// The fused Max-Min (kMinimum) or Max-Product centroid pass over `count` grouped terms; K > 0
// fixes the count at compile time so the degrees stay in registers. _mm*_min_pd(a, b) is
// (a < b ? a : b) and _mm*_max_pd(a, b) is (a > b ? a : b): the scalar selections exactly.
template <int K, bool kMinimum>
CentroidSums centroid_kernel(const double* const* row, const double* degree, int count,
                             const double* xs, std::uint32_t lo, std::uint32_t hi) noexcept {
  constexpr int kVectors = 4 / kWidth;  // vectors per step of four samples
  const int n = K > 0 ? K : count;
  V d[K > 0 ? K : 1];
  if constexpr (K > 0) {
    for (int k = 0; k < K; ++k) d[k] = vset1(degree[k]);
  }
  V xc[kVectors];
  V ar[kVectors];
  for (int j = 0; j < kVectors; ++j) xc[j] = ar[j] = vzero();
  std::uint32_t i = lo;
  for (; i + 4 <= hi; i += 4) {
    V y[kVectors];
    for (int j = 0; j < kVectors; ++j) y[j] = vzero();
    for (int k = 0; k < n; ++k) {
      const V dk = K > 0 ? d[K > 0 ? k : 0] : vset1(degree[k]);
      for (int j = 0; j < kVectors; ++j) {
        const V m = vload(row[k] + i + j * kWidth);
        y[j] = vmax(y[j], kMinimum ? vmin(m, dk) : vmul(m, dk));
      }
    }
    for (int j = 0; j < kVectors; ++j) {
      xc[j] = vadd(xc[j], vmul(y[j], vload(xs + i + j * kWidth)));
      ar[j] = vadd(ar[j], y[j]);
    }
  }
  CentroidSums s;
  for (int j = 0; j < kVectors; ++j) {
    vstore(s.xc + j * kWidth, xc[j]);
    vstore(s.ar + j * kWidth, ar[j]);
  }
  for (std::uint32_t l = 0; i < hi; ++i, ++l) {
    double y = 0.0;
    for (int k = 0; k < n; ++k) {
      const double m = row[k][i];
      const double v = kMinimum ? (m < degree[k] ? m : degree[k]) : m * degree[k];
      y = y > v ? y : v;
    }
    s.xc[l] += y * xs[i];
    s.ar[l] += y;
  }
  return s;
}
