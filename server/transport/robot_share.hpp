#pragma once
// Which robots of a fleet this daemon serves, when the fleet is split among daemons (robots.serve,
// robots.shard; server/README "Fleets"): every robot (the default), the robots of an explicit
// list, or the robots whose id hashes to this daemon's shard. The Inbox asks serves() for every
// sample before the robot gets a slot, so a robot of another share takes no table slot and gets
// no command and no status from this daemon. serves() neither allocates nor locks.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fuzzynav::server::transport {

// The shard hash: 32-bit FNV-1a over the id's bytes (offset basis 2166136261, prime 16777619,
// each byte XORed in before the multiply, arithmetic mod 2^32). It is defined on the bytes
// alone, so every machine, compiler and DDS backend puts a robot in the same shard.
[[nodiscard]] constexpr std::uint32_t fnv1a_32(std::string_view bytes) noexcept {
  std::uint32_t h = 2166136261U;
  for (const char c : bytes) {
    h = (h ^ static_cast<unsigned char>(c)) * 16777619U;
  }
  return h;
}

class RobotShare {
 public:
  RobotShare() = default;  // every robot
  // The robots named in `ids` (non-empty, distinct ids).
  [[nodiscard]] static RobotShare listed(std::vector<std::string> ids);
  // The robots with fnv1a_32(id) % count == index; count >= 1, index < count (else
  // std::invalid_argument). One shard of one serves every robot.
  [[nodiscard]] static RobotShare shard(std::uint32_t count, std::uint32_t index);

  [[nodiscard]] bool serves(std::string_view robot_id) const noexcept;
  [[nodiscard]] bool every_robot() const noexcept { return kind_ == Kind::kEvery; }
  // For logs: "every robot", "robots r1, r2", "shard 1 of 3 (FNV-1a 32 of the robot id mod 3)".
  [[nodiscard]] std::string describe() const;

  friend bool operator==(const RobotShare&, const RobotShare&) = default;

 private:
  enum class Kind : std::uint8_t { kEvery, kListed, kShard };
  Kind kind_ = Kind::kEvery;
  std::vector<std::string> ids_;  // kListed: sorted, for a binary search
  std::uint32_t count_ = 1;       // kShard
  std::uint32_t index_ = 0;
};

}  // namespace fuzzynav::server::transport
