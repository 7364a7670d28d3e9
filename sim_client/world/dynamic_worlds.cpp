#include "sim_client/world/dynamic_worlds.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "sim_client/world/geometry.hpp"
#include "sim_client/world/obstacle_map.hpp"
#include "sim_client/world/world.hpp"

namespace fuzzynav::sim {
namespace {

constexpr int kMaxProposals = 5000;    // per mover
constexpr int kPhaseTries = 40;        // per curve, to find a free place at t = 0
constexpr double kMinStartGapM = 0.2;  // between movers at t = 0, and to static obstacles

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

// Uniform numbers from mt19937_64 with a fixed mapping, the same on every standard library.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng_() >> 11U) * 0x1.0p-53;
  }
  int integer(int lo, int hi) {  // inclusive; the modulo bias is 2^-60 for these spans
    return lo + static_cast<int>(rng_() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::mt19937_64 rng_;
};

double round3(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

std::string fmt3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v == 0.0 ? 0.0 : v);  // no "-0.000"
  return buf;
}

struct Course {
  Eigen::Vector2d start;
  Eigen::Vector2d goal;
  double lateral_min_m = 3.0;  // how far a curve reaches to each side of the start-goal line
  double lateral_max_m = 6.0;
  const ObstacleMap* statics = nullptr;  // no mover starts inside these
};

// One period of the mover's centre, densely sampled.
std::vector<Eigen::Vector2d> sample_period(const Mover& m) {
  constexpr int kSamples = 2000;
  std::vector<Eigen::Vector2d> out;
  out.reserve(kSamples);
  const double period = m.trajectory.period_s();
  for (int i = 0; i < kSamples; ++i) {
    out.push_back(m.trajectory.position(period * i / kSamples));
  }
  return out;
}

// The curve never comes near the start or the goal, and it crosses the start-goal line.
bool curve_is_valid(const std::vector<Eigen::Vector2d>& curve, const Course& c) {
  const Eigen::Vector2d axis = (c.goal - c.start).normalized();
  const Eigen::Vector2d normal(-axis.y(), axis.x());
  bool left = false;
  bool right = false;
  double to_line = geometry::kNoHit;
  for (const Eigen::Vector2d& p : curve) {
    if ((p - c.start).norm() < kClearOfEndsM + kMoverRadiusM ||
        (p - c.goal).norm() < kClearOfEndsM + kMoverRadiusM) {
      return false;
    }
    const double side = (p - c.start).dot(normal);
    left = left || side > kMoverRadiusM;
    right = right || side < -kMoverRadiusM;
    to_line = std::min(to_line, geometry::distance_to_segment(p, c.start, c.goal));
  }
  return left && right && to_line < 0.05;
}

bool free_at_start(const Eigen::Vector2d& p, const Course& c,
                   const std::vector<Eigen::Vector2d>& others) {
  if (c.statics != nullptr &&
      c.statics->distance(p, kMoverRadiusM + 1.0) <= kMoverRadiusM + kMinStartGapM) {
    return false;
  }
  return std::all_of(others.begin(), others.end(), [&](const Eigen::Vector2d& q) {
    return (p - q).norm() > 2.0 * kMoverRadiusM + kMinStartGapM;
  });
}

struct Placed {
  Mover mover;
  double speed_mps = 0.0;
  std::vector<Eigen::Vector2d> curve;  // one period, for the bounds
};

// A closed Catmull-Rom loop through 4-6 points around a jittered ellipse, tilted, centred on
// the start-goal line somewhere along it.
Placed propose(Draw& d, const Course& c, SpeedBand band, const std::string& name) {
  const Eigen::Vector2d axis = (c.goal - c.start).normalized();
  const Eigen::Vector2d normal(-axis.y(), axis.x());
  const double length = (c.goal - c.start).norm();
  const double along_s = d.uniform(0.2 * length, 0.8 * length);
  const double offset = d.uniform(-1.0, 1.0);
  const double across = d.uniform(c.lateral_min_m, c.lateral_max_m);  // semi-axis across
  const double lengthwise = d.uniform(0.6, 2.5);                      // semi-axis along
  const double tilt = d.uniform(-0.6, 0.6);
  const int corners = d.integer(4, 6);
  std::vector<Eigen::Vector2d> points;
  const double step = 2.0 * std::numbers::pi / corners;
  for (int k = 0; k < corners; ++k) {
    const double theta = step * k + d.uniform(-0.2, 0.2) * step;
    const double f = d.uniform(0.8, 1.15);
    const double lx = lengthwise * f * std::cos(theta);
    const double ly = across * f * std::sin(theta);
    const double u = along_s + std::cos(tilt) * lx - std::sin(tilt) * ly;
    const double v = offset + std::sin(tilt) * lx + std::cos(tilt) * ly;
    const Eigen::Vector2d p = c.start + u * axis + v * normal;
    points.emplace_back(round3(p.x()), round3(p.y()));
  }
  Placed out;
  out.speed_mps =
      std::clamp(round3(d.uniform(band.min_mps, band.max_mps)), band.min_mps, band.max_mps);
  out.mover.name = name;
  out.mover.shape = MoverShape::kDisc;
  out.mover.radius_m = kMoverRadiusM;
  out.mover.trajectory = Trajectory(TrajectoryMode::kCurve, std::move(points), {out.speed_mps});
  return out;
}

std::vector<Placed> place_movers(Draw& d, const Course& c, SpeedBand band) {
  const int count = d.integer(kMinMovers, kMaxMovers);
  std::vector<Placed> placed;
  std::vector<Eigen::Vector2d> starts;
  for (int i = 0; i < count; ++i) {
    bool done = false;
    for (int attempt = 0; attempt < kMaxProposals && !done; ++attempt) {
      Placed p;
      try {
        std::string name = "m";  // (GCC 12 -Wrestrict trips on "m" + std::to_string)
        name += std::to_string(i + 1);
        p = propose(d, c, band, name);
      } catch (const std::invalid_argument&) {
        continue;  // two rounded points coincide
      }
      p.curve = sample_period(p.mover);
      if (!curve_is_valid(p.curve, c)) {
        continue;
      }
      // Any phase will do (the motion is periodic); one drawn independently of the curve's
      // period keeps the file text free of that floating-point sum.
      for (int k = 0; k < kPhaseTries && !done; ++k) {
        p.mover.phase_s = round3(d.uniform(0.0, 100.0));
        const Eigen::Vector2d at0 = p.mover.center_at(0.0);
        if (free_at_start(at0, c, starts)) {
          starts.push_back(at0);
          placed.push_back(std::move(p));
          done = true;
        }
      }
    }
    if (!done) {
      throw std::runtime_error("worlds dynamic: no valid place for mover " + std::to_string(i + 1) +
                               " after " + std::to_string(kMaxProposals) + " curves");
    }
  }
  return placed;
}

std::string mover_line(const Placed& p) {
  std::string s = "mover " + p.mover.name + " disc " + fmt3(kMoverRadiusM) + " curve speed " +
                  fmt3(p.speed_mps) + " phase " + fmt3(p.mover.phase_s) + " points";
  for (const Eigen::Vector2d& q : p.mover.trajectory.points()) {
    s += ' ';
    s += fmt3(q.x());
    s += ' ';
    s += fmt3(q.y());
  }
  s += '\n';
  return s;
}

std::uint64_t world_seed(const GeneratorRun& run, std::size_t index) {
  return splitmix64(splitmix64(splitmix64(run.seed) + static_cast<std::uint64_t>(run.difficulty)) +
                    static_cast<std::uint64_t>(index));
}

std::string header(const GeneratorRun& run, std::size_t index, std::uint64_t seed) {
  const SpeedBand band = speed_band(run.difficulty);
  return "# made by: " + run.command + "\n# world " + std::to_string(index) +
         " of that run (seed " + std::to_string(run.seed) + ", world seed " + std::to_string(seed) +
         "): difficulty " + std::string(to_string(run.difficulty)) + ", cylinders of radius " +
         fmt3(kMoverRadiusM) + " m at " + fmt3(band.min_mps) + "-" + fmt3(band.max_mps) +
         " m/s on closed Catmull-Rom curves\n";
}

// Checks that the text reads back with the movers it was made with.
void check_reads_back(const std::string& text, const std::string& origin, std::size_t movers) {
  const World w = parse_world(text, origin);
  if (w.movers.size() < movers) {
    throw std::runtime_error(origin + ": generated world lost its movers");
  }
}

}  // namespace

std::string_view to_string(Difficulty d) noexcept {
  switch (d) {
    case Difficulty::kEasy:
      return "easy";
    case Difficulty::kMedium:
      return "medium";
    case Difficulty::kHard:
      return "hard";
  }
  return "unknown";
}

std::optional<Difficulty> parse_difficulty(std::string_view s) noexcept {
  for (const Difficulty d : {Difficulty::kEasy, Difficulty::kMedium, Difficulty::kHard}) {
    if (s == to_string(d)) {
      return d;
    }
  }
  return std::nullopt;
}

SpeedBand speed_band(Difficulty d) noexcept {
  switch (d) {
    case Difficulty::kEasy:
      return {0.2, 0.5};
    case Difficulty::kMedium:
      return {0.5, 1.0};
    case Difficulty::kHard:
      return {1.0, 1.5};
  }
  return {};
}

std::string make_dynamic_world(const GeneratorRun& run, std::size_t index) {
  const std::uint64_t seed = world_seed(run, index);
  Draw d(seed);
  Course c;
  c.start = {0.0, 0.0};
  c.goal = {kCourseLengthM, 0.0};
  c.lateral_min_m = 3.5;
  c.lateral_max_m = 6.0;
  const std::vector<Placed> movers = place_movers(d, c, speed_band(run.difficulty));

  Eigen::Vector2d lo = c.start.cwiseMin(c.goal) - Eigen::Vector2d(2.0, 2.0);
  Eigen::Vector2d hi = c.start.cwiseMax(c.goal) + Eigen::Vector2d(2.0, 2.0);
  for (const Placed& p : movers) {
    for (const Eigen::Vector2d& q : p.curve) {
      lo = lo.cwiseMin(q - Eigen::Vector2d(kMoverRadiusM, kMoverRadiusM));
      hi = hi.cwiseMax(q + Eigen::Vector2d(kMoverRadiusM, kMoverRadiusM));
    }
  }
  std::string text = "# fuzzynav moving-obstacle world (issue 22), DynaBARN-like: start and goal " +
                     fmt3(kCourseLengthM) + " m apart, " + std::to_string(movers.size()) +
                     " moving cylinders\n" + header(run, index, seed);
  text += "bounds " + fmt3(std::floor(lo.x())) + " " + fmt3(std::floor(lo.y())) + " " +
          fmt3(std::ceil(hi.x())) + " " + fmt3(std::ceil(hi.y())) + "\n";
  text += "start " + fmt3(c.start.x()) + " " + fmt3(c.start.y()) + " 0.000\n";
  text += "goal " + fmt3(c.goal.x()) + " " + fmt3(c.goal.y()) + "\n";
  text += "goal_tolerance 1.0\ntimeout " + fmt3(kDynamicTimeoutS) + "\nobstacle_count 0\n";
  for (const Placed& p : movers) {
    text += mover_line(p);
  }
  check_reads_back(text, std::string(to_string(run.difficulty)) + "_" + std::to_string(index),
                   movers.size());
  return text;
}

std::string make_dynamic_over(const GeneratorRun& run, std::size_t index,
                              const std::string& base_text, const std::string& base_origin) {
  const World base = parse_world(base_text, base_origin);
  const ObstacleMap statics(base);
  const std::uint64_t seed = world_seed(run, index);
  Draw d(seed);
  Course c;
  c.start = {base.start.x_m, base.start.y_m};
  c.goal = base.goal_m;
  c.lateral_min_m = 2.5;
  c.lateral_max_m = 4.0;
  c.statics = &statics;
  const std::vector<Placed> movers = place_movers(d, c, speed_band(run.difficulty));

  std::string text =
      "# fuzzynav moving-obstacle world (issue 22): " + std::to_string(movers.size()) +
      " moving cylinders over " + std::filesystem::path(base_origin).filename().string() + "\n" +
      header(run, index, seed);
  text += base_text;
  if (!text.empty() && text.back() != '\n') {
    text += '\n';
  }
  text +=
      "# moving obstacles (curves cross the start-goal corridor; none starts inside an "
      "obstacle)\n";
  for (const Placed& p : movers) {
    text += mover_line(p);
  }
  check_reads_back(text, base_origin, base.movers.size() + movers.size());
  return text;
}

}  // namespace fuzzynav::sim
