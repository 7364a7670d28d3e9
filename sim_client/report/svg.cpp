#include "sim_client/report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "core/util/xml_escape.hpp"

namespace fuzzynav::sim {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// Blue (0) -> green -> yellow -> red (1).
std::string ramp(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double r = std::clamp(2.0 * t, 0.0, 1.0);
  const double g = t < 0.5 ? 0.4 + 1.2 * t : 2.0 * (1.0 - t);
  const double b = std::clamp(1.0 - 2.5 * t, 0.0, 1.0);
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(255 * r),
                static_cast<int>(255 * std::clamp(g, 0.0, 1.0)), static_cast<int>(255 * b));
  return buf;
}

// Positions of a mover over [0, end_s]: one sample per 0.05 s, at most 4001 samples.
std::vector<Eigen::Vector2d> mover_trail(const Mover& m, double end_s) {
  const int samples = std::clamp(static_cast<int>(std::ceil(end_s / 0.05)), 1, 4000);
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(samples) + 1);
  for (int i = 0; i <= samples; ++i) {
    out.push_back(m.center_at(end_s * static_cast<double>(i) / samples));
  }
  return out;
}

// World metres -> SVG pixels, y up.
struct View {
  double x0 = 0.0;
  double y1 = 0.0;
  double scale = 50.0;  // px per metre
  double margin = 20.0;
  double width = 0.0;
  double height = 0.0;
  [[nodiscard]] double x(double xm) const { return margin + (xm - x0) * scale; }
  [[nodiscard]] double y(double ym) const { return margin + (y1 - ym) * scale; }
  [[nodiscard]] std::string pt(const Eigen::Vector2d& p) const {
    return num(x(p.x())) + "," + num(y(p.y()));
  }
};

View make_view(const World& world, const EpisodeResult& r) {
  Eigen::Vector2d lo(world.start.x_m, world.start.y_m);
  Eigen::Vector2d hi = lo;
  const auto grow = [&](const Eigen::Vector2d& p, double pad) {
    lo = lo.cwiseMin(p - Eigen::Vector2d(pad, pad));
    hi = hi.cwiseMax(p + Eigen::Vector2d(pad, pad));
  };
  grow(world.goal_m, world.goal_tolerance_m);
  if (world.bounds) {
    grow(world.bounds->min_m, 0.0);
    grow(world.bounds->max_m, 0.0);
  } else {
    for (const Circle& c : world.circles) {
      grow(c.center_m, c.radius_m);
    }
    for (const Segment& s : world.segments) {
      grow(s.a_m, 0.0);
      grow(s.b_m, 0.0);
    }
    for (const Polygon& p : world.polygons) {
      for (const auto& v : p.vertices_m) {
        grow(v, 0.0);
      }
    }
  }
  for (const PathSample& p : r.path) {
    grow({p.x_m, p.y_m}, r.robot_radius_m);
  }
  if (!world.bounds) {
    for (const Mover& m : world.movers) {
      for (const Eigen::Vector2d& p : mover_trail(m, r.sim_time_s)) {
        grow(p, m.bounding_radius_m());
      }
    }
  }
  View v;
  v.x0 = lo.x();
  v.y1 = hi.y();
  v.scale = std::clamp(800.0 / std::max(hi.x() - lo.x(), hi.y() - lo.y()), 10.0, 200.0);
  // Narrow worlds (BARN is 4.5 m x 14 m) still get room for the caption.
  v.width = std::max((hi.x() - lo.x()) * v.scale + 2.0 * v.margin, 560.0);
  v.height = (hi.y() - lo.y()) * v.scale + 2.0 * v.margin + 40.0;  // room for the caption
  return v;
}

// A mover's shape at centre c: a disc, or its axis-aligned box.
void mover_shape(std::ostream& out, const View& v, const Mover& m, const Eigen::Vector2d& c,
                 const char* style) {
  if (m.shape == MoverShape::kDisc) {
    out << "<circle cx=\"" << num(v.x(c.x())) << "\" cy=\"" << num(v.y(c.y())) << "\" r=\""
        << num(m.radius_m * v.scale) << "\" " << style << "/>\n";
  } else {
    out << "<rect x=\"" << num(v.x(c.x() - m.half_size_m.x())) << "\" y=\""
        << num(v.y(c.y() + m.half_size_m.y())) << "\" width=\""
        << num(2.0 * m.half_size_m.x() * v.scale) << "\" height=\""
        << num(2.0 * m.half_size_m.y() * v.scale) << "\" " << style << "/>\n";
  }
}

// Moving obstacles: each one's trail over the episode (dotted), where it started (outline) and
// where it was at the end, i.e. at the collision when there was one (filled, named).
void draw_movers(std::ostream& out, const View& v, const World& world, double end_s) {
  if (world.movers.empty()) {
    return;
  }
  out << "<g class=\"movers\">\n";
  for (const Mover& m : world.movers) {
    out << "<polyline fill=\"none\" stroke=\"#93c\" stroke-opacity=\"0.6\" stroke-width=\"1.5\" "
           "stroke-dasharray=\"2 3\" points=\"";
    for (const Eigen::Vector2d& p : mover_trail(m, end_s)) {
      out << v.pt(p) << ' ';
    }
    out << "\"/>\n";
    mover_shape(out, v, m, m.center_at(0.0),
                "fill=\"none\" stroke=\"#93c\" stroke-opacity=\"0.5\" stroke-dasharray=\"3 2\"");
  }
  for (const Mover& m : world.movers) {
    const Eigen::Vector2d c = m.center_at(end_s);
    mover_shape(out, v, m, c, "fill=\"#93c\" fill-opacity=\"0.55\" stroke=\"#62a\"");
    out << "<text x=\"" << num(v.x(c.x())) << "\" y=\"" << num(v.y(c.y()) + 4.0)
        << "\" font-size=\"10\" text-anchor=\"middle\" fill=\"white\">"
        << core::util::xml_escape(m.name) << "</text>\n";
  }
  out << "</g>\n";
}

void marker_x(std::ostream& out, const View& v, const Eigen::Vector2d& p, double size_px,
              const char* colour) {
  const double cx = v.x(p.x());
  const double cy = v.y(p.y());
  out << "<path d=\"M" << num(cx - size_px) << ',' << num(cy - size_px) << " L" << num(cx + size_px)
      << ',' << num(cy + size_px) << " M" << num(cx - size_px) << ',' << num(cy + size_px) << " L"
      << num(cx + size_px) << ',' << num(cy - size_px) << "\" stroke=\"" << colour
      << "\" stroke-width=\"3\"/>\n";
}

}  // namespace

void write_episode_svg(std::ostream& out, const World& world, const EpisodeResult& r,
                       PathColour colour, double max_linear_mps) {
  const View v = make_view(world, r);
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(v.width) << "\" height=\""
      << num(v.height) << "\" viewBox=\"0 0 " << num(v.width) << ' ' << num(v.height)
      << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (world.bounds) {
    out << "<rect x=\"" << num(v.x(world.bounds->min_m.x())) << "\" y=\""
        << num(v.y(world.bounds->max_m.y())) << "\" width=\""
        << num((world.bounds->max_m.x() - world.bounds->min_m.x()) * v.scale) << "\" height=\""
        << num((world.bounds->max_m.y() - world.bounds->min_m.y()) * v.scale)
        << "\" fill=\"none\" stroke=\"#bbb\" stroke-dasharray=\"4 4\"/>\n";
  }
  // Obstacles.
  out << "<g fill=\"#444\" stroke=\"#444\">\n";
  for (const Circle& c : world.circles) {
    out << "<circle cx=\"" << num(v.x(c.center_m.x())) << "\" cy=\"" << num(v.y(c.center_m.y()))
        << "\" r=\"" << num(c.radius_m * v.scale) << "\"/>\n";
  }
  for (const Segment& s : world.segments) {
    out << "<line x1=\"" << num(v.x(s.a_m.x())) << "\" y1=\"" << num(v.y(s.a_m.y())) << "\" x2=\""
        << num(v.x(s.b_m.x())) << "\" y2=\"" << num(v.y(s.b_m.y())) << "\" stroke-width=\"3\"/>\n";
  }
  for (const Polygon& p : world.polygons) {
    out << "<polygon points=\"";
    for (const auto& q : p.vertices_m) {
      out << v.pt(q) << ' ';
    }
    out << "\"/>\n";
  }
  out << "</g>\n";
  // Reference path of the world file, if any.
  if (!world.waypoints_m.empty()) {
    out << "<polyline fill=\"none\" stroke=\"#8ab\" stroke-width=\"1.5\" stroke-dasharray=\"5 4\" "
           "points=\"";
    for (const auto& w : world.waypoints_m) {
      out << v.pt(w) << ' ';
    }
    out << "\"/>\n";
  }
  // The robot's path, one segment per sample so each can take its own colour.
  out << "<g stroke-width=\"3\" stroke-linecap=\"round\">\n";
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const PathSample& a = r.path[i - 1];
    const double t = colour == PathColour::kSpeed
                         ? std::abs(a.linear_mps) / std::max(max_linear_mps, 1e-9)
                         : a.danger;
    out << "<line x1=\"" << num(v.x(a.x_m)) << "\" y1=\"" << num(v.y(a.y_m)) << "\" x2=\""
        << num(v.x(r.path[i].x_m)) << "\" y2=\"" << num(v.y(r.path[i].y_m)) << "\" stroke=\""
        << ramp(t) << "\"/>\n";
  }
  out << "</g>\n";
  // Start (robot disc and heading), goal (tolerance circle).
  const Eigen::Vector2d start(world.start.x_m, world.start.y_m);
  const Eigen::Vector2d nose =
      start + 2.0 * r.robot_radius_m *
                  Eigen::Vector2d(std::cos(world.start.theta_rad), std::sin(world.start.theta_rad));
  out << "<circle cx=\"" << num(v.x(start.x())) << "\" cy=\"" << num(v.y(start.y())) << "\" r=\""
      << num(r.robot_radius_m * v.scale)
      << "\" fill=\"none\" stroke=\"#1a1\" stroke-width=\"2\"/>\n<line x1=\"" << num(v.x(start.x()))
      << "\" y1=\"" << num(v.y(start.y())) << "\" x2=\"" << num(v.x(nose.x())) << "\" y2=\""
      << num(v.y(nose.y())) << "\" stroke=\"#1a1\" stroke-width=\"2\"/>\n";
  out << "<circle cx=\"" << num(v.x(world.goal_m.x())) << "\" cy=\"" << num(v.y(world.goal_m.y()))
      << "\" r=\"" << num(world.goal_tolerance_m * v.scale)
      << "\" fill=\"#1a1\" fill-opacity=\"0.12\" stroke=\"#1a1\" stroke-dasharray=\"6 3\"/>\n";
  marker_x(out, v, world.goal_m, 5.0, "#1a1");
  draw_movers(out, v, world, r.sim_time_s);
  // Where it went wrong.
  for (const Eigen::Vector2d& p : r.trap_points_m) {
    const double cx = v.x(p.x());
    const double cy = v.y(p.y());
    out << "<path d=\"M" << num(cx) << ',' << num(cy - 8) << " L" << num(cx + 8) << ',' << num(cy)
        << " L" << num(cx) << ',' << num(cy + 8) << " L" << num(cx - 8) << ',' << num(cy)
        << " Z\" fill=\"orange\" stroke=\"#a60\"/>\n";
  }
  if (r.collision_point_m) {
    out << "<circle cx=\"" << num(v.x(r.collision_point_m->x())) << "\" cy=\""
        << num(v.y(r.collision_point_m->y())) << "\" r=\"" << num(r.robot_radius_m * v.scale)
        << "\" fill=\"red\" fill-opacity=\"0.25\" stroke=\"red\"/>\n";
    marker_x(out, v, *r.collision_point_m, 7.0, "red");
  }
  out << "<text x=\"" << num(v.margin) << "\" y=\"" << num(v.height - 24) << "\" font-size=\"13\">"
      << core::util::xml_escape(r.world) << " · " << core::util::xml_escape(r.planner) << " · "
      << core::util::xml_escape(r.sensor) << " · " << to_string(r.outcome)
      << (r.collision_cause == CollisionCause::kObstacle
              ? " (hit by mover " + core::util::xml_escape(r.collision_mover) + ")"
              : std::string())
      << " · " << num(r.time_s) << " s · BARN " << num(r.barn_metric) << "</text>\n";
  out << "<text x=\"" << num(v.margin) << "\" y=\"" << num(v.height - 8)
      << "\" font-size=\"11\" fill=\"#555\">path colour: "
      << (colour == PathColour::kSpeed ? "speed (blue slow, red at max)"
                                       : "dangerousness (blue safe, red dangerous)")
      << "; orange: trap events; red: collision"
      << (world.movers.empty() ? ""
                               : "; purple: moving obstacles (trail dotted, filled at the end)")
      << "</text>\n</svg>\n";
}

void write_overview_svg(std::ostream& out, std::span<const ConfigSummary> summaries) {
  constexpr double kLabelW = 200.0;
  constexpr double kBarW = 480.0;
  constexpr double kRowH = 30.0;
  constexpr double kTop = 40.0;
  const double height = kTop + kRowH * static_cast<double>(summaries.size()) + 40.0;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1040\" height=\"" << num(height)
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
         "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
         "<text x=\"10\" y=\"22\" font-size=\"15\">Outcomes per configuration (green reached, "
         "red collision, dark red hit by a mover, orange timeout, purple stuck)</text>\n";
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const ConfigSummary& s = summaries[i];
    const double y = kTop + kRowH * static_cast<double>(i);
    out << "<text x=\"10\" y=\"" << num(y + 18) << "\">" << core::util::xml_escape(s.planner)
        << " · " << core::util::xml_escape(s.sensor) << "</text>\n";
    double x = kLabelW;
    const std::pair<double, const char*> parts[] = {
        {s.success_rate, "#2a2"},
        {s.collision_rate - s.hit_by_mover_rate, "#d22"},
        {s.hit_by_mover_rate, "#822"},
        {s.timeout_rate, "#e90"},
        {s.stuck_rate, "#84b"}};
    for (const auto& [rate, fill] : parts) {
      out << "<rect x=\"" << num(x) << "\" y=\"" << num(y + 4) << "\" width=\"" << num(rate * kBarW)
          << "\" height=\"" << num(kRowH - 8) << "\" fill=\"" << fill << "\"/>\n";
      x += rate * kBarW;
    }
    char text[160];
    std::snprintf(text, sizeof text, "%.1f %% · BARN %.3f · smooth %.2f · traps %.2f",
                  100.0 * s.success_rate, s.mean_barn_metric,
                  std::isfinite(s.mean_smoothness) ? s.mean_smoothness : 0.0, s.mean_trap_events);
    out << "<text x=\"" << num(kLabelW + kBarW + 10) << "\" y=\"" << num(y + 18) << "\">" << text
        << "</text>\n";
  }
  out << "</svg>\n";
}

}  // namespace fuzzynav::sim
