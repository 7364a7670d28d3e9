#pragma once
// Moving obstacles for mode navigator. Returns that land where the memory has seen free space
// are grouped into objects and followed from step to step in the world frame; an object that
// moves
//   - is not marked in the memory (it leaves no wall behind, and the search does not route
//     round where it was);
//   - stands, for the fuzzy obstacle unit, also where it will be over the next moments
//     (predicted points): an approaching object is judged nearer, so more dangerous, than a
//     receding one, whose predicted points lie farther off than the points it has now;
//   - is checked against the robot's own motion over the next moments (avoid()): the command
//     is changed to the nearest one (slower, down to a stop, or turning harder) with which the
//     robot lets a crossing object pass instead of driving into its way, or (a differential
//     robot, when nothing forward nor a stop keeps clear) backs away from it.
//
// 1. Candidates: a scan point whose world cell the memory holds free (log-odds < 0) with no
//    remembered obstacle in the 3 x 3 cells around it (a still surface seen from a moving
//    robot lands on remembered obstacles or unknown cells; a thing that moved into space seen
//    empty does not; for a sonar cone 80 % of its arc at the range must be free), or one near
//    where a moving track is predicted to be.
// 2. Objects: candidates within cluster_m of an object's centre join it (a disc's visible arc).
// 3. Tracks: an object continues the track whose predicted centre is nearest within gate_m;
//    the velocity is the least-squares slope of the track's last kHistory centres (one per
//    step, at most kHistorySpanS old). A track unseen for track_timeout_s ends.
// 4. A track moves when it has at least kConfirmHits centres, its speed is at least
//    min_speed_mps, and its centres go on in one direction (the way from its oldest recent
//    centre to its newest is at least half the way travelled: a still surface's returns
//    jitter to and fro).
// Fixed storage, no allocation, deterministic; O(points x (tracks + objects)) per step.
#include <array>
#include <cstdint>
#include <span>

#include "core/planner/obstacle_memory.hpp"
#include "core/planner/perception.hpp"

namespace fuzzynav::core {

struct MovingParams {
  double horizon_s = 2.0;       // prediction and the speed check look this far ahead (0: off)
  int predicted_steps = 2;      // predicted points at horizon_s * i / steps, i = 1 .. steps
  double min_speed_mps = 0.15;  // slower objects are still
  double cluster_m = 0.6;       // a candidate this near an object's centre belongs to it
  double gate_m = 0.6;          // an object continues a track predicted this near
  double track_timeout_s = 0.5;
  double margin_m = 0.15;  // speed check: the disc keeps this much more from an object
  // Backing away (differential drive only): reverse options at up to this fraction of the
  // top speed, tried after every forward option and the stop. 0: never.
  double reverse_fraction = 1.0;
};

class MovingObstacles {
 public:
  static constexpr std::size_t kMaxTracks = 16;
  static constexpr std::size_t kMaxObjects = 32;
  static constexpr std::size_t kHistory = 8;
  static constexpr double kHistorySpanS = 1.0;
  static constexpr int kConfirmHits = 6;
  static constexpr double kStillHorizonS = 1.0;
  // Backing away (MovingParams::reverse_fraction) keeps this much more from still points than
  // a forward option: the braking governors look ahead only. Tuned on static BARN's tune set
  // (0 / 0.1 / 0.2 / 0.3 m: 95.5 / 95.8 / 97.2 / 97.5 % over seeds 1-3, collisions 2.5 / 1.1 /
  // 0 / 0 %), with no loss on the moving-obstacle tune set.
  static constexpr double kReverseStillMarginM = 0.3;

  struct Track {
    std::array<double, kHistory> t_s{};  // seconds since the tracker's epoch
    std::array<geometry::Vec2, kHistory> centre_m{};
    std::uint8_t count = 0;
    std::uint8_t head = 0;
    geometry::Vec2 velocity_mps{0.0, 0.0};
    std::int64_t seen_ns = 0;
    int hits = 0;
    bool live = false;
    bool straight = false;  // its recent centres go on in one direction

    const geometry::Vec2& last_centre() const noexcept {
      return centre_m[(head + kHistory - 1) % kHistory];
    }
  };

  void reset() noexcept;

  // One step: finds the candidates among perception's scan points (call it before memory
  // points are appended), follows the objects, and flags in `moving` (one per reading) the
  // readings whose return belongs to a moving object.
  void update(const Perception& perception, const geometry::Pose& pose,
              const ObstacleMemory& memory, std::int64_t now_ns, const MovingParams& params,
              std::span<std::uint8_t> moving) noexcept;

  // Appends the predicted points of the moving objects to perception (robot frame, reading
  // kPredictedPoint), as many as fit; returns how many.
  std::size_t append_predicted(Perception& perception, const geometry::Pose& pose, double radius_m,
                               const MovingParams& params) const noexcept;

  // The command to send instead of `planned` (the fuzzy planner's, after its governors) while
  // moving objects are followed: among commands near it (the planned speed, fractions of it,
  // a stop and full speed; the planned turn rate, half and full turn rate either way — a car
  // keeps the planned curvature), each driven from `reference` (the previous command) within
  // the acceleration limits, the one nearest the planned whose disc keeps margin_m (plus a
  // sonar point's spread across its cone) from every moving object's predicted points over
  // horizon_s and touches no still scan point within
  // kStillHorizonS; when none does, the one that comes least near them. The result is
  // the first step towards it (within the limits over dt_s); `planned` itself with no moving
  // object.
  [[nodiscard]] Command avoid(const geometry::Pose& pose, const Command& planned,
                              const Command& reference, double dt_s, const RobotLimits& limits,
                              const Perception& perception, std::span<const std::uint8_t> moving,
                              const MovingParams& params) const noexcept;

  [[nodiscard]] std::span<const Track> tracks() const noexcept { return tracks_; }
  [[nodiscard]] std::size_t moving_count(const MovingParams& params) const noexcept;
  [[nodiscard]] bool moves(const Track& t, const MovingParams& params) const noexcept;

 private:
  std::array<Track, kMaxTracks> tracks_{};
  std::array<geometry::Vec2, kMaxObjects> object_sum_{};
  std::array<int, kMaxObjects> object_count_{};
  std::array<int, kMaxObjects> object_track_{};  // -1: none
  std::size_t objects_ = 0;
  std::array<geometry::Vec2, kMaxReadings> candidate_{};  // world frame
  std::array<std::uint8_t, kMaxReadings> candidate_object_{};
  std::array<std::uint16_t, kMaxReadings> candidate_reading_{};
  // How far off its place a candidate may be: a sonar return from anywhere across its cone,
  // range * sin(half cone) to either side; 0 for a narrow beam.
  std::array<double, kMaxReadings> candidate_spread_{};
  std::size_t candidates_ = 0;
  // This step's candidates that belong to a moving object, with its velocity (derived at the
  // end of update(), so the prediction and the command check do not look the tracks up again).
  struct MovingPoint {
    geometry::Vec2 at_m;  // world frame
    geometry::Vec2 velocity_mps;
    double spread_m;
  };
  std::array<MovingPoint, kMaxReadings> moving_points_{};
  std::size_t moving_points_count_ = 0;
  std::int64_t epoch_ns_ = 0;
  std::int64_t last_ns_ = 0;
  bool started_ = false;
};

}  // namespace fuzzynav::core
