// The integral defuzzifiers (Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum,
// LargestOfMaximum) over the precomputed output-term rows: aggregation of the fired terms
// (grouped per term, fused with the Centroid sums, or in two passes) and the integration.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/fuzzy/compiled_engine.hpp"
#include "core/fuzzy/simd_kernels.hpp"

namespace fuzzynav::core::fuzzy {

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
  const simd::Kernels& kernels = simd::kernels();
  for (const ActivatedTerm& a : fired) {
    kernels.implication_pass(a.implication, row_of(a.term), a.degree, v, lo, hi, eps_);
    kernels.aggregation_pass(out.aggregation, y, v, lo, hi, eps_);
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
  return simd::kernels().max_centroid(implication, row, degree, touched, xs, lo, hi, eps_,
                                      non_negative);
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
  return simd::kernels().fused_centroid(implication, out.aggregation, row, degree,
                                        static_cast<int>(fired.size()),
                                        grid_x_.data() + out.x_begin, lo, hi, eps_, result);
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
