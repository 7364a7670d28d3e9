#include "core/fuzzy/cli/surface_svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

#include "core/util/xml_escape.hpp"

namespace fuzzynav::core::fuzzy::cli {
namespace {

// Plot geometry, SVG user units.
constexpr double kWidth = 780.0;
constexpr double kHeight = 600.0;
constexpr double kLeft = 90.0;
constexpr double kTop = 70.0;
constexpr double kPlotW = 520.0;
constexpr double kPlotH = 440.0;
constexpr double kBarX = kLeft + kPlotW + 40.0;
constexpr double kBarW = 22.0;

struct Rgb {
  double r, g, b;
};
// Viridis at nine stops: perceptually uniform and readable in grey.
constexpr std::array<Rgb, 9> kViridis = {{{68, 1, 84},
                                          {71, 44, 122},
                                          {59, 81, 139},
                                          {44, 113, 142},
                                          {33, 144, 141},
                                          {39, 173, 129},
                                          {92, 200, 99},
                                          {170, 220, 50},
                                          {253, 231, 37}}};

std::string colour(double t) {
  if (!std::isfinite(t)) return "#bbbbbb";
  t = std::clamp(t, 0.0, 1.0) * (kViridis.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), kViridis.size() - 2);
  const double f = t - static_cast<double>(i);
  const Rgb& a = kViridis[i];
  const Rgb& b = kViridis[i + 1];
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(a.r + f * (b.r - a.r) + 0.5),
                static_cast<int>(a.g + f * (b.g - a.g) + 0.5),
                static_cast<int>(a.b + f * (b.b - a.b) + 0.5));
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

// About five round-numbered ticks within [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  std::vector<double> r;
  const double span = hi - lo;
  if (!(span > 0.0) || !std::isfinite(span)) return {lo};
  const double raw = span / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) r.push_back(v);
  return r;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

class Plot {
 public:
  void text(double x, double y, std::string_view s, const char* anchor = "middle",
            double size = 13.0, const char* extra = "") {
    out_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-size=\"" << num(size)
         << "\" text-anchor=\"" << anchor << "\"" << extra << ">" << core::util::xml_escape(s)
         << "</text>\n";
  }
  void line(double x1, double y1, double x2, double y2, const char* stroke = "#333") {
    out_ << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2) << "\" y2=\""
         << num(y2) << "\" stroke=\"" << stroke << "\" stroke-width=\"1\"/>\n";
  }
  void rect(double x, double y, double w, double h, const std::string& fill,
            const char* extra = "") {
    out_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w)
         << "\" height=\"" << num(h) << "\" fill=\"" << fill << "\"" << extra << "/>\n";
  }
  std::ostringstream& raw() { return out_; }

  // Ticks and label of the x axis below the plot and the y axis on its left.
  void axes(double x_lo, double x_hi, const std::string& x_label, double y_lo, double y_hi,
            const std::string& y_label) {
    rect(kLeft, kTop, kPlotW, kPlotH, "none", " stroke=\"#333\"");
    for (const double v : ticks(x_lo, x_hi)) {
      const double x = kLeft + (v - x_lo) / (x_hi - x_lo) * kPlotW;
      line(x, kTop + kPlotH, x, kTop + kPlotH + 6);
      text(x, kTop + kPlotH + 21, num(v));
    }
    text(kLeft + kPlotW / 2, kTop + kPlotH + 46, x_label, "middle", 15);
    for (const double v : ticks(y_lo, y_hi)) {
      const double y = kTop + kPlotH - (v - y_lo) / (y_hi - y_lo) * kPlotH;
      line(kLeft - 6, y, kLeft, y);
      text(kLeft - 10, y + 4, num(v), "end");
    }
    const double cx = kLeft - 62;
    const double cy = kTop + kPlotH / 2;
    std::ostringstream rotate;
    rotate << " transform=\"rotate(-90 " << num(cx) << " " << num(cy) << ")\"";
    text(cx, cy, y_label, "middle", 15, rotate.str().c_str());
  }

 private:
  std::ostringstream out_;
};

std::string held_inputs_note(const CompiledEngine& e, std::size_t first_free) {
  std::string note;
  for (std::size_t i = first_free; i < e.input_count(); ++i) {
    note += (note.empty() ? "held: " : ", ") + std::string(e.input_name(i)) + " = " +
            num(0.5 * (e.input_min(i) + e.input_max(i)));
  }
  return note;
}

}  // namespace

std::string axis_label(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 10> kUnits = {{
      {"_m", "m"},
      {"_rad", "rad"},
      {"_deg", "deg"},
      {"_s", "s"},
      {"_ms", "ms"},
      {"_mps", "m/s"},
      {"_radps", "rad/s"},
      {"_mps2", "m/s²"},
      {"_pct", "%"},
      {"_hz", "Hz"},
  }};
  for (const auto& [suffix, unit] : kUnits) {
    if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix) {
      return std::string(name.substr(0, name.size() - suffix.size())) + " [" + std::string(unit) +
             "]";
    }
  }
  return std::string(name);
}

std::string surface_svg(const CompiledEngine& e, std::size_t output, int resolution) {
  auto ws = e.make_workspace();
  std::vector<double> in(e.input_count());
  std::vector<double> out(e.output_count());
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = 0.5 * (e.input_min(i) + e.input_max(i));
  const int nx = resolution;
  const int ny = e.input_count() >= 2 ? resolution : 1;
  std::vector<double> z(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  Range zr;
  // Cell centres, so that the map covers the input ranges edge to edge.
  auto sample = [&](std::size_t var, int k, int n) {
    const double lo = e.input_min(var);
    const double hi = e.input_max(var);
    return n == 1 ? lo : lo + (hi - lo) * (ny == 1 ? k / (n - 1.0) : (k + 0.5) / n);
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      in[0] = sample(0, i, nx);
      if (ny > 1) in[1] = sample(1, j, ny);
      ws.reset();  // a surface shows the rules, not the memory of the previous cell
      e.process(in, out, ws);
      z[static_cast<std::size_t>(j) * nx + i] = out[output];
      zr.add(out[output]);
    }
  }
  if (!zr.valid()) zr = Range{e.output_min(output), e.output_max(output)};
  if (zr.hi - zr.lo < 1e-12) {
    zr.lo -= 0.5;
    zr.hi += 0.5;
  }

  Plot p;
  auto& s = p.raw();
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(kWidth) << "\" height=\""
    << num(kHeight) << "\" viewBox=\"0 0 " << num(kWidth) << " " << num(kHeight)
    << "\" font-family=\"sans-serif\">\n";
  p.rect(0, 0, kWidth, kHeight, "white");
  const std::string out_label = axis_label(e.output_name(output));
  p.text(kWidth / 2, 28, std::string(e.name().empty() ? "engine" : e.name()) + ": " + out_label,
         "middle", 18, " font-weight=\"bold\"");
  const std::string note = held_inputs_note(e, ny > 1 ? 2 : 1);
  if (!note.empty()) p.text(kWidth / 2, 50, note, "middle", 12, " fill=\"#555\"");

  const double x_lo = e.input_min(0);
  const double x_hi = e.input_max(0);
  if (ny > 1) {
    const double y_lo = e.input_min(1);
    const double y_hi = e.input_max(1);
    const double cw = kPlotW / nx;
    const double ch = kPlotH / ny;
    s << "<g shape-rendering=\"crispEdges\">\n";
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double v = z[static_cast<std::size_t>(j) * nx + i];
        // Cells overlap by a hair so no seams show between them.
        p.rect(kLeft + i * cw, kTop + kPlotH - (j + 1) * ch, cw + 0.3, ch + 0.3,
               colour((v - zr.lo) / (zr.hi - zr.lo)));
      }
    }
    s << "</g>\n";
    p.axes(x_lo, x_hi, axis_label(e.input_name(0)), y_lo, y_hi, axis_label(e.input_name(1)));
    // Colour bar with its own ticks.
    constexpr int kSteps = 64;
    s << "<g shape-rendering=\"crispEdges\">\n";
    for (int k = 0; k < kSteps; ++k) {
      p.rect(kBarX, kTop + kPlotH - (k + 1) * kPlotH / kSteps, kBarW, kPlotH / kSteps + 0.3,
             colour((k + 0.5) / kSteps));
    }
    s << "</g>\n";
    p.rect(kBarX, kTop, kBarW, kPlotH, "none", " stroke=\"#333\"");
    for (const double v : ticks(zr.lo, zr.hi)) {
      const double y = kTop + kPlotH - (v - zr.lo) / (zr.hi - zr.lo) * kPlotH;
      p.line(kBarX + kBarW, y, kBarX + kBarW + 5, y);
      p.text(kBarX + kBarW + 8, y + 4, num(v), "start", 12);
    }
    p.text(kBarX + kBarW / 2, kTop - 10, out_label, "middle", 13);
    p.text(kWidth - 12, kHeight - 14, "grey cells: NaN (no rule fired and no default)", "end", 11,
           " fill=\"#555\"");
  } else {
    p.axes(x_lo, x_hi, axis_label(e.input_name(0)), zr.lo, zr.hi, out_label);
    s << "<polyline fill=\"none\" stroke=\"#1f5fa8\" stroke-width=\"2\" points=\"";
    for (int i = 0; i < nx; ++i) {
      const double v = z[static_cast<std::size_t>(i)];
      if (!std::isfinite(v)) continue;
      s << num(kLeft + i / (nx - 1.0) * kPlotW) << ","
        << num(kTop + kPlotH - (v - zr.lo) / (zr.hi - zr.lo) * kPlotH) << " ";
    }
    s << "\"/>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace fuzzynav::core::fuzzy::cli
