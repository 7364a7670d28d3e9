// fuzzynavd's recording path (issue 20): the control thread -> writer ring (ByteRing), the cycle
// frame, and the Recorder's files (rotation by size, age and configuration, the disk cap, the
// robots filter, errors).
#include "server/record/recorder.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <set>
#include <thread>
#include <vector>

#include "core/util/temp_folder.hpp"
#include "server/record/byte_ring.hpp"
#include "server/record/cycle_frame.hpp"
#include "server/record/mcap_reader.hpp"
#include "server/record/planner_cycle.hpp"

namespace fuzzynav::record {
namespace {

namespace fs = std::filesystem;

// A folder of the test's own, removed at the end.
class TempFolder {
 public:
  [[nodiscard]] fs::path path() const { return folder_.path(); }

 private:
  util::TempFolder folder_{"fuzzynav-recorder"};
};

std::vector<fs::path> recordings(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".mcap") {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ByteRing, FramesComeOutInOrderWithTheirBytes) {
  ByteRing ring(4096);
  EXPECT_EQ(ring.capacity(), 4096U);
  EXPECT_TRUE(ring.peek().empty());
  for (std::uint8_t k = 1; k <= 3; ++k) {
    std::uint8_t* p = ring.reserve(k * 10U);
    ASSERT_NE(p, nullptr);
    std::memset(p, k, k * 10U);
    ring.commit();
  }
  for (std::uint8_t k = 1; k <= 3; ++k) {
    const auto f = ring.peek();
    ASSERT_EQ(f.size(), k * 10U);
    EXPECT_TRUE(std::all_of(f.begin(), f.end(), [k](std::uint8_t b) { return b == k; }));
    ring.release();
  }
  EXPECT_TRUE(ring.peek().empty());
  EXPECT_EQ(ring.used(), 0U);
}

TEST(ByteRing, AFrameNeverWrapsAndAFullRingRefuses) {
  ByteRing ring(4096);
  EXPECT_EQ(ring.reserve(ring.max_payload() + 1), nullptr);  // never fits
  // 3 frames of 1,000 bytes (1,008 with the length): the 4th does not fit before the end and
  // the start is still in use.
  for (int k = 0; k < 3; ++k) {
    ASSERT_NE(ring.reserve(1000), nullptr);
    ring.commit();
  }
  ASSERT_NE(ring.reserve(1000), nullptr);  // 4 x 1,008 = 4,032 <= 4,096
  ring.commit();
  EXPECT_EQ(ring.reserve(1000), nullptr);  // full
  // Free the first two: the next frame goes to the start (a pad fills the last 64 bytes).
  for (int k = 0; k < 2; ++k) {
    ASSERT_FALSE(ring.peek().empty());
    ring.release();
  }
  std::uint8_t* p = ring.reserve(1500);
  ASSERT_NE(p, nullptr);
  std::memset(p, 0xab, 1500);
  ring.commit();
  EXPECT_EQ(ring.reserve(1000), nullptr);  // 2 frames + 1,512 + 64 of pad: no room for 1,008
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(ring.peek().size(), 1000U);
    ring.release();
  }
  const auto f = ring.peek();  // after the pad
  ASSERT_EQ(f.size(), 1500U);
  EXPECT_EQ(f[0], 0xab);
  EXPECT_EQ(f[1499], 0xab);
  ring.release();
  EXPECT_EQ(ring.used(), 0U);
}

// One producer and one consumer thread (TSan runs this): 200,000 frames of varying sizes,
// each filled with its sequence number, all received in order and intact; refused frames are
// retried, so every one arrives.
TEST(ByteRing, AProducerAndAConsumerThreadAgreeOnEveryFrame) {
  ByteRing ring(16384);
  constexpr std::uint32_t kFrames = 200'000;
  std::thread producer([&] {
    for (std::uint32_t seq = 0; seq < kFrames;) {
      const std::size_t size = 4 + (seq * 37U) % 900U;
      std::uint8_t* p = ring.reserve(size);
      if (p == nullptr) {
        std::this_thread::yield();
        continue;
      }
      std::memcpy(p, &seq, 4);
      std::memset(p + 4, static_cast<int>(seq & 0xffU), size - 4);
      ring.commit();
      ++seq;
    }
  });
  std::uint32_t expected = 0;
  std::uint32_t bad = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (expected < kFrames && std::chrono::steady_clock::now() < deadline) {
    const auto f = ring.peek();
    if (f.empty()) {
      std::this_thread::yield();
      continue;
    }
    std::uint32_t seq = 0;
    std::memcpy(&seq, f.data(), 4);
    const std::size_t size = 4 + (expected * 37U) % 900U;
    const bool intact = f.size() == size && seq == expected &&
                        std::all_of(f.begin() + 4, f.end(), [&](std::uint8_t b) {
                          return b == static_cast<std::uint8_t>(expected & 0xffU);
                        });
    bad += intact ? 0 : 1;
    ring.release();
    ++expected;
  }
  producer.join();
  EXPECT_EQ(expected, kFrames);
  EXPECT_EQ(bad, 0U);
}

CycleFrame frame_of(std::string_view robot, std::int64_t now_ns, std::uint32_t generation = 0) {
  CycleFrame f;
  f.head.now_ns = now_ns;
  f.head.config_generation = generation;
  f.head.planner_calls = kCallStep;
  f.head.robot_state = kRobotActive;
  f.head.set_robot_id(robot);
  f.head.pose = {1.0 + static_cast<double>(now_ns) * 1e-9, 2.0, 0.5};
  f.head.goal = {10.0, 0.0, 0.5, true};
  f.output.command = {0.3, 0.1, 0.2};
  f.head.sent = f.output.command;
  f.output.diag.point_count = 16;
  f.output.diag.point_danger[3] = 0.75F;
  return f;
}

std::vector<core::RangeReading> readings(std::size_t n) {
  std::vector<core::RangeReading> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    r[i].bearing_rad = static_cast<double>(i) * 0.39;
    r[i].range_m = 1.0 + static_cast<double>(i) * 0.1;
    r[i].max_range_m = 5.0;
    r[i].cone_width_rad = 0.26;
  }
  return r;
}

TEST(CycleFrame, RoundTripsThroughTheRingIntoAPlannerCycle) {
  ByteRing ring(1 << 16);
  CycleFrame f = frame_of("robot-7", 123'456'789);
  f.head.planner_calls = kCallReset | kCallNewGoal | kCallStep;
  f.head.dropped_before = 2;
  f.head.config_generation = 5;
  const auto r = readings(16);
  ASSERT_TRUE(push_cycle(ring, f, r));
  std::uint32_t generation = 0;
  const PlannerCycle c = PlannerCycle::from_frame(ring.peek(), 9, &generation);
  ring.release();
  EXPECT_EQ(generation, 5U);
  EXPECT_EQ(c.robot_id, "robot-7");
  EXPECT_EQ(c.now_ns, 123'456'789);
  EXPECT_EQ(c.cycle, 9U);
  ASSERT_EQ(c.readings.size(), 16U);
  EXPECT_EQ(c.readings[15].range_m, r[15].range_m);
  EXPECT_EQ(c.planner_calls, kCallReset | kCallNewGoal | kCallStep);
  EXPECT_EQ(c.dropped_before, 2U);
  EXPECT_EQ(c.output.diag.point_danger[3], 0.75F);
  // And through CDR.
  CdrWriter w;
  EXPECT_TRUE(bitwise_equal(decode_planner_cycle(encode(w, c)), c));
  // A frame whose size disagrees with its header is refused.
  std::vector<std::uint8_t> bytes(sizeof(CycleFrame) + 10, 0);
  EXPECT_THROW((void)PlannerCycle::from_frame(bytes, 0), std::invalid_argument);
}

TEST(CycleFrame, AnOversizedScanIsCutToTheReadingsAPlannerUses) {
  ByteRing ring(1 << 20);
  const auto r = readings(core::kMaxReadings + 40);
  ASSERT_TRUE(push_cycle(ring, frame_of("r", 1), r));
  const PlannerCycle c = PlannerCycle::from_frame(ring.peek(), 0);
  EXPECT_EQ(c.readings.size(), core::kMaxReadings);
}

RecorderOptions small_files(const fs::path& dir) {
  RecorderOptions o;
  o.directory = dir.string();
  o.max_file_bytes = 64 * 1024;
  o.chunk_bytes = 16 * 1024;
  o.max_total_bytes = 256 * 1024;
  o.queue_bytes = 1 << 20;
  o.flush_period_ns = 20'000'000;
  return o;
}

// Pushes `n` frames of robot `id`, retrying while the ring is full (the writer drains it).
void push_frames(Recorder& rec, std::string_view id, int n, std::int64_t t0_ns,
                 std::uint32_t generation = 0) {
  const auto r = readings(16);
  for (int i = 0; i < n; ++i) {
    const CycleFrame f = frame_of(id, t0_ns + i * 10'000'000LL, generation);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!push_cycle(rec.ring(), f, r) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
}

TEST(Recorder, RotatesBySizeAndDeletesTheOldestToStayUnderTheCap) {
  const TempFolder dir;
  const RecorderOptions o = small_files(dir.path());
  Recorder rec(o, {{"planner.yaml", "kind: fuzzy\n"}});
  push_frames(rec, "r1", 3000, 0);  // ~3,000 x 1.5 kB raw, compressed well below that
  rec.stop();
  const RecorderStats s = rec.stats();
  EXPECT_EQ(s.cycles_written, 3000U);
  EXPECT_EQ(s.cycles_lost, 0U);
  EXPECT_EQ(s.write_errors, 0U) << s.last_error;
  EXPECT_GE(s.files_opened, 3U);
  const auto files = recordings(dir.path());
  std::uint64_t total = 0;
  for (const auto& f : files) {
    total += fs::file_size(f);
    EXPECT_LE(fs::file_size(f), o.max_file_bytes + o.chunk_bytes + 4096) << f;
  }
  EXPECT_LE(total, o.max_total_bytes);
  EXPECT_EQ(files.size() + s.files_deleted, s.files_opened);
  // The files left are the newest, complete, each with the configuration, and their cycles
  // are the last ones pushed, in order.
  std::vector<std::int64_t> stamps;
  for (const auto& f : files) {
    const RecordedCycles c = read_planner_cycles(f.string());
    EXPECT_TRUE(c.complete) << f;
    EXPECT_EQ(c.config.at("planner.yaml"), "kind: fuzzy\n");
    for (const PlannerCycle& x : c.cycles) {
      stamps.push_back(x.now_ns);
    }
  }
  ASSERT_FALSE(stamps.empty());
  EXPECT_EQ(stamps.back(), 2999 * 10'000'000LL);
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    ASSERT_EQ(stamps[i] - stamps[i - 1], 10'000'000) << i;
  }
  if (s.files_deleted > 0) {
    EXPECT_GT(stamps.front(), 0);
  }
}

TEST(Recorder, ANewConfigurationStartsAFileThatCarriesIt) {
  const TempFolder dir;
  Recorder rec(small_files(dir.path()), {{"planner.yaml", "first\n"}});
  push_frames(rec, "r1", 10, 0, 0);
  rec.set_config(1, {{"planner.yaml", "second\n"}});
  push_frames(rec, "r1", 10, 1'000'000'000, 1);
  rec.stop();
  const auto files = recordings(dir.path());
  ASSERT_EQ(files.size(), 2U);
  const RecordedCycles a = read_planner_cycles(files[0].string());
  const RecordedCycles b = read_planner_cycles(files[1].string());
  EXPECT_EQ(a.config.at("planner.yaml"), "first\n");
  EXPECT_EQ(b.config.at("planner.yaml"), "second\n");
  EXPECT_EQ(a.cycles.size(), 10U);
  EXPECT_EQ(b.cycles.size(), 10U);
  // The second names the first in its fuzzynav/recording metadata.
  const McapContents m = read_mcap(files[1].string());
  const McapMetadataRecord* r = m.find_metadata(std::string(kRecordingMetadataName));
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->values.at("previous_file"), files[0].filename().string());
  EXPECT_EQ(r->values.at("config_generation"), "1");
}

TEST(Recorder, RotatesByAge) {
  const TempFolder dir;
  RecorderOptions o = small_files(dir.path());
  o.max_file_age_ns = 100'000'000;
  Recorder rec(o, {});
  for (int k = 0; k < 5; ++k) {
    push_frames(rec, "r1", 5, k * 1'000'000'000LL);
    std::this_thread::sleep_for(std::chrono::milliseconds(130));
  }
  rec.stop();
  EXPECT_GE(recordings(dir.path()).size(), 3U);
  EXPECT_EQ(rec.stats().cycles_written, 25U);
}

TEST(Recorder, TheRobotsFilterNamesWhoIsRecorded) {
  const TempFolder dir;
  RecorderOptions o = small_files(dir.path());
  Recorder all(o, {});
  EXPECT_TRUE(all.records("anyone"));
  o.robots = {"r1", "r3"};
  Recorder some(o, {});
  EXPECT_TRUE(some.records("r1"));
  EXPECT_TRUE(some.records("r3"));
  EXPECT_FALSE(some.records("r2"));
  EXPECT_FALSE(some.records("r"));
}

TEST(Recorder, AFolderThatCannotBeMadeIsAClearError) {
  const TempFolder dir;
  const fs::path file = dir.path() / "a-file";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    std::fclose(f);
  }
  RecorderOptions o = small_files(file / "sub");
  try {
    Recorder rec(o, {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(o.directory), std::string::npos) << e.what();
  }
}

// The chunk being filled is written every flush period: a reader sees the cycles long before
// the file is closed (what a killed daemon leaves).
TEST(Recorder, FlushesTheOpenChunkEveryFlushPeriod) {
  const TempFolder dir;
  Recorder rec(small_files(dir.path()), {});
  push_frames(rec, "r1", 20, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto files = recordings(dir.path());
  ASSERT_EQ(files.size(), 1U);
  const RecordedCycles c = read_planner_cycles(files[0].string());  // still open
  EXPECT_FALSE(c.complete);
  EXPECT_EQ(c.cycles.size(), 20U);
  rec.stop();
}

}  // namespace
}  // namespace fuzzynav::record
