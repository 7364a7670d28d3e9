#include "server/transport/robot_share.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

namespace fuzzynav::server::transport {

RobotShare RobotShare::listed(std::vector<std::string> ids) {
  std::sort(ids.begin(), ids.end());
  if (ids.empty() || ids.front().empty() ||
      std::adjacent_find(ids.begin(), ids.end()) != ids.end()) {
    throw std::invalid_argument("robot share: the list needs distinct, non-empty robot ids");
  }
  RobotShare s;
  s.kind_ = Kind::kListed;
  s.ids_ = std::move(ids);
  return s;
}

RobotShare RobotShare::shard(std::uint32_t count, std::uint32_t index) {
  if (count == 0 || index >= count) {
    throw std::invalid_argument("robot share: shard index " + std::to_string(index) + " of " +
                                std::to_string(count) + " shards");
  }
  RobotShare s;
  s.kind_ = count == 1 ? Kind::kEvery : Kind::kShard;
  s.count_ = count;
  s.index_ = index;
  return s;
}

bool RobotShare::serves(std::string_view robot_id) const noexcept {
  switch (kind_) {
    case Kind::kEvery:
      return true;
    case Kind::kListed:
      return std::binary_search(ids_.begin(), ids_.end(), robot_id, std::less<>());
    case Kind::kShard:
      return fnv1a_32(robot_id) % count_ == index_;
  }
  return false;
}

std::string RobotShare::describe() const {
  switch (kind_) {
    case Kind::kEvery:
      return "every robot";
    case Kind::kListed: {
      std::string out = ids_.size() == 1 ? "robot" : "robots";
      const char* sep = " ";
      for (const std::string& id : ids_) {
        out += sep + id;
        sep = ", ";
      }
      return out;
    }
    case Kind::kShard:
      return "shard " + std::to_string(index_) + " of " + std::to_string(count_) +
             " (FNV-1a 32 of the robot id mod " + std::to_string(count_) + ")";
  }
  return {};
}

}  // namespace fuzzynav::server::transport
