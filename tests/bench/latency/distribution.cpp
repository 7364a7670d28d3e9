#include "tests/bench/latency/distribution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "core/util/xml_escape.hpp"

namespace fuzzynav::bench {

void Distribution::add(std::int64_t value_ns, std::uint64_t count) {
  if (count == 0) {
    return;
  }
  values_[value_ns] += count;
  count_ += count;
}

std::int64_t Distribution::percentile_ns(double q) const noexcept {
  if (count_ == 0) {
    return 0;
  }
  const double clamped = std::clamp(q, 0.0, 1.0);
  auto rank = static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_)));
  rank = std::max<std::uint64_t>(rank, 1);
  std::uint64_t seen = 0;
  for (const auto& [value, n] : values_) {
    seen += n;
    if (seen >= rank) {
      return value;
    }
  }
  return values_.rbegin()->first;
}

std::int64_t Distribution::max_ns() const noexcept {
  return values_.empty() ? 0 : values_.rbegin()->first;
}

std::int64_t Distribution::min_ns() const noexcept {
  return values_.empty() ? 0 : values_.begin()->first;
}

Percentiles percentiles(const Distribution& d) noexcept {
  Percentiles p;
  p.count = d.count();
  if (d.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    p.p50_us = p.p99_us = p.p999_us = p.max_us = nan;
    return p;
  }
  p.p50_us = static_cast<double>(d.percentile_ns(0.5)) / 1e3;
  p.p99_us = static_cast<double>(d.percentile_ns(0.99)) / 1e3;
  p.p999_us = static_cast<double>(d.percentile_ns(0.999)) / 1e3;
  p.max_us = static_cast<double>(d.max_ns()) / 1e3;
  return p;
}

RunSpread run_spread(std::vector<double> values) {
  RunSpread r;
  r.values = std::move(values);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (r.values.empty()) {
    r.median = r.min = r.max = nan;
    return r;
  }
  std::vector<double> sorted;
  sorted.reserve(r.values.size());
  for (const double v : r.values) {
    const bool failed = std::isnan(v);
    r.failed += failed ? 1 : 0;
    sorted.push_back(failed ? std::numeric_limits<double>::infinity() : v);
  }
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  r.min = sorted.front();
  r.max = sorted.back();
  if (n % 2 == 1) {
    r.median = sorted[n / 2];
  } else {
    const double lo = sorted[n / 2 - 1];
    const double hi = sorted[n / 2];
    r.median = std::isinf(hi) ? hi : (lo + hi) / 2.0;  // a failed middle run: +infinity
  }
  return r;
}

std::string histogram_svg(const Distribution& d, const std::string& title) {
  constexpr int kWidth = 720;
  constexpr int kHeight = 360;
  constexpr int kLeft = 60;
  constexpr int kRight = 20;
  constexpr int kTop = 40;
  constexpr int kBottom = 50;
  constexpr int kBins = 80;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << kWidth / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">"
      << core::util::xml_escape(title) << "</text>\n";
  if (d.empty()) {
    svg << "<text x=\"" << kWidth / 2 << "\" y=\"" << kHeight / 2
        << "\" text-anchor=\"middle\">no samples</text>\n</svg>\n";
    return svg.str();
  }
  // The x range ends a little past p99.9 so one outlier does not squash the body; the
  // samples beyond fall in the last bar, labelled as such.
  const double lo_us = static_cast<double>(d.min_ns()) / 1e3;
  const double p999_us = static_cast<double>(d.percentile_ns(0.999)) / 1e3;
  const double max_us = static_cast<double>(d.max_ns()) / 1e3;
  double hi_us = std::min(max_us, std::max(p999_us * 1.25, lo_us + 1.0));
  const double start_us = std::max(0.0, lo_us - (hi_us - lo_us) * 0.05);
  hi_us = std::max(hi_us, start_us + 1.0);
  const double bin_us = (hi_us - start_us) / kBins;
  std::vector<std::uint64_t> bins(kBins + 1, 0);  // the last one: beyond hi_us
  for (const auto& [value, n] : d.values()) {
    const double v = static_cast<double>(value) / 1e3;
    auto b = static_cast<std::size_t>(std::max(0.0, (v - start_us) / bin_us));
    b = std::min<std::size_t>(b, kBins);
    bins[b] += n;
  }
  const std::uint64_t top = *std::max_element(bins.begin(), bins.end());
  const double log_top = std::log10(static_cast<double>(top) + 1.0);
  const double plot_w = kWidth - kLeft - kRight;
  const double plot_h = kHeight - kTop - kBottom;
  const double bar_w = plot_w / (kBins + 1);
  for (std::size_t b = 0; b < bins.size(); ++b) {
    if (bins[b] == 0) {
      continue;
    }
    const double h = plot_h * std::log10(static_cast<double>(bins[b]) + 1.0) / log_top;
    svg << "<rect x=\"" << kLeft + static_cast<double>(b) * bar_w << "\" y=\"" << kTop + plot_h - h
        << "\" width=\"" << std::max(1.0, bar_w - 1.0) << "\" height=\"" << h << "\" fill=\""
        << (b == kBins ? "#c0392b" : "#2e86c1") << "\"><title>"
        << (start_us + static_cast<double>(b) * bin_us) << " us: " << bins[b]
        << "</title></rect>\n";
  }
  // Axes and labels.
  svg << "<line x1=\"" << kLeft << "\" y1=\"" << kTop + plot_h << "\" x2=\"" << kLeft + plot_w
      << "\" y2=\"" << kTop + plot_h << "\" stroke=\"black\"/>\n"
      << "<line x1=\"" << kLeft << "\" y1=\"" << kTop << "\" x2=\"" << kLeft << "\" y2=\""
      << kTop + plot_h << "\" stroke=\"black\"/>\n";
  for (int t = 0; t <= 4; ++t) {
    const double x_us = start_us + (hi_us - start_us) * t / 4.0;
    svg << "<text x=\"" << kLeft + plot_w * t / 4.0 << "\" y=\"" << kTop + plot_h + 16
        << "\" text-anchor=\"middle\">" << std::llround(x_us) << "</text>\n";
  }
  svg << "<text x=\"" << kLeft + plot_w / 2 << "\" y=\"" << kHeight - 10
      << "\" text-anchor=\"middle\">microseconds (red bar: beyond " << std::llround(hi_us)
      << " us, max " << std::llround(max_us) << " us)</text>\n"
      << "<text x=\"14\" y=\"" << kTop + plot_h / 2 << "\" transform=\"rotate(-90 14 "
      << kTop + plot_h / 2 << ")\" text-anchor=\"middle\">count (log scale, top " << top
      << ")</text>\n"
      << "</svg>\n";
  return svg.str();
}

}  // namespace fuzzynav::bench
