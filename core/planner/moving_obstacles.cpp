#include "core/planner/moving_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fuzzynav::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCheckStepS = 0.1;  // the speed check samples the horizon this often
// A sonar return counts as landing in free space when 80 % of its arc does (a still
// obstacle at the cone's edge gives the same range as a moving one on its axis).
constexpr double kArcNotFreeShare = 0.2;  // at most this share of its samples not free
// A track moves only when its centre got at least this far from where it was a second ago,
// as a fraction of the way it travelled meanwhile.
constexpr double kStraightness = 0.5;

double seconds_between(std::int64_t later_ns, std::int64_t earlier_ns) noexcept {
  return (static_cast<double>(later_ns) - static_cast<double>(earlier_ns)) * 1e-9;
}

// The cell is free and no remembered obstacle is next to it.
bool in_free_space(const ObstacleMemory& memory, const geometry::Vec2& w) noexcept {
  const CellIndex at = memory.cell_of(w.x(), w.y());
  if (!(memory.raw(at) < 0)) return false;
  for (int dj = -1; dj <= 1; ++dj) {
    for (int di = -1; di <= 1; ++di) {
      if (memory.occupied(CellIndex{at.i + di, at.j + dj})) return false;
    }
  }
  return true;
}

// A return could have come from a still surface unless every place it may have come from is
// free: a beam's end point, or for a sonar cone its whole arc at the range (a still obstacle at
// the cone's edge gives the same range as a moving one on its axis).
bool arc_in_free_space(const ObstacleMemory& memory, const geometry::Pose& pose,
                       const ObstaclePoint& o) noexcept {
  if (o.half_cone_rad <= 0.0) {
    return in_free_space(memory, geometry::robot_to_world(pose, o.position_m));
  }
  const int samples = std::clamp(
      1 + static_cast<int>(std::ceil(2.0 * o.half_cone_rad * o.range_m / memory.resolution_m())), 3,
      31);
  int bad = 0;
  for (int k = 0; k < samples; ++k) {
    const double off = -o.half_cone_rad + 2.0 * o.half_cone_rad * k / (samples - 1);
    const geometry::Vec2 q = geometry::reading_point(o.mount_m, o.bearing_rad + off, o.range_m);
    if (!in_free_space(memory, geometry::robot_to_world(pose, q))) ++bad;
  }
  return bad <= static_cast<int>(kArcNotFreeShare * samples + 1e-9);
}

}  // namespace

void MovingObstacles::reset() noexcept {
  tracks_.fill(Track{});
  objects_ = 0;
  candidates_ = 0;
  moving_points_count_ = 0;
  started_ = false;
}

bool MovingObstacles::moves(const Track& t, const MovingParams& params) const noexcept {
  return t.live && t.hits >= kConfirmHits && t.straight &&
         t.velocity_mps.norm() >= params.min_speed_mps;
}

std::size_t MovingObstacles::moving_count(const MovingParams& params) const noexcept {
  return static_cast<std::size_t>(std::count_if(tracks_.begin(), tracks_.end(),
                                                [&](const Track& t) { return moves(t, params); }));
}

void MovingObstacles::update(const Perception& perception, const geometry::Pose& pose,
                             const ObstacleMemory& memory, std::int64_t now_ns,
                             const MovingParams& params, std::span<std::uint8_t> moving) noexcept {
  std::fill(moving.begin(), moving.end(), std::uint8_t{0});
  objects_ = 0;
  candidates_ = 0;
  moving_points_count_ = 0;
  if (!started_ || seconds_between(now_ns, last_ns_) < 0.0 ||
      seconds_between(now_ns, last_ns_) > 1.0) {
    reset();
    epoch_ns_ = now_ns;
  }
  started_ = true;
  last_ns_ = now_ns;
  for (Track& t : tracks_) {
    if (t.live && !(seconds_between(now_ns, t.seen_ns) <= params.track_timeout_s)) t = Track{};
  }
  if (!memory.initialised()) return;
  const double now_s = seconds_between(now_ns, epoch_ns_);

  // Candidates, grouped into objects.
  for (std::size_t i = 0; i < perception.point_count; ++i) {
    const ObstaclePoint& o = perception.points[i];
    if (o.reading >= kMaxReadings) continue;  // memory or predicted points
    const geometry::Vec2 w = geometry::robot_to_world(pose, o.position_m);
    bool candidate = false;
    for (const Track& t : tracks_) {  // near a moving thing followed: part of it
      if (!moves(t, params)) continue;
      const geometry::Vec2 predicted =
          t.last_centre() + t.velocity_mps * seconds_between(now_ns, t.seen_ns);
      if ((w - predicted).norm() <= params.cluster_m) {
        candidate = true;
        break;
      }
    }
    if (!candidate && !arc_in_free_space(memory, pose, o)) continue;
    int best = -1;
    double best_d = params.cluster_m;
    for (std::size_t k = 0; k < objects_; ++k) {
      const double d = (w - object_sum_[k] / object_count_[k]).norm();
      if (d <= best_d) {
        best_d = d;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) {
      if (objects_ == kMaxObjects) continue;
      best = static_cast<int>(objects_++);
      object_sum_[static_cast<std::size_t>(best)] = {0.0, 0.0};
      object_count_[static_cast<std::size_t>(best)] = 0;
    }
    object_sum_[static_cast<std::size_t>(best)] += w;
    ++object_count_[static_cast<std::size_t>(best)];
    candidate_[candidates_] = w;
    candidate_object_[candidates_] = static_cast<std::uint8_t>(best);
    candidate_reading_[candidates_] = o.reading;
    candidate_spread_[candidates_] = o.range_m * std::sin(o.half_cone_rad);
    ++candidates_;
  }

  // Objects continue tracks (each track at most once per step) or start new ones.
  std::array<bool, kMaxTracks> taken{};
  for (std::size_t k = 0; k < objects_; ++k) {
    const geometry::Vec2 centre = object_sum_[k] / object_count_[k];
    int best = -1;
    double best_d = params.gate_m;
    for (std::size_t j = 0; j < kMaxTracks; ++j) {
      const Track& t = tracks_[j];
      if (!t.live || taken[j]) continue;
      const geometry::Vec2 predicted =
          t.last_centre() + t.velocity_mps * seconds_between(now_ns, t.seen_ns);
      const double d = (centre - predicted).norm();
      if (d <= best_d) {
        best_d = d;
        best = static_cast<int>(j);
      }
    }
    if (best < 0) {
      const auto free_slot =
          std::find_if(tracks_.begin(), tracks_.end(), [](const Track& t) { return !t.live; });
      if (free_slot != tracks_.end()) {
        *free_slot = Track{};
        free_slot->live = true;
        best = static_cast<int>(free_slot - tracks_.begin());
      }
    }
    object_track_[k] = best;
    if (best < 0) continue;
    Track& t = tracks_[static_cast<std::size_t>(best)];
    taken[static_cast<std::size_t>(best)] = true;
    t.t_s[t.head] = now_s;
    t.centre_m[t.head] = centre;
    t.head = static_cast<std::uint8_t>((t.head + 1) % kHistory);
    t.count = static_cast<std::uint8_t>(std::min<std::size_t>(t.count + 1U, kHistory));
    t.seen_ns = now_ns;
    ++t.hits;
    // Least-squares velocity over the recent centres.
    double st = 0.0;
    geometry::Vec2 sc{0.0, 0.0};
    std::size_t m = 0;
    for (std::size_t i = 0; i < t.count; ++i) {
      const std::size_t slot = (t.head + kHistory - 1 - i) % kHistory;
      if (now_s - t.t_s[slot] > kHistorySpanS) break;
      st += t.t_s[slot];
      sc += t.centre_m[slot];
      ++m;
    }
    t.velocity_mps = {0.0, 0.0};
    if (m < 3) continue;
    const double mean_t = st / static_cast<double>(m);
    const geometry::Vec2 mean_c = sc / static_cast<double>(m);
    double stt = 0.0;
    geometry::Vec2 stc{0.0, 0.0};
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t slot = (t.head + kHistory - 1 - i) % kHistory;
      const double dt = t.t_s[slot] - mean_t;
      stt += dt * dt;
      stc += dt * (t.centre_m[slot] - mean_c);
    }
    if (stt > 1e-6) t.velocity_mps = stc / stt;
    // A thing that moves goes somewhere: its centres go on in one direction. The centre of a
    // still surface's returns jitters to and fro (sonar arcs, beams crossing edges).
    double travelled = 0.0;
    geometry::Vec2 first{0.0, 0.0};
    for (std::size_t i = 0; i + 1 < m; ++i) {
      const std::size_t a = (t.head + kHistory - 1 - i) % kHistory;
      const std::size_t b = (t.head + kHistory - 2 - i) % kHistory;
      travelled += (t.centre_m[a] - t.centre_m[b]).norm();
      first = t.centre_m[b];
    }
    t.straight =
        !(travelled > 0.0) || (t.last_centre() - first).norm() >= kStraightness * travelled;
  }
  for (std::size_t c = 0; c < candidates_; ++c) {
    const int t = object_track_[candidate_object_[c]];
    if (t < 0 || !moves(tracks_[static_cast<std::size_t>(t)], params)) continue;
    if (candidate_reading_[c] < moving.size()) moving[candidate_reading_[c]] = 1;
    moving_points_[moving_points_count_++] = MovingPoint{
        candidate_[c], tracks_[static_cast<std::size_t>(t)].velocity_mps, candidate_spread_[c]};
  }
}

std::size_t MovingObstacles::append_predicted(Perception& perception, const geometry::Pose& pose,
                                              double radius_m,
                                              const MovingParams& params) const noexcept {
  if (!(params.horizon_s > 0.0) || params.predicted_steps <= 0) return 0;
  std::size_t added = 0;
  for (std::size_t c = 0; c < moving_points_count_; ++c) {
    const MovingPoint& mp = moving_points_[c];
    for (int s = 1; s <= params.predicted_steps; ++s) {
      if (perception.point_count == perception.points.size()) return added;
      const double ahead_s = params.horizon_s * s / params.predicted_steps;
      const geometry::Vec2 q = geometry::world_to_robot(pose, mp.at_m + mp.velocity_mps * ahead_s);
      perception.points[perception.point_count++] = added_point(q, radius_m, 0.0, kPredictedPoint);
      ++added;
    }
  }
  return added;
}

Command MovingObstacles::avoid(const geometry::Pose& pose, const Command& planned,
                               const Command& reference, double dt_s, const RobotLimits& limits,
                               const Perception& perception, std::span<const std::uint8_t> moving,
                               const MovingParams& params) const noexcept {
  if (!(params.horizon_s > 0.0) || moving_points_count_ == 0) return planned;
  // The still scan points the disc could reach within kStillHorizonS (world frame).
  std::array<geometry::Vec2, kMaxReadings> still;
  std::size_t stills = 0;
  const double still_reach = limits.max_linear_mps * kStillHorizonS + limits.radius_m + 0.2;
  for (std::size_t i = 0; i < perception.point_count && stills < still.size(); ++i) {
    const ObstaclePoint& o = perception.points[i];
    if (o.reading == kPredictedPoint || o.distance_m > still_reach) continue;
    if (o.reading < moving.size() && moving[o.reading] != 0) continue;
    still[stills++] = geometry::robot_to_world(pose, o.position_m);
  }
  const double v_max = limits.max_linear_mps;
  const double w_max = limits.max_angular_radps;
  const double v_plan = std::clamp(planned.linear_mps, 0.0, v_max);
  // A car keeps the planned curvature (its turn rate follows the speed); a differential robot
  // may also turn harder either way, and back away (reverse_fraction > 0).
  const bool car = limits.drive == DriveType::kAckermann;
  const double v_back = car ? 0.0 : std::clamp(params.reverse_fraction, 0.0, 1.0) * v_max;
  const std::array<double, 8> speeds{v_plan, 0.75 * v_plan, 0.5 * v_plan,  0.25 * v_plan,
                                     0.0,    v_max,         -0.5 * v_back, -v_back};
  const std::size_t speed_options = v_back > 0.0 ? speeds.size() : speeds.size() - 2;
  const double curvature = v_plan > 1e-9 ? planned.angular_radps / v_plan : 0.0;
  const std::array<double, 5> turns{planned.angular_radps, planned.angular_radps - 0.5 * w_max,
                                    planned.angular_radps + 0.5 * w_max, -w_max, w_max};
  const std::size_t turn_options = car ? 1 : turns.size();
  const double dv = limits.max_linear_accel_mps2 * kCheckStepS;
  const double dw = limits.max_angular_accel_radps2 * kCheckStepS;
  const double reach_moving = limits.radius_m + params.margin_m;
  const double reach_still2 = limits.radius_m * limits.radius_m;
  // Backing away drives where no governor looks: it keeps kReverseStillMarginM from still points.
  const double reverse_reach = limits.radius_m + kReverseStillMarginM;
  const double reach_still2_reverse = reverse_reach * reverse_reach;
  const double v_ref = std::clamp(reference.linear_mps, -v_back, v_max);
  const double w_ref = std::clamp(reference.angular_radps, -w_max, w_max);

  // Nothing moving can come within reach over the horizon: the planned command stands.
  bool relevant = false;
  for (std::size_t c = 0; c < moving_points_count_ && !relevant; ++c) {
    const MovingPoint& mp = moving_points_[c];
    const double closing = (mp.velocity_mps.norm() + v_max) * params.horizon_s + reach_moving;
    relevant = (mp.at_m - pose.position_m).squaredNorm() < closing * closing;
  }
  if (!relevant) return planned;

  // The candidates, nearest the planned first (a stable order: the first of equals wins).
  struct Option {
    double v;
    double w;
    double cost;
  };
  std::array<Option, speeds.size() * turns.size()> options{};
  std::size_t count = 0;
  for (std::size_t s = 0; s < speed_options; ++s) {
    const double v_target = speeds[s];
    for (std::size_t turn = 0; turn < turn_options; ++turn) {
      const double w_target = std::clamp(car ? curvature * v_target : turns[turn], -w_max, w_max);
      // Backing away comes after every forward option and the stop (each costs at most 3).
      const double cost = std::abs(w_target - planned.angular_radps) / w_max +
                          std::abs(v_target - v_plan) / v_max + (v_target < 0.0 ? 3.0 : 0.0);
      std::size_t at = count++;
      while (at > 0 && options[at - 1].cost > cost) {
        options[at] = options[at - 1];
        --at;
      }
      options[at] = Option{v_target, w_target, cost};
    }
  }

  // The least gap (squared distance less the squared reach; negative: contact) of the disc
  // driven from the reference towards (v_target, w_target) within the limits, to the moving
  // objects' predicted points over the horizon and to the still points within kStillHorizonS.
  // `until_contact`: stop at the first contact (only whether it is clear matters).
  const auto least_gap2 = [&](double v_target, double w_target, bool until_contact) {
    double x = pose.position_m.x();
    double y = pose.position_m.y();
    double th = pose.heading_rad;
    double v = v_ref;
    double w = w_ref;
    double gap2 = kInf;
    for (double t = kCheckStepS; t <= params.horizon_s + 1e-9; t += kCheckStepS) {
      v = std::clamp(v_target, v - dv, v + dv);
      w = std::clamp(w_target, w - dw, w + dw);
      x += v * std::cos(th) * kCheckStepS;
      y += v * std::sin(th) * kCheckStepS;
      th += w * kCheckStepS;
      const geometry::Vec2 robot{x, y};
      for (std::size_t c = 0; c < moving_points_count_; ++c) {
        const MovingPoint& mp = moving_points_[c];
        const double reach = reach_moving + mp.spread_m;
        gap2 =
            std::min(gap2, (mp.at_m + mp.velocity_mps * t - robot).squaredNorm() - reach * reach);
      }
      if (t <= kStillHorizonS + 1e-9) {
        for (std::size_t k = 0; k < stills; ++k) {
          gap2 = std::min(gap2, (still[k] - robot).squaredNorm() -
                                    (v_target < 0.0 ? reach_still2_reverse : reach_still2));
        }
      }
      if (until_contact && gap2 < 0.0) break;
    }
    return gap2;
  };

  // The nearest clear one; when none is clear, the one that comes least near.
  double best_v = planned.linear_mps;
  double best_w = planned.angular_radps;
  bool found = false;
  for (std::size_t i = 0; i < count && !found; ++i) {
    if (least_gap2(options[i].v, options[i].w, true) >= 0.0) {
      best_v = options[i].v;
      best_w = options[i].w;
      found = true;
    }
  }
  double best_gap2 = -kInf;
  for (std::size_t i = 0; i < count && !found; ++i) {
    const double gap2 = least_gap2(options[i].v, options[i].w, false);
    if (gap2 > best_gap2) {
      best_gap2 = gap2;
      best_v = options[i].v;
      best_w = options[i].w;
    }
  }
  if (best_v == planned.linear_mps && best_w == planned.angular_radps) return planned;
  // The first step towards the chosen command, within the acceleration limits.
  const double step_s = std::max(dt_s, 0.0);
  Command out;
  out.linear_mps = std::clamp(std::clamp(best_v, v_ref - limits.max_linear_accel_mps2 * step_s,
                                         v_ref + limits.max_linear_accel_mps2 * step_s),
                              -v_back, v_max);
  out.angular_radps =
      car ? std::clamp(curvature * out.linear_mps, -w_max, w_max)
          : std::clamp(std::clamp(best_w, w_ref - limits.max_angular_accel_radps2 * step_s,
                                  w_ref + limits.max_angular_accel_radps2 * step_s),
                       -w_max, w_max);
  out.steering = car ? planned.steering : std::clamp(out.angular_radps / w_max, -1.0, 1.0);
  return out;
}

}  // namespace fuzzynav::core
