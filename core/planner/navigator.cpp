#include "core/planner/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fuzzynav::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxSectors = 64;
// The nearest way point is looked for this many points around the last one (a way can pass
// near itself; the robot does not jump along it).
constexpr std::size_t kProgressWindow = 40;

// Obstacle within `distance_m` of p, in the live memory.
bool obstacle_near(const ObstacleMemory& memory, const geometry::Vec2& p,
                   double distance_m) noexcept {
  const double res = memory.resolution_m();
  const int reach = static_cast<int>(std::ceil(distance_m / res));
  const CellIndex c = memory.cell_of(p.x(), p.y());
  const double d2 = (distance_m + 0.5 * res) * (distance_m + 0.5 * res);
  for (int dj = -reach; dj <= reach; ++dj) {
    for (int di = -reach; di <= reach; ++di) {
      const CellIndex q{c.i + di, c.j + dj};
      if (!memory.occupied(q)) continue;
      if ((memory.centre_of(q) - p).squaredNorm() <= d2) return true;
    }
  }
  return false;
}

// The nearest remembered obstacle of each sector around the robot, appended to perception.
void append_memory_points(const NavigatorParams& p, const PlannerInput& input,
                          const geometry::Pose& pose, const ObstacleMemory& memory,
                          Perception& perception) noexcept {
  const int sectors = std::clamp(p.memory_sectors, 0, kMaxSectors);
  if (sectors == 0 || p.memory_range_m <= 0.0) return;
  std::array<double, kMaxSectors> best{};
  std::array<geometry::Vec2, kMaxSectors> where{};
  best.fill(kInf);
  const double res = memory.resolution_m();
  const int reach = static_cast<int>(std::ceil(p.memory_range_m / res));
  const CellIndex rc = memory.cell_of(pose.position_m.x(), pose.position_m.y());
  const double range2 = p.memory_range_m * p.memory_range_m;
  const double sector_width = 2.0 * M_PI / sectors;
  for (int dj = -reach; dj <= reach; ++dj) {
    for (int di = -reach; di <= reach; ++di) {
      const CellIndex c{rc.i + di, rc.j + dj};
      if (!memory.occupied(c)) continue;
      const geometry::Vec2 w = memory.centre_of(c);
      const double d2 = (w - pose.position_m).squaredNorm();
      if (d2 > range2) continue;
      const geometry::Vec2 q = geometry::world_to_robot(pose, w);
      const double a = geometry::bearing_of(q);
      const int s =
          std::clamp(static_cast<int>(std::floor((a + M_PI) / sector_width)), 0, sectors - 1);
      if (d2 < best[static_cast<std::size_t>(s)]) {
        best[static_cast<std::size_t>(s)] = d2;
        where[static_cast<std::size_t>(s)] = q;
      }
    }
  }
  const double radius = input.limits.radius_m;
  for (int s = 0; s < sectors && perception.point_count < perception.points.size(); ++s) {
    if (!std::isfinite(best[static_cast<std::size_t>(s)])) continue;
    const geometry::Vec2& q = where[static_cast<std::size_t>(s)];
    // The cell's centre: its obstacle may stand up to half a cell nearer.
    const ObstaclePoint& o = perception.points[perception.point_count++] =
        added_point(q, radius, 0.5 * res, kMemoryPoint);
    perception.min_clearance_m = std::min(perception.min_clearance_m, o.clearance_m);
  }
}

// Index of the point `lookahead_m` along `way` from index `from` (or its last point).
std::size_t lookahead_index(std::span<const geometry::Vec2> way, std::size_t from,
                            double lookahead_m) noexcept {
  std::size_t j = from;
  double along = 0.0;
  while (j + 1 < way.size() && along < lookahead_m) {
    along += (way[j + 1] - way[j]).norm();
    ++j;
  }
  return j;
}

double way_length_m(const geometry::Vec2* way, std::size_t n) noexcept {
  double total = 0.0;
  for (std::size_t i = 1; i < n; ++i) total += (way[i] - way[i - 1]).norm();
  return total;
}

bool same_goal(const Goal& a, const Goal& b) noexcept {
  return a.x_m == b.x_m && a.y_m == b.y_m && a.tolerance_m == b.tolerance_m && a.active == b.active;
}

}  // namespace

MovingParams moving_params(const NavigatorParams& params) noexcept {
  MovingParams m;
  m.horizon_s = params.moving_horizon_s;
  m.predicted_steps = params.moving_predicted_steps;
  m.min_speed_mps = params.moving_min_speed_mps;
  m.margin_m = params.moving_margin_m;
  m.reverse_fraction = params.moving_reverse_fraction;
  return m;
}

void NavigationState::reset() noexcept {
  movers.reset();
  moving.fill(0);
  way_length = 0;
  way_progress = 0;
  searching = false;
  no_path = false;
  initialised = false;
  last_search_ns = 0;
  goal = Goal{};
  subgoal_m = {0.0, 0.0};
  searches = 0;
  way_switches = 0;
  no_path_since_ns = 0;
}

NavigationResult navigate(const NavigatorParams& params, const PlannerInput& input,
                          Perception& perception, NavigationState& nav, std::int64_t now_ns,
                          double dt_s) noexcept {
  NavigationResult result;
  if (!nav.initialised || !same_goal(nav.goal, input.goal)) {
    // A new goal starts afresh; one within the old goal's tolerance (an operator re-sending
    // it, a goal flood) keeps the memory and the way, and is searched for at the next replan.
    const double moved_m = std::hypot(input.goal.x_m - nav.goal.x_m, input.goal.y_m - nav.goal.y_m);
    const bool same_place = nav.initialised && nav.goal.active == input.goal.active &&
                            moved_m <= std::max(nav.goal.tolerance_m, input.goal.tolerance_m);
    if (!same_place) {
      nav.reset();
      nav.memory.reset(params);
      nav.initialised = true;
      dt_s = 0.0;
    }
    nav.goal = input.goal;
  }
  const geometry::Pose pose{{input.pose.x_m, input.pose.y_m}, input.pose.theta_rad};
  // Moving obstacles first (the memory of before this scan tells where space was free), then
  // the memory without their returns, then their predicted points.
  const MovingParams moving = moving_params(params);
  const std::span<std::uint8_t> moving_readings(nav.moving.data(),
                                                std::min(input.readings.size(), kMaxReadings));
  const bool follow = moving.horizon_s > 0.0;
  if (follow) nav.movers.update(perception, pose, nav.memory, now_ns, moving, moving_readings);
  nav.memory.update(
      input.readings, input.pose, dt_s,
      follow ? std::span<const std::uint8_t>(moving_readings) : std::span<const std::uint8_t>{});
  if (follow) nav.movers.append_predicted(perception, pose, input.limits.radius_m, moving);
  const geometry::Vec2 goal{input.goal.x_m, input.goal.y_m};
  const double radius = input.limits.radius_m;
  append_memory_points(params, input, pose, nav.memory, perception);

  // Where the robot is along its way.
  if (nav.way_length > 0) {
    const std::size_t lo =
        nav.way_progress > kProgressWindow / 4 ? nav.way_progress - kProgressWindow / 4 : 0;
    const std::size_t hi = std::min(nav.way_length, nav.way_progress + kProgressWindow);
    double best = kInf;
    for (std::size_t i = lo; i < hi; ++i) {
      const double d = (nav.way[i] - pose.position_m).squaredNorm();
      if (d < best) {
        best = d;
        nav.way_progress = i;
      }
    }
    // Lost the way (pushed off it by avoidance, or a jump): search again.
    if (std::sqrt(best) > 2.0 * params.subgoal_lookahead_m) nav.way_length = 0;
  }

  // Remembered obstacles on the way ahead: the way is blocked.
  bool blocked = false;
  const double lethal_m = std::max(0.0, radius - params.footprint_margin_m);
  if (nav.way_length > 0) {
    double along = 0.0;
    for (std::size_t i = nav.way_progress; i < nav.way_length && along <= params.blocked_check_m;
         ++i) {
      if (i > nav.way_progress) along += (nav.way[i] - nav.way[i - 1]).norm();
      if ((nav.way[i] - pose.position_m).norm() <= radius + nav.memory.resolution_m()) continue;
      if (obstacle_near(nav.memory, nav.way[i], lethal_m)) {
        blocked = true;
        break;
      }
    }
  }

  // Searches: when there is no way yet, when it is blocked, and every replan period.
  bool started_now = false;  // a step either takes the snapshot or expands: never both
  if (!nav.searching) {
    const double since_s =
        (static_cast<double>(now_ns) - static_cast<double>(nav.last_search_ns)) * 1e-9;
    const bool period = nav.searches == 0 || !(since_s < params.replan_period_s) || since_s < 0.0;
    if ((nav.way_length == 0 && !nav.no_path) || blocked || period) {
      nav.search.begin(nav.memory, params, radius, pose.position_m, goal, input.goal.tolerance_m);
      nav.searching = true;
      nav.last_search_ns = now_ns;
      ++nav.searches;
      started_now = true;
    }
  }
  if (nav.searching && !started_now) {
    const SubgoalSearch::Result r = nav.search.run(params.expansions_per_step);
    if (r == SubgoalSearch::Result::kFound) {
      nav.searching = false;
      nav.no_path = false;
      const std::span<const geometry::Vec2> found = nav.search.path();
      // Hysteresis against flipping between two ways round: a new way that leaves in another
      // direction than the current one (its point at the lookahead more than half the
      // lookahead from the current subgoal) must be cheaper by switch_hysteresis. The same way
      // refreshed, or one replacing a blocked or nearly finished way, is taken at once.
      double old_cost = kInf;
      const std::size_t remaining = nav.way_length - std::min(nav.way_length, nav.way_progress);
      if (remaining > 0 && !blocked) {
        const std::size_t ahead = lookahead_index(found, 0, params.subgoal_lookahead_m);
        const bool same_way =
            (found[ahead] - nav.subgoal_m).norm() <= 0.5 * params.subgoal_lookahead_m;
        const double left_m = way_length_m(nav.way.data() + nav.way_progress, remaining);
        if (!same_way && left_m > 2.0 * params.subgoal_lookahead_m) {
          old_cost = nav.search.cost_of(
              std::span<const geometry::Vec2>(nav.way.data() + nav.way_progress, remaining));
        }
      }
      if (!(nav.search.cost() >= old_cost * (1.0 - params.switch_hysteresis))) {
        if (nav.way_length > 0) ++nav.way_switches;
        std::copy(found.begin(), found.end(), nav.way.begin());
        nav.way_length = found.size();
        nav.way_progress = 0;
      }
    } else if (r == SubgoalSearch::Result::kNoPath) {
      nav.searching = false;
      if (!nav.no_path) nav.no_path_since_ns = now_ns;
      nav.no_path = true;
      nav.way_length = 0;
    }
  }
  if (nav.no_path) {
    result.no_path = true;
    // One full turn in place at half the turn-rate limit, then stand still.
    const double turn_s = 2.0 * M_PI / (0.5 * input.limits.max_angular_radps);
    const double since_s =
        (static_cast<double>(now_ns) - static_cast<double>(nav.no_path_since_ns)) * 1e-9;
    result.look_around =
        input.limits.drive == DriveType::kDifferential && since_s >= 0.0 && since_s < turn_s;
    return result;
  }
  if (nav.way_length == 0) return result;  // no way yet: the goal itself

  // The subgoal: lookahead along the way, backed off into line of sight.
  const std::span<const geometry::Vec2> way(nav.way.data(), nav.way_length);
  std::size_t j = lookahead_index(way, nav.way_progress, params.subgoal_lookahead_m);
  while (j > nav.way_progress && !nav.search.line_clear(pose.position_m, nav.way[j])) --j;
  double clearance = kInf;
  for (std::size_t i = nav.way_progress; i <= j; ++i) {
    clearance = std::min(clearance, nav.search.clearance_at(nav.way[i]) - radius);
  }
  // At the way's end: the goal itself when the end is within its tolerance, else (the way
  // ends at the window's border, the goal beyond) straight on towards the goal.
  geometry::Vec2 target = nav.way[j];
  if (j + 1 == nav.way_length) {
    const geometry::Vec2 rest = goal - target;
    const double short_m = params.subgoal_lookahead_m - (target - pose.position_m).norm();
    if (rest.norm() <= input.goal.tolerance_m) {
      target = goal;
    } else if (short_m > 0.0) {
      target += rest * (std::min(short_m, rest.norm()) / rest.norm());
    }
  }
  nav.subgoal_m = target;
  result.have_subgoal = true;
  result.subgoal_m = target;
  result.way_clearance_m = clearance;
  return result;
}

}  // namespace fuzzynav::core
