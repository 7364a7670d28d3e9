#include "sim_client/world/world.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace fuzzynav::sim {
namespace {

// Splits a line into whitespace-separated tokens (views into the line).
std::vector<std::string_view> tokenize(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])) != 0) {
      ++i;
    }
    const std::size_t start = i;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])) == 0) {
      ++i;
    }
    if (i > start) {
      out.push_back(line.substr(start, i - start));
    }
  }
  return out;
}

class LineParser {
 public:
  LineParser(const std::string& origin, std::size_t line_no, std::vector<std::string_view> tokens)
      : origin_(origin), line_no_(line_no), tokens_(std::move(tokens)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw WorldError(origin_ + ":" + std::to_string(line_no_) + ": " + what);
  }

  std::string_view keyword() const { return tokens_.front(); }
  std::string_view arg(std::size_t i) const { return tokens_.at(i + 1); }
  std::size_t arg_count() const { return tokens_.size() - 1; }

  void expect_args(std::size_t n) const {
    if (arg_count() != n) {
      fail(std::string(keyword()) + " expects " + std::to_string(n) + " numbers, got " +
           std::to_string(arg_count()));
    }
  }

  double number(std::size_t i) const {
    const std::string_view tok = tokens_.at(i + 1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc{} || ptr != tok.data() + tok.size() || !std::isfinite(v)) {
      fail(std::string(keyword()) + ": '" + std::string(tok) + "' is not a finite number");
    }
    return v;
  }

  double positive(std::size_t i) const {
    const double v = number(i);
    if (v <= 0.0) {
      fail(std::string(keyword()) + " must be > 0");
    }
    return v;
  }

  std::size_t count(std::size_t i) const {
    const double v = number(i);
    if (v < 0.0 || v != std::floor(v)) {
      fail(std::string(keyword()) + " must be a whole number");
    }
    return static_cast<std::size_t>(v);
  }

  Eigen::Vector2d point(std::size_t i) const { return {number(i), number(i + 1)}; }

 private:
  const std::string& origin_;
  std::size_t line_no_;
  std::vector<std::string_view> tokens_;
};

bool is_number(std::string_view tok) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return ec == std::errc{} && ptr == tok.data() + tok.size();
}

// mover NAME disc R | box W H  MODE  [speed V | speeds V1 ...] [phase S]  points X Y ...
Mover parse_mover(const LineParser& p, std::size_t line_no) {
  Mover m;
  m.line = line_no;
  const std::size_t n = p.arg_count();
  if (n < 1 || is_number(p.arg(0))) {
    p.fail("mover expects a name first: mover NAME disc R MODE speed V points X Y ...");
  }
  m.name = std::string(p.arg(0));
  const std::string who = "mover " + m.name + ": ";
  std::size_t i = 1;
  const auto need = [&](std::size_t count, const char* what) {
    if (i + count > n) {
      p.fail(who + "missing " + what);
    }
  };
  need(1, "the shape (disc R or box W H)");
  if (p.arg(i) == "disc") {
    need(2, "the disc radius");
    m.shape = MoverShape::kDisc;
    m.radius_m = p.positive(i + 1);
    i += 2;
  } else if (p.arg(i) == "box") {
    need(3, "the box width and height");
    m.shape = MoverShape::kBox;
    m.half_size_m = 0.5 * Eigen::Vector2d(p.positive(i + 1), p.positive(i + 2));
    i += 3;
  } else {
    p.fail(who + "unknown shape '" + std::string(p.arg(i)) + "' (disc R or box W H)");
  }
  need(1, "the mode (loop, pingpong, curve or curve_pingpong)");
  const std::optional<TrajectoryMode> mode = parse_trajectory_mode(p.arg(i));
  if (!mode) {
    p.fail(who + "unknown mode '" + std::string(p.arg(i)) +
           "' (loop, pingpong, curve or curve_pingpong)");
  }
  ++i;
  std::vector<double> speeds;
  std::vector<Eigen::Vector2d> points;
  bool have_points = false;
  while (i < n && !have_points) {
    const std::string_view key = p.arg(i++);
    if (key == "speed") {
      need(1, "the speed after 'speed'");
      speeds.assign(1, p.positive(i++));
    } else if (key == "speeds") {
      speeds.clear();
      while (i < n && is_number(p.arg(i))) {
        speeds.push_back(p.positive(i++));
      }
    } else if (key == "phase") {
      need(1, "the seconds after 'phase'");
      m.phase_s = p.number(i++);
    } else if (key == "points") {
      if ((n - i) % 2 != 0) {
        p.fail(who + "points expects x y pairs, got " + std::to_string(n - i) + " numbers");
      }
      for (; i < n; i += 2) {
        points.push_back(p.point(i));
      }
      have_points = true;
    } else {
      p.fail(who + "unknown field '" + std::string(key) + "' (speed, speeds, phase, points)");
    }
  }
  if (!have_points) {
    p.fail(who + "missing 'points X1 Y1 X2 Y2 ...' (last on the line)");
  }
  if (speeds.empty()) {
    p.fail(who + "missing 'speed V' or 'speeds V1 V2 ...'");
  }
  try {
    m.trajectory = Trajectory(*mode, std::move(points), std::move(speeds));
  } catch (const std::invalid_argument& e) {
    p.fail(who + e.what());
  }
  return m;
}

struct DeclaredCount {
  std::size_t value = 0;
  std::size_t line = 0;  // 0: not declared
};

}  // namespace

World parse_world(const std::string& text, const std::string& origin) {
  World world;
  world.source_path = origin;
  world.name = std::filesystem::path(origin).stem().string();
  bool have_start = false;
  bool have_goal = false;
  bool have_path_length = false;
  bool have_optimal_time = false;
  DeclaredCount obstacles;
  DeclaredCount waypoints;

  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    auto tokens = tokenize(line);
    if (tokens.empty() || tokens.front().front() == '#') {
      continue;
    }
    const LineParser p(origin, line_no, std::move(tokens));
    const std::string_view kw = p.keyword();
    if (kw == "circle") {
      p.expect_args(3);
      world.circles.push_back({p.point(0), p.positive(2)});
    } else if (kw == "segment") {
      p.expect_args(4);
      const Segment s{p.point(0), p.point(2)};
      if (s.a_m == s.b_m) {
        p.fail("segment has zero length");
      }
      world.segments.push_back(s);
    } else if (kw == "polygon") {
      if (p.arg_count() < 6 || p.arg_count() % 2 != 0) {
        p.fail("polygon expects at least 3 vertices as x y pairs, got " +
               std::to_string(p.arg_count()) + " numbers");
      }
      Polygon poly;
      for (std::size_t i = 0; i < p.arg_count(); i += 2) {
        poly.vertices_m.push_back(p.point(i));
      }
      world.polygons.push_back(std::move(poly));
    } else if (kw == "mover") {
      Mover m = parse_mover(p, line_no);
      for (const Mover& other : world.movers) {
        if (other.name == m.name) {
          p.fail("mover " + m.name + ": name already used on line " + std::to_string(other.line));
        }
      }
      world.movers.push_back(std::move(m));
    } else if (kw == "start") {
      p.expect_args(3);
      world.start = {p.number(0), p.number(1), p.number(2)};
      have_start = true;
    } else if (kw == "goal") {
      p.expect_args(2);
      world.goal_m = p.point(0);
      have_goal = true;
    } else if (kw == "goal_tolerance") {
      p.expect_args(1);
      world.goal_tolerance_m = p.positive(0);
    } else if (kw == "timeout") {
      p.expect_args(1);
      world.timeout_s = p.positive(0);
    } else if (kw == "robot_radius") {
      p.expect_args(1);
      world.robot_radius_m = p.positive(0);
    } else if (kw == "path_length") {
      p.expect_args(1);
      world.path_length_m = p.positive(0);
      have_path_length = true;
    } else if (kw == "optimal_time") {
      p.expect_args(1);
      world.optimal_time_s = p.positive(0);
      have_optimal_time = true;
    } else if (kw == "bounds") {
      p.expect_args(4);
      const Bounds b{p.point(0), p.point(2)};
      if (b.min_m.x() >= b.max_m.x() || b.min_m.y() >= b.max_m.y()) {
        p.fail("bounds must be xmin ymin xmax ymax with min < max");
      }
      world.bounds = b;
    } else if (kw == "obstacle_count") {
      p.expect_args(1);
      obstacles = {p.count(0), line_no};
    } else if (kw == "waypoint_count") {
      p.expect_args(1);
      waypoints = {p.count(0), line_no};
    } else if (kw == "waypoint") {
      p.expect_args(2);
      world.waypoints_m.push_back(p.point(0));
    }
    // Any other keyword (e.g. path_length_legacy) is skipped, as the format asks.
  }

  const auto fail_at = [&](std::size_t at, const std::string& what) {
    throw WorldError(origin + ":" + std::to_string(at) + ": " + what);
  };
  if (!have_start) {
    fail_at(line_no, "missing 'start x y theta'");
  }
  if (!have_goal) {
    fail_at(line_no, "missing 'goal x y'");
  }
  const std::size_t obstacle_total =
      world.circles.size() + world.segments.size() + world.polygons.size();
  if (obstacles.line != 0 && obstacles.value != obstacle_total) {
    fail_at(obstacles.line, "obstacle_count says " + std::to_string(obstacles.value) +
                                " but the file has " + std::to_string(obstacle_total) +
                                " obstacles");
  }
  if (waypoints.line != 0 && waypoints.value != world.waypoints_m.size()) {
    fail_at(waypoints.line, "waypoint_count says " + std::to_string(waypoints.value) +
                                " but the file has " + std::to_string(world.waypoints_m.size()) +
                                " waypoints");
  }
  if (!have_path_length) {
    world.path_length_m = (world.goal_m - Eigen::Vector2d(world.start.x_m, world.start.y_m)).norm();
  }
  // BARN's run.py: OT = path_length / 2 (a nominal 2 m/s).
  if (!have_optimal_time) {
    world.optimal_time_s = world.path_length_m / 2.0;
  }
  return world;
}

World load_world(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw WorldError(path + ":0: cannot open world file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_world(text.str(), path);
}

}  // namespace fuzzynav::sim
