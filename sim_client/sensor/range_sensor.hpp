#pragma once
// Range sensors of the simulated robot: sonar rings (cones) and narrow-beam, lidar-like rings.
// A reading is the exact distance from the sensor's mount to the nearest obstacle point inside
// its cone (or along its beam), then Gaussian noise and random dropouts, both seeded. Moving
// obstacles, when given, are seen where they are at the time they were last placed
// (MovingObstacles::set_time): the episode places them at the sensing time.
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "core/planner/planner.hpp"
#include "sim_client/world/moving_obstacles.hpp"
#include "sim_client/world/obstacle_map.hpp"

namespace fuzzynav::sim {

struct SensorSpec {
  double bearing_rad = 0.0;  // axis relative to the robot heading
  double mount_x_m = 0.0;    // robot frame
  double mount_y_m = 0.0;
};

struct SensorNoise {
  double range_stddev_m = 0.0;         // constant part of the range noise
  double range_stddev_fraction = 0.0;  // part proportional to the true range
  double dropout_probability = 0.0;    // reading flagged invalid (no echo)
};

struct SensorLayout {
  std::string name;  // e.g. "ring16", "lidar72"
  std::vector<SensorSpec> sensors;
  double cone_width_rad = 0.0;  // full opening, same for all; 0 = narrow beam
  double min_range_m = 0.1;
  double max_range_m = 5.0;
  SensorNoise noise;
};

// Throws std::invalid_argument when the layout cannot be simulated (no sensors, more than
// core::kMaxReadings, cone width outside [0, pi), ranges not 0 <= min < max).
void validate(const SensorLayout& layout);

// N beams evenly over fov_rad, centred on the heading, mounted at the robot's centre.
SensorLayout make_beam_ring(std::string name, std::size_t beams, double fov_rad);

class RangeSensor {
 public:
  RangeSensor(SensorLayout layout, std::uint64_t seed);

  // One sweep at `pose`; writes layout().sensors.size() readings into `out` (which must be
  // that large). Allocation-free after the first call.
  void sense(const ObstacleMap& map, const core::Pose2D& pose, std::span<core::RangeReading> out) {
    sense(map, nullptr, pose, out);
  }
  // The same with moving obstacles (nullptr: none) at their current positions.
  void sense(const ObstacleMap& map, const MovingObstacles* movers, const core::Pose2D& pose,
             std::span<core::RangeReading> out);

  // The noise-free range of sensor i at pose (used by sense and by tests).
  [[nodiscard]] double true_range(const ObstacleMap& map, const core::Pose2D& pose, std::size_t i) {
    return true_range(map, nullptr, pose, i);
  }
  [[nodiscard]] double true_range(const ObstacleMap& map, const MovingObstacles* movers,
                                  const core::Pose2D& pose, std::size_t i);

  [[nodiscard]] const SensorLayout& layout() const { return layout_; }

 private:
  void gather(const ObstacleMap& map, const core::Pose2D& pose);
  [[nodiscard]] double cast(const ObstacleMap& map, const MovingObstacles* movers,
                            const core::Pose2D& pose, std::size_t i) const;

  SensorLayout layout_;
  double mount_reach_m_ = 0.0;  // farthest mount from the robot's centre
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<ObstacleMap::Candidate> candidates_;
};

}  // namespace fuzzynav::sim
