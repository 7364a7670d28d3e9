// Included by simd_kernels.cpp once per instruction set (see centroid_kernel.inc). Not a
// header: no include guard on purpose.
//
// The two-pass aggregation of simd_kernels.hpp: v[i] = T(row[i], d), then y[i] = S(y[i], v[i])
// over [lo, hi), one loop per norm so that each vectorises for the namespace's instruction
// set (element-wise IEEE arithmetic, no contraction: the same values on every one).
template <TNorm N>
void t_pass(const double* row, double d, double* v, std::uint32_t lo, std::uint32_t hi,
            double eps) noexcept {
  for (std::uint32_t i = lo; i < hi; ++i) v[i] = apply(N, row[i], d, eps);
}
template <SNorm N>
void s_pass(double* y, const double* v, std::uint32_t lo, std::uint32_t hi, double eps) noexcept {
  for (std::uint32_t i = lo; i < hi; ++i) y[i] = apply(N, y[i], v[i], eps);
}

void implication_pass(TNorm norm, const double* row, double d, double* v, std::uint32_t lo,
                      std::uint32_t hi, double eps) noexcept {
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

void aggregation_pass(SNorm norm, double* y, const double* v, std::uint32_t lo, std::uint32_t hi,
                      double eps) noexcept {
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
