#include "core/fuzzy/term.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/fuzzy/names.hpp"
#include "core/fuzzy/operation.hpp"

namespace fuzzynav::core::fuzzy {
namespace {

constexpr std::array<std::string_view, 20> kTermNames = {"Triangle",
                                                         "Trapezoid",
                                                         "Ramp",
                                                         "Rectangle",
                                                         "Discrete",
                                                         "Constant",
                                                         "Linear",
                                                         "Sigmoid",
                                                         "SigmoidProduct",
                                                         "SigmoidDifference",
                                                         "Concave",
                                                         "Gaussian",
                                                         "GaussianProduct",
                                                         "Cosine",
                                                         "SShape",
                                                         "ZShape",
                                                         "PiShape",
                                                         "Bell",
                                                         "Spike",
                                                         "Binary"};

bool pair_less(const DiscretePoint& a, const DiscretePoint& b) {
  return a.first < b.first;
}
double discrete(const Term& t, double x, const TermContext& ctx) noexcept {
  const auto pts = ctx.points.subspan(t.pool_begin, t.pool_count);
  if (pts.empty()) return kNaN;  // refused at load; fuzzylite throws here
  const double eps = ctx.eps;
  if (is_le(x, pts.front().first, eps)) return t.height * pts.front().second;
  if (is_ge(x, pts.back().first, eps)) return t.height * pts.back().second;
  const DiscretePoint value(x, kNaN);
  // Same search as fuzzylite, over the points in file order (fuzzylite does not sort them).
  auto lower = std::lower_bound(pts.begin(), pts.end(), value, pair_less);
  if (is_eq(x, lower->first, eps)) return t.height * lower->second;
  const auto upper = std::upper_bound(pts.begin(), pts.end(), value, pair_less);
  --lower;
  return t.height * fl_scale(x, lower->first, upper->first, lower->second, upper->second);
}

double linear(const Term& t, const TermContext& ctx) noexcept {
  const auto c = ctx.coefficients.subspan(t.pool_begin, t.pool_count);
  double result = 0.0;
  for (std::size_t i = 0; i < ctx.inputs.size(); ++i) {
    if (i < c.size()) result += c[i] * ctx.inputs[i];
  }
  if (c.size() > ctx.inputs.size()) result += c.back();
  return result;
}

}  // namespace

std::optional<TermKind> term_kind_from_name(std::string_view class_name) noexcept {
  return enum_from_name<TermKind>(kTermNames, class_name);
}

std::string_view name_of(TermKind kind) noexcept {
  return kTermNames[static_cast<std::size_t>(kind)];
}

double membership(const Term& t, double x, const TermContext& ctx) noexcept {
  const double eps = ctx.eps;
  const double h = t.height;
  const auto& p = t.p;
  switch (t.kind) {
    case TermKind::kConstant:
      return p[0];
    case TermKind::kLinear:
      return linear(t, ctx);
    default:
      break;
  }
  if (std::isnan(x)) return kNaN;
  // From here x is a number, so fl::Op's "NaN equals NaN" clause can never hold for a
  // comparison with x: x_* are fuzzylite's comparisons without that dead clause. Comparisons
  // between two parameters keep the full is_* (both may be NaN).
  const auto x_eq = [eps](double a, double b) { return (a == b) | (std::abs(a - b) < eps); };
  const auto x_lt = [&](double a, double b) { return !x_eq(a, b) & (a < b); };
  const auto x_gt = [&](double a, double b) { return !x_eq(a, b) & (a > b); };
  const auto x_le = [&](double a, double b) { return x_eq(a, b) | (a < b); };
  const auto x_ge = [&](double a, double b) { return x_eq(a, b) | (a > b); };
  switch (t.kind) {
    case TermKind::kTriangle:
      return triangle_membership(t, x, eps);
    case TermKind::kTrapezoid:
      return trapezoid_membership(t, x, eps);
    case TermKind::kRamp:
      return ramp_membership(t, x, eps);
    case TermKind::kRectangle:
      return (x_ge(x, p[0]) && x_le(x, p[1])) ? h * 1.0 : h * 0.0;
    case TermKind::kDiscrete:
      return discrete(t, x, ctx);
    case TermKind::kSigmoid:
      return h * 1.0 / (1.0 + std::exp(-p[1] * (x - p[0])));
    case TermKind::kSigmoidProduct: {
      const double a = 1.0 + std::exp(-p[1] * (x - p[0]));
      const double b = 1.0 + std::exp(-p[2] * (x - p[3]));
      return h * 1.0 / (a * b);
    }
    case TermKind::kSigmoidDifference: {
      const double a = 1.0 / (1.0 + std::exp(-p[1] * (x - p[0])));
      const double b = 1.0 / (1.0 + std::exp(-p[2] * (x - p[3])));
      return h * std::abs(a - b);
    }
    case TermKind::kConcave: {
      const double i = p[0], e = p[1];
      if (is_le(i, e, eps)) {
        if (x_lt(x, e)) return h * (e - i) / (2.0 * e - i - x);
      } else {
        if (x_gt(x, e)) return h * (i - e) / (i - 2.0 * e + x);
      }
      return h * 1.0;
    }
    case TermKind::kGaussian:
      return h * std::exp((-(x - p[0]) * (x - p[0])) / (2.0 * p[1] * p[1]));
    case TermKind::kGaussianProduct: {
      double a = 1.0, b = 1.0;
      if (x_lt(x, p[0])) a = std::exp((-(x - p[0]) * (x - p[0])) / (2.0 * p[1] * p[1]));
      if (x_gt(x, p[2])) b = std::exp((-(x - p[2]) * (x - p[2])) / (2.0 * p[3] * p[3]));
      return h * a * b;
    }
    case TermKind::kCosine: {
      const double center = p[0], width = p[1];
      if (x_lt(x, center - 0.5 * width) || x_gt(x, center + 0.5 * width)) {
        return h * 0.0;
      }
      const double pi = 4.0 * std::atan(1.0);
      return h * (0.5 * (1.0 + std::cos(2.0 / width * pi * (x - center))));
    }
    case TermKind::kSShape: {
      const double s = p[0], e = p[1];
      if (x_le(x, s)) return h * 0.0;
      if (x_le(x, 0.5 * (s + e))) return h * (2.0 * std::pow((x - s) / (e - s), 2));
      if (x_lt(x, e)) return h * (1.0 - 2.0 * std::pow((x - e) / (e - s), 2));
      return h * 1.0;
    }
    case TermKind::kZShape: {
      const double s = p[0], e = p[1];
      if (x_le(x, s)) return h * 1.0;
      if (x_le(x, 0.5 * (s + e))) return h * (1.0 - 2.0 * std::pow((x - s) / (e - s), 2));
      if (x_lt(x, e)) return h * (2.0 * std::pow((x - e) / (e - s), 2));
      return h * 0.0;
    }
    case TermKind::kPiShape: {
      const double bl = p[0], tl = p[1], tr = p[2], br = p[3];
      double sshape;
      if (x_le(x, bl)) {
        sshape = 0.0;
      } else if (x_le(x, 0.5 * (bl + tl))) {
        sshape = 2.0 * std::pow((x - bl) / (tl - bl), 2);
      } else if (x_lt(x, tl)) {
        sshape = 1.0 - 2.0 * std::pow((x - tl) / (tl - bl), 2);
      } else {
        sshape = 1.0;
      }
      double zshape;
      if (x_le(x, tr)) {
        zshape = 1.0;
      } else if (x_le(x, 0.5 * (tr + br))) {
        zshape = 1.0 - 2.0 * std::pow((x - tr) / (br - tr), 2);
      } else if (x_lt(x, br)) {
        zshape = 2.0 * std::pow((x - br) / (br - tr), 2);
      } else {
        zshape = 0.0;
      }
      return h * sshape * zshape;
    }
    case TermKind::kBell:
      return h * (1.0 / (1.0 + std::pow(std::abs((x - p[0]) / p[1]), 2.0 * p[2])));
    case TermKind::kSpike:
      return h * std::exp(-std::abs(10.0 / p[1] * (x - p[0])));
    case TermKind::kBinary: {
      const double start = p[0], direction = p[1];
      if (direction > start && x_ge(x, start)) return h * 1.0;
      if (direction < start && x_le(x, start)) return h * 1.0;
      return h * 0.0;
    }
    case TermKind::kConstant:
    case TermKind::kLinear:
      break;
  }
  return kNaN;
}

double tsukamoto(const Term& t, double w, double minimum, double maximum,
                 const TermContext& ctx) noexcept {
  const double eps = ctx.eps;
  const auto& p = t.p;
  switch (t.kind) {
    case TermKind::kRamp:
      return fl_scale(w, 0, 1, p[0], p[1]);
    case TermKind::kSigmoid: {
      const double slope = p[1];
      if (is_eq(w, 1.0, eps)) return is_ge(slope, 0.0, eps) ? maximum : minimum;
      if (is_eq(w, 0.0, eps)) return is_ge(slope, 0.0, eps) ? minimum : maximum;
      return p[0] + (std::log(1.0 / w - 1.0) / -slope);
    }
    case TermKind::kSShape: {
      const double difference = p[1] - p[0];
      const double a = p[0] + std::sqrt(0.5 * w * difference * difference);
      const double b = p[1] + std::sqrt(-0.5 * (w - 1.0) * difference * difference);
      return std::abs(w - membership(t, a, ctx)) < std::abs(w - membership(t, b, ctx)) ? a : b;
    }
    case TermKind::kZShape: {
      const double difference = p[1] - p[0];
      const double a = p[0] + std::sqrt(-0.5 * (w - 1.0) * difference * difference);
      const double b = p[1] + std::sqrt(0.5 * w * difference * difference);
      return std::abs(w - membership(t, a, ctx)) < std::abs(w - membership(t, b, ctx)) ? a : b;
    }
    case TermKind::kConcave:
      return (p[0] - p[1]) / membership(t, w, ctx) + 2 * p[1] - p[0];
    default:
      return membership(t, w, ctx);
  }
}

}  // namespace fuzzynav::core::fuzzy
