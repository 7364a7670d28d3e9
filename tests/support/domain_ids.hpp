#pragma once
// DDS domain ids of the tests, handed out here and nowhere else: each test file owns a block,
// the blocks are checked disjoint at compile time, so tests running side by side (ctest -j)
// never share a domain. fuzzynav-sim without a config uses domain 0 (held by a ctest
// resource lock instead); fuzzynav-bench picks 100..229 from its pid and is not run by ctest.
#include <array>
#include <cstddef>

namespace fuzzynav::testing::domains {

struct Block {
  int first;
  int count;
  [[nodiscard]] constexpr int operator[](int i) const { return first + i; }
};

// tests/security/operator_binding_test.cpp: one per pairing of daemon and clients.
inline constexpr Block kOperatorBinding{30, 6};
inline constexpr Block kTransportLoopback{151, 3};
inline constexpr Block kDaemon{161, 12};
inline constexpr Block kClosedLoop{140, 5};
inline constexpr Block kEventMode{175, 1};
inline constexpr Block kRobotChurn{176, 1};
inline constexpr Block kFaultInjection{177, 4};
// tests/record/daemon_record_e2e.sh (a shell script: it repeats these numbers).
inline constexpr Block kDaemonRecording{181, 2};
inline constexpr Block kRos2Profile{184, 4};        // one per pairing
inline constexpr Block kRos2ClosedLoop{188, 2};     // the same-vendor daemon/sim pairings
inline constexpr Block kRos2Wire{192, 1};           // tests/ros2_wire/ros2_wire_e2e.sh
inline constexpr Block kVizLive{193, 1};            // tests/viz_live/viz_live_e2e.sh
inline constexpr Block kSecurityTransport{196, 1};  // several binaries: a ctest resource lock
inline constexpr Block kSecurityEpisode{197, 1};
inline constexpr Block kTransportInterop{200, 8};  // two per pairing
inline constexpr Block kLiveliness{210, 4};
inline constexpr Block kWireConformance{220, 1};
inline constexpr Block kWireConformanceRos2{221, 1};
inline constexpr Block kInteropViewer{222, 4};  // one per pairing
// 214: tests/failover/hot_standby_failover.sh as ctest hot_standby_failover (a shell script: it
// repeats the number); 215, 216: the goal acknowledgement tests of
// tests/integration/daemon_test.cpp; 217: the script's default, for benchmark runs by hand.
inline constexpr Block kHotStandby{214, 4};
// 20: tests/failover/fleet_shards.sh as ctest fleet_shards_failover (a shell script: it repeats
// the number); 25: the script's default, for benchmark runs by hand; 21-24 spare.
inline constexpr Block kFleetShards{20, 6};
// Shell scripts too (they repeat the numbers): tests/failover/netns_hosts.sh as ctest
// netns_hosts_failover, one domain per pairing from 10; tests/discovery_server/
// discovery_server.sh as ctest discovery_server on 16.
inline constexpr Block kNetnsHosts{10, 6};
inline constexpr Block kDiscoveryServer{16, 4};
inline constexpr Block kCycloneConfig{229, 1};
inline constexpr Block kOversizedScan{230, 2};  // one per daemon backend

namespace detail {
inline constexpr std::array kBlocks = {
    kTransportLoopback, kDaemon,           kClosedLoop,          kEventMode,
    kRobotChurn,        kFaultInjection,   kDaemonRecording,     kSecurityTransport,
    kSecurityEpisode,   kTransportInterop, kLiveliness,          kWireConformance,
    kCycloneConfig,     kOversizedScan,    kRos2Profile,         kRos2ClosedLoop,
    kRos2Wire,          kVizLive,          kWireConformanceRos2, kInteropViewer,
    kHotStandby,        kOperatorBinding,  kFleetShards,         kNetnsHosts,
    kDiscoveryServer};
constexpr bool disjoint() {
  for (std::size_t i = 0; i < kBlocks.size(); ++i) {
    if (kBlocks[i].first < 1 || kBlocks[i].first + kBlocks[i].count > 232) {
      return false;
    }
    for (std::size_t j = i + 1; j < kBlocks.size(); ++j) {
      const Block& a = kBlocks[i];
      const Block& b = kBlocks[j];
      if (a.first < b.first + b.count && b.first < a.first + a.count) {
        return false;
      }
    }
  }
  return true;
}
}  // namespace detail
static_assert(detail::disjoint(), "two test files share a DDS domain id");

}  // namespace fuzzynav::testing::domains
