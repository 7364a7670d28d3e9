// fuzzynav-mcap-sample OUT.mcap: an MCAP file (ros2 profile) for the independent readers of
// tests/mcap_readers: six channels of ROS 2 types (Time, Header, Twist, PoseStamped and two
// LaserScan streams sharing one schema), the scans spanning many chunks. Every value follows
// from the cycle number by the formulas that tests/mcap_readers/check.mjs repeats.
//
// --kill-after-chunks K: once K chunks are on disk and the next chunk is being filled, prints
// what is on disk and SIGKILLs itself (a writer killed mid-stream). Otherwise prints what it
// wrote. Both print one JSON line on stdout. Not installed.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "server/record/mcap_writer.hpp"
#include "server/record/ros2_schemas.hpp"

namespace {

namespace ros2 = fuzzynav::record::ros2;
using fuzzynav::record::CdrWriter;
using fuzzynav::record::McapCompression;
using fuzzynav::record::McapOptions;
using fuzzynav::record::McapWriter;

constexpr std::uint64_t kStartNs = 1'700'000'000'000'000'000ULL;
constexpr std::uint64_t kCycleNs = 10'000'000ULL;  // 100 Hz

// rosbag2's QoS metadata for a reliable, volatile keep-last publisher.
constexpr const char* kQos =
    "- history: 1\n  depth: 10\n  reliability: 1\n  durability: 2\n"
    "  deadline:\n    sec: 0\n    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n"
    "  liveliness: 1\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n"
    "  avoid_ros_namespace_conventions: false\n";

struct Stream {
  std::uint16_t channel = 0;
  std::uint32_t period = 1;  // every period-th cycle
  std::uint32_t sequence = 0;
  std::uint64_t publish_lag_ns = 0;
};

// A scan's header and geometry: count beams from angle_min, increment apart.
ros2::LaserScan scan_geometry(ros2::Time stamp, const char* frame, float angle_min, float increment,
                              int count, float scan_time, float range_max) {
  ros2::LaserScan m;
  m.header = {stamp, frame};
  m.angle_min = angle_min;
  m.angle_increment = increment;
  m.angle_max = angle_min + static_cast<float>(count - 1) * increment;
  m.scan_time = scan_time;
  m.range_min = 0.05F;
  m.range_max = range_max;
  return m;
}

ros2::LaserScan scan_r1(std::uint32_t i, ros2::Time stamp) {
  auto m = scan_geometry(stamp, "r1/laser", -2.25F, 0.0625F, 72, 0.01F, 8.0F);
  for (std::uint32_t k = 0; k < 72; ++k) {
    m.ranges.push_back(0.5F + static_cast<float>((i * 7 + k) % 40) * 0.125F);
    m.intensities.push_back(static_cast<float>(k % 3));
  }
  return m;
}

ros2::LaserScan scan_r2(std::uint32_t i, ros2::Time stamp) {
  auto m = scan_geometry(stamp, "r2/sonar", -3.0F, 0.375F, 16, 0.05F, 5.0F);
  for (std::uint32_t k = 0; k < 16; ++k) {
    m.ranges.push_back(1.0F + static_cast<float>((i + 3 * k) % 16) * 0.25F);
  }
  return m;  // no intensities: an empty sequence
}

int run(int argc, char** argv) {
  CLI::App app{"Writes a sample MCAP file (ros2 profile) for the independent reader tests"};
  std::string out;
  std::uint32_t cycles = 500;
  std::size_t chunk_size = std::size_t{32} * 1024;
  std::string compression = "zstd";
  std::uint32_t kill_after = 0;
  app.add_option("OUT", out, "the MCAP file to write")->required();
  app.add_option("--cycles", cycles, "cycles of 10 ms to record")->check(CLI::Range(1U, 1000000U));
  app.add_option("--chunk-size", chunk_size, "chunk size in bytes (uncompressed)");
  app.add_option("--compression", compression, "zstd or none")
      ->check(CLI::IsMember({"zstd", "none"}));
  app.add_option("--kill-after-chunks", kill_after,
                 "SIGKILL itself once this many chunks are on disk and another is being filled");
  CLI11_PARSE(app, argc, argv);

  McapOptions options;
  options.chunk_size = chunk_size;
  options.compression = compression == "zstd" ? McapCompression::zstd : McapCompression::none;
  options.library = "fuzzynav-mcap-sample";
  McapWriter w;
  w.open(out, options);
  const McapWriter::Metadata qos{{"offered_qos_profiles", kQos}};
  auto schema = [&](const ros2::Schema& s) {
    return w.add_schema(s.name, ros2::Schema::kEncoding, s.text);
  };
  const auto time_s = schema(ros2::time_schema());
  const auto header_s = schema(ros2::header_schema());
  const auto twist_s = schema(ros2::twist_schema());
  const auto pose_s = schema(ros2::pose_stamped_schema());
  const auto scan_s = schema(ros2::laser_scan_schema());

  Stream clock{w.add_channel(time_s, "/clock", "cdr", qos), 1, 0, 0};
  Stream scan1{w.add_channel(scan_s, "/r1/scan", "cdr", qos), 1, 0, 1000};
  Stream cmd{w.add_channel(twist_s, "/r1/cmd_vel", "cdr", qos), 1, 0, 2000};
  Stream goal{w.add_channel(pose_s, "/r1/goal_pose", "cdr", qos), 25, 0, 3000};
  Stream status{w.add_channel(header_s, "/r1/status_header", "cdr", qos), 10, 0, 4000};
  Stream scan2{w.add_channel(scan_s, "/r2/scan", "cdr", qos), 2, 0, 5000};

  CdrWriter cdr;
  for (std::uint32_t i = 0; i < cycles; ++i) {
    const std::uint64_t t = kStartNs + i * kCycleNs;
    const ros2::Time stamp = ros2::time_from_ns(t);
    auto emit = [&](Stream& s, const auto& message) {
      if (i % s.period != 0) {
        return;
      }
      w.write(s.channel, s.sequence++, t, t - s.publish_lag_ns, ros2::encode(cdr, message));
    };
    emit(clock, stamp);
    emit(scan1, scan_r1(i, stamp));
    ros2::Twist twist;
    twist.linear.x = 0.25 * (i % 5);
    twist.angular.z = -1.0 + 0.25 * (i % 9);
    emit(cmd, twist);
    if (i % goal.period == 0) {
      const std::uint32_t j = i / goal.period;
      ros2::PoseStamped pose;
      pose.header.stamp = stamp;
      pose.header.frame_id = "map";
      for (std::uint32_t k = 0; k < j % 4; ++k) {
        pose.header.frame_id += "/g";
      }
      pose.pose.position = {0.5 * j, -0.25 * j, 0.0};
      pose.pose.orientation = {0.0, 0.0, 0.6, 0.8};
      emit(goal, pose);
    }
    emit(status, ros2::Header{stamp, "r1/base" + std::to_string(i)});
    emit(scan2, scan_r2(i, stamp));

    const auto st = w.statistics();
    if (kill_after > 0 && st.chunk_count >= kill_after && st.messages_on_disk < st.message_count) {
      std::printf("{\"messages_on_disk\": %llu, \"chunks\": %u, \"messages_written\": %llu}\n",
                  static_cast<unsigned long long>(st.messages_on_disk), st.chunk_count,
                  static_cast<unsigned long long>(st.message_count));
      std::fflush(stdout);
      std::raise(SIGKILL);
    }
  }
  w.close();
  const auto st = w.statistics();
  std::printf("{\"messages\": %llu, \"chunks\": %u, \"bytes\": %llu}\n",
              static_cast<unsigned long long>(st.message_count), st.chunk_count,
              static_cast<unsigned long long>(st.bytes_on_disk));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzzynav-mcap-sample: %s\n", e.what());
    return 1;
  }
}
