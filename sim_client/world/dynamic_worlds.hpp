#pragma once
// The generator of moving-obstacle worlds (`fuzzynav-sim worlds dynamic`), after DynaBARN:
// start and goal 20 m apart, 2-5 cylinders of radius 0.5 m, each on a closed smooth curve (a
// Catmull-Rom loop through 4-6 points around a jittered, tilted ellipse) that crosses the
// start-goal line twice, at a constant speed drawn from the difficulty's band, with a random
// phase; timeout 100 s. Every curve stays at least kClearOfEndsM from the start and the goal
// at all times, so nothing is ever spawned on the robot or parked on the goal.
//
// Deterministic: a world is a function of (difficulty, seed, index) and, over a static world,
// of that world's text. The numbers come from std::mt19937_64 (its output is fixed by the
// standard) through this file's own uniform mapping (std's distributions differ between
// standard libraries), and are written with 3 decimals; the checks run on those rounded values.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace fuzzynav::sim {

enum class Difficulty : std::uint8_t { kEasy, kMedium, kHard };

std::string_view to_string(Difficulty d) noexcept;
std::optional<Difficulty> parse_difficulty(std::string_view s) noexcept;

struct SpeedBand {
  double min_mps = 0.0;
  double max_mps = 0.0;
};
// easy 0.2-0.5, medium 0.5-1.0, hard 1.0-1.5 m/s.
SpeedBand speed_band(Difficulty d) noexcept;

inline constexpr double kMoverRadiusM = 0.5;
inline constexpr int kMinMovers = 2;
inline constexpr int kMaxMovers = 5;
inline constexpr double kCourseLengthM = 20.0;
inline constexpr double kDynamicTimeoutS = 100.0;
// Smallest distance between the start (and the goal) and any mover's surface, at any time.
inline constexpr double kClearOfEndsM = 1.5;

struct GeneratorRun {
  Difficulty difficulty = Difficulty::kEasy;
  std::uint64_t seed = 1;
  std::string command;  // the command line, written into each file's header
};

// World number `index` of the run, as world-file text. Throws std::runtime_error if no valid
// layout is found (does not happen with the built-in course).
std::string make_dynamic_world(const GeneratorRun& run, std::size_t index);

// Movers layered over a static world: its text is kept as it is (obstacles, start, goal, ...)
// and mover lines are appended, curves crossing its start-goal corridor; no mover starts
// inside a static obstacle (they may pass through them later: movers do not see the world).
// Throws WorldError for a bad base file, std::runtime_error when no valid layout is found.
std::string make_dynamic_over(const GeneratorRun& run, std::size_t index,
                              const std::string& base_text, const std::string& base_origin);

}  // namespace fuzzynav::sim
