#include "core/planner/vfh_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/geometry/angle.hpp"

namespace fuzzynav::core {

namespace {

struct Sectors {
  int n = 72;
  double width_rad = geometry::kTwoPi / 72.0;

  int index(double angle_rad) const noexcept {
    // Normalised first: a huge (finite) angle would overflow the int conversion.
    const double a = geometry::normalize_angle(angle_rad);
    const int k = static_cast<int>(std::floor((a + geometry::kPi) / width_rad));
    return ((k % n) + n) % n;
  }
  double centre(int k) const noexcept { return -geometry::kPi + (k + 0.5) * width_rad; }
  int distance(int a, int b) const noexcept {
    const int d = std::abs(a - b) % n;
    return std::min(d, n - d);
  }
  int wrap(int k) const noexcept { return ((k % n) + n) % n; }
};

struct Candidate {
  int sector = 0;
  double direction_rad = 0.0;
};

}  // namespace

std::unique_ptr<LocalState> VfhPlanner::make_local_state() const {
  return std::unique_ptr<LocalState>(new State(*this));
}

void VfhPlanner::reset_local(LocalState& state) const noexcept {
  auto& s = static_cast<State&>(state);
  s.binary = {};
  s.previous_direction_rad = 0.0;
}

PlanResult VfhPlanner::plan(const Perception& perception, const PlannerInput& input,
                            LocalState& local, Diagnostics& diag) const noexcept {
  auto& state = static_cast<State&>(local);
  const VfhParams& p = config().vfh;
  Sectors sec;
  sec.n = std::clamp(p.sector_count, 8, static_cast<int>(kMaxSectors));
  sec.width_rad = geometry::kTwoPi / sec.n;
  const double enlarge_m = input.limits.radius_m + p.safety_distance_m;
  // Sectors are fixed in the world frame, so the hysteresis memory (binary histogram)
  // stays attached to directions in the world while the robot turns.
  const double heading_rad = geometry::normalize_angle(input.pose.theta_rad);
  const double d_max2 = p.window_m * p.window_m;

  // Primary polar histogram; magnitude 1 at the robot, 0 at the window edge (a = 1, b = 1/d^2).
  std::array<double, kMaxSectors> h{};
  // Turning circles at the current speed (VFH+ masking); the robot frame heading is 0.
  const double v =
      std::max(0.0, state.last_step_ns < 0 ? input.linear_mps : state.last_command.linear_mps);
  const double turn_radius_m = std::isfinite(v) ? v / input.limits.max_angular_radps : 0.0;
  const geometry::Vec2 left_centre{0.0, turn_radius_m};
  const geometry::Vec2 right_centre{0.0, -turn_radius_m};
  double limit_left = geometry::kPi;
  double limit_right = -geometry::kPi;
  for (const ObstaclePoint& o : perception.obstacles()) {
    if (o.distance_m >= p.window_m) continue;
    const double m = 1.0 - o.distance_m * o.distance_m / d_max2;
    if (o.reading < diag.point_danger.size()) diag.point_danger[o.reading] = static_cast<float>(m);
    diag.max_danger = std::max(diag.max_danger, m);
    const double gamma =
        o.distance_m > enlarge_m ? std::asin(enlarge_m / o.distance_m) : geometry::kPi / 2.0;
    const int k_lo = sec.index(heading_rad + o.angle_rad - gamma);
    const int span = static_cast<int>(std::ceil(2.0 * gamma / sec.width_rad)) + 1;
    // Max, not sum: raw points instead of certainty-grid cells, so the histogram does not
    // depend on how densely a sensor samples one obstacle (16 sonars or 180 beams).
    for (int j = 0; j < std::min(span, sec.n); ++j) {
      double& hk = h[sec.wrap(k_lo + j)];
      hk = std::max(hk, m);
    }

    if (o.angle_rad > 0.0 && (o.position_m - left_centre).norm() < turn_radius_m + enlarge_m) {
      limit_left = std::min(limit_left, o.angle_rad);
    }
    if (o.angle_rad < 0.0 && (o.position_m - right_centre).norm() < turn_radius_m + enlarge_m) {
      limit_right = std::max(limit_right, o.angle_rad);
    }
  }

  // Binary histogram with hysteresis, then the masked histogram (1 = blocked).
  std::array<std::uint8_t, kMaxSectors> blocked{};
  bool any_free = false;
  bool any_blocked = false;
  for (int k = 0; k < sec.n; ++k) {
    std::uint8_t& b = state.binary[static_cast<std::size_t>(k)];
    if (h[k] > p.threshold_high) b = 1;
    if (h[k] < p.threshold_low) b = 0;
    const double c = geometry::angle_diff(sec.centre(k), heading_rad);  // robot frame
    blocked[k] = (b != 0 || c > limit_left || c < limit_right) ? 1 : 0;
    any_free = any_free || blocked[k] == 0;
    any_blocked = any_blocked || blocked[k] != 0;
  }

  const double target_rad = geometry::normalize_angle(heading_rad + perception.goal_angle_rad);
  const int k_target = sec.index(target_rad);
  const int k_heading = sec.index(heading_rad);
  if (state.last_step_ns < 0) state.previous_direction_rad = heading_rad;
  const int k_previous = sec.index(state.previous_direction_rad);
  PlanResult r;
  if (!any_free) {
    // Surrounded: stop and turn towards the goal until a valley opens.
    r.request.steering = perception.goal_angle_rad >= 0.0 ? 1.0 : -1.0;
    r.request.speed_fraction = 0.0;
    r.mode = PlannerMode::kAvoiding;
    return r;
  }

  Candidate best{k_target, target_rad};
  double best_cost = 1e300;
  auto consider = [&](int k, double direction_rad) {
    const double cost = p.mu_target * sec.distance(k, k_target) +
                        p.mu_heading * sec.distance(k, k_heading) +
                        p.mu_previous * sec.distance(k, k_previous);
    if (cost < best_cost) {
      best_cost = cost;
      best = {k, direction_rad};
    }
  };
  if (!any_blocked) {
    consider(k_target, target_rad);
  } else {
    // Walk the circle once from a blocked sector, so every valley is seen whole.
    int start = 0;
    while (blocked[start] == 0) ++start;
    int k = 0;
    while (k < sec.n) {
      const int first = sec.wrap(start + k);
      if (blocked[first] != 0) {
        ++k;
        continue;
      }
      int width = 0;
      while (k + width < sec.n && blocked[sec.wrap(start + k + width)] == 0) ++width;
      const int last = first + width - 1;  // may exceed n; wrapped below
      bool target_inside = false;
      for (int j = 0; j < width; ++j) target_inside |= sec.wrap(first + j) == k_target;
      if (width >= p.wide_valley_sectors) {
        const int half = p.wide_valley_sectors / 2;
        consider(sec.wrap(first + half), sec.centre(sec.wrap(first + half)));
        consider(sec.wrap(last - half), sec.centre(sec.wrap(last - half)));
        if (target_inside) consider(k_target, target_rad);
      } else {
        const int mid = sec.wrap(first + width / 2);
        consider(mid, sec.centre(mid));
      }
      k += width;
    }
  }

  state.previous_direction_rad = best.direction_rad;  // world frame
  const double turn_rad = geometry::angle_diff(best.direction_rad, heading_rad);
  r.request.steering = heading_to_steering(turn_rad, config().command);
  const double density = std::min(h[best.sector], p.speed_density);
  r.request.speed_fraction = (1.0 - density / p.speed_density) * std::max(0.0, std::cos(turn_rad));
  r.mode = any_blocked ? PlannerMode::kAvoiding : PlannerMode::kGoalSeeking;
  diag.goal_danger = blocked[k_target] != 0 ? 1.0 : 0.0;
  diag.goal_attention = 1.0;
  return r;
}

}  // namespace fuzzynav::core
