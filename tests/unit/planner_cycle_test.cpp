// Record/replay of planner cycles (issue 20): fuzzynav_msgs/msg/PlannerCycle round trips bit for
// bit (NaN payloads, signed zeros, infinities), malformed messages are refused, the MCAP
// writer's Metadata record and its Metadata Index, the project's MCAP reader over whole, cut and
// corrupted files, and the replay's divergence report.
#include "server/record/planner_cycle.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "core/planner/planner_config.hpp"
#include "core/planner/planner_factory.hpp"
#include "server/record/cdr_reader.hpp"
#include "server/record/mcap_reader.hpp"
#include "server/record/mcap_writer.hpp"
#include "server/record/recorded_config.hpp"
#include "sim_client/replay/replay.hpp"

namespace {

namespace fs = std::filesystem;
namespace rec = fuzzynav::record;
namespace core = fuzzynav::core;
using Bytes = std::vector<std::uint8_t>;

double nan_with_payload(std::uint64_t payload) {
  return std::bit_cast<double>(std::uint64_t{0x7ff8000000000000} | payload);
}

rec::PlannerCycle sample_cycle(std::uint32_t index) {
  rec::PlannerCycle c;
  c.now_ns = 1'700'000'000'123'456'789 + static_cast<std::int64_t>(index) * 100'000'000;
  c.robot_id = "robot7";
  c.cycle = index;
  for (int i = 0; i < 5; ++i) {
    core::RangeReading r;
    r.bearing_rad = -3.0 + i * 0.7;
    r.mount_x_m = 0.1 * i;
    r.mount_y_m = -0.05 * i;
    r.range_m = i == 2 ? nan_with_payload(0x1234 + index) : 0.3 + i;
    r.min_range_m = i == 3 ? -0.0 : 0.02;
    r.max_range_m = i == 4 ? std::numeric_limits<double>::infinity() : 5.0;
    r.cone_width_rad = i == 1 ? std::numeric_limits<double>::denorm_min() : 0.26;
    r.valid = i != 2;
    c.readings.push_back(r);
  }
  c.pose = {1.25, -2.5, nan_with_payload(0xbeef)};
  c.linear_mps = 0.1 + index;
  c.angular_radps = -0.0;
  c.goal = {10.0, 11.0, 0.5, true};
  c.limits.drive = core::DriveType::kAckermann;
  c.limits.wheelbase_m = 0.41;
  c.inputs_stale = true;
  c.output.command = {0.7, -nan_with_payload(7), 1.0 / 3.0};
  c.output.status = core::PlannerStatus::kTrapped;
  c.output.diag.point_count = 5;
  for (std::size_t i = 0; i < 5; ++i) {
    c.output.diag.point_danger.at(i) = static_cast<float>(i) / 7.0F;
    c.output.diag.point_steering.at(i) = -static_cast<float>(i) / 9.0F;
  }
  c.output.diag.point_danger[4] = std::bit_cast<float>(std::uint32_t{0x7fc00abc});
  c.output.diag.invalid_readings = 1;
  c.output.diag.max_danger = 4.0 / 7.0;
  c.output.diag.goal_danger = 0.125;
  c.output.diag.goal_attention = 0.875;
  c.output.diag.goal_distance_m = 12.5;
  c.output.diag.mode = core::PlannerMode::kEscaping;
  c.output.diag.trap_events = 3;
  c.output.diag.has_subgoal = true;
  c.output.diag.subgoal_x_m = 3.5;
  c.output.diag.subgoal_y_m = -1.5;
  c.sent = c.output.command;
  c.planner_calls =
      index == 0 ? static_cast<std::uint8_t>(rec::kCallReset | rec::kCallStep) : rec::kCallStep;
  c.output.diag.memory_points = 17;
  c.output.diag.searches = 42;
  return c;
}

Bytes read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const Bytes& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

class PlannerCycleFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fuzzynav-planner-cycle-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST(PlannerCycle, RoundTripIsBitwise) {
  const rec::PlannerCycle c = sample_cycle(3);
  rec::CdrWriter w;
  const auto bytes = rec::encode(w, c);
  const rec::PlannerCycle d = rec::decode_planner_cycle(bytes);
  EXPECT_TRUE(rec::bitwise_equal(c, d));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(d.readings[2].range_m),
            std::bit_cast<std::uint64_t>(nan_with_payload(0x1237)));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(d.pose.theta_rad),
            std::bit_cast<std::uint64_t>(nan_with_payload(0xbeef)));
  EXPECT_TRUE(std::signbit(d.angular_radps));
  EXPECT_EQ(std::bit_cast<std::uint32_t>(d.output.diag.point_danger[4]), 0x7fc00abcU);
  EXPECT_EQ(d.output.diag.point_steering[3], -3.0F / 9.0F);
  EXPECT_EQ(d.limits.drive, core::DriveType::kAckermann);
  EXPECT_EQ(d.output.diag.mode, core::PlannerMode::kEscaping);

  rec::PlannerCycle e = d;
  e.output.command.steering = std::nextafter(e.output.command.steering, 1.0);
  EXPECT_FALSE(rec::bitwise_equal(c, e));
}

TEST(PlannerCycle, EmptyReadingsRoundTrip) {
  rec::PlannerCycle c;
  rec::CdrWriter w;
  EXPECT_TRUE(rec::bitwise_equal(c, rec::decode_planner_cycle(rec::encode(w, c))));
}

TEST(PlannerCycle, MalformedMessagesAreRefused) {
  const rec::PlannerCycle c = sample_cycle(1);
  rec::CdrWriter w;
  const auto span = rec::encode(w, c);
  const Bytes bytes(span.begin(), span.end());
  for (std::size_t n = 0; n + 4 <= bytes.size(); ++n) {  // rosbag2 may pad 3 bytes at the end
    const Bytes cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_THROW((void)rec::decode_planner_cycle(cut), rec::CdrError) << n;
  }
  Bytes longer = bytes;
  longer.insert(longer.end(), 8, 0);
  EXPECT_THROW((void)rec::decode_planner_cycle(longer), rec::CdrError);
  Bytes big_endian = bytes;
  big_endian[1] = 0x00;
  EXPECT_THROW((void)rec::decode_planner_cycle(big_endian), rec::CdrError);
}

TEST_F(PlannerCycleFile, WriterReaderRoundTripWithMetadataIndex) {
  const fs::path file = dir_ / "run.mcap";
  const std::map<std::string, std::string> config = {{"planner.yaml", "kind: fuzzy\n"},
                                                     {"empty", ""}};
  std::vector<rec::PlannerCycle> written;
  {
    rec::PlannerCycleWriter w(file.string(), "robot7", config);
    for (std::uint32_t i = 0; i < 50; ++i) {
      rec::PlannerCycle c = sample_cycle(i);
      w.write(c.input(), c.output, c.now_ns);
      written.push_back(std::move(c));
    }
    w.close();
  }
  const rec::RecordedCycles back = rec::read_planner_cycles(file.string());
  EXPECT_TRUE(back.complete);
  EXPECT_EQ(back.config, config);
  ASSERT_EQ(back.cycles.size(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_TRUE(rec::bitwise_equal(written[i], back.cycles[i])) << i;
  }
  const rec::McapContents contents = rec::read_mcap(file.string());
  EXPECT_EQ(contents.profile, "ros2");
  EXPECT_EQ(contents.messages.size(), 150U);  // planner_cycle, cmd_vel, pose per cycle
  EXPECT_NE(contents.channel_id("/robot7/planner_cycle"), 0);
  EXPECT_NE(contents.channel_id("/robot7/cmd_vel"), 0);
  EXPECT_NE(contents.channel_id("/robot7/pose"), 0);

  // The summary lists the Metadata record: a Metadata Index (0x0D) with its offset and length,
  // and the Statistics count it.
  const Bytes bytes = read_file(file);
  const auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < 8; ++i) {
      v |= std::uint64_t{bytes.at(at + i)} << (8 * i);
    }
    return v;
  };
  const std::size_t footer = bytes.size() - 8 - (1 + 8 + 8 + 8 + 4);
  ASSERT_EQ(bytes.at(footer), 0x02);
  std::size_t pos = u64(footer + 9);
  bool found = false;
  std::uint32_t metadata_count = 0;
  while (pos < footer && bytes.at(pos) != 0x0E) {
    const std::uint8_t op = bytes.at(pos);
    const std::uint64_t len = u64(pos + 1);
    if (op == 0x0D) {
      const std::uint64_t offset = u64(pos + 9);
      const std::uint64_t length = u64(pos + 17);
      EXPECT_EQ(bytes.at(offset), 0x0C);
      EXPECT_EQ(u64(offset + 1) + 9, length);
      const std::uint32_t name_len = bytes.at(pos + 25) | (bytes.at(pos + 26) << 8U);
      EXPECT_EQ(std::string(bytes.begin() + static_cast<std::ptrdiff_t>(pos + 29),
                            bytes.begin() + static_cast<std::ptrdiff_t>(pos + 29 + name_len)),
                rec::kConfigMetadataName);
      found = true;
    }
    if (op == 0x0B) {  // message_count u64, schema u16, channel u32, attachment u32, metadata u32
      metadata_count = bytes.at(pos + 9 + 18) | (bytes.at(pos + 9 + 19) << 8U);
    }
    pos += 9 + len;
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(metadata_count, 1U);
}

TEST_F(PlannerCycleFile, CutFilesGiveTheirCompleteChunksOrAnError) {
  const fs::path file = dir_ / "run.mcap";
  std::uint64_t after_first_chunk = 0;
  {
    rec::PlannerCycleWriter w(file.string(), "r", {{"k", "v"}});
    for (std::uint32_t i = 0; i < 10; ++i) {
      const rec::PlannerCycle c = sample_cycle(i);
      w.write(c.input(), c.output, c.now_ns);
    }
    w.close();
  }
  // A file whose writer flushed after 10 cycles, then wrote 10 more.
  const fs::path flushed = dir_ / "flushed.mcap";
  {
    rec::McapWriter m;
    m.open(flushed.string());
    m.add_metadata(rec::kConfigMetadataName, {{"k", "v"}});
    const rec::ros2::Schema s = rec::planner_cycle_schema();
    const auto ch =
        m.add_channel(m.add_schema(s.name, "ros2msg", s.text), "/r/planner_cycle", "cdr");
    rec::CdrWriter w;
    for (std::uint32_t i = 0; i < 20; ++i) {
      m.write(ch, i, i, i, rec::encode(w, sample_cycle(i)));
      if (i == 9) {
        m.flush();
        after_first_chunk = m.statistics().bytes_on_disk;
      }
    }
    m.close();
  }
  const Bytes whole = read_file(flushed);
  const fs::path cut = dir_ / "cut.mcap";
  write_file(cut,
             Bytes(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(after_first_chunk)));
  const rec::RecordedCycles part = rec::read_planner_cycles(cut.string());
  EXPECT_FALSE(part.complete);
  EXPECT_EQ(part.chunks, 1U);
  EXPECT_EQ(part.cycles.size(), 10U);

  // Every cut: either what the complete records hold, or McapReadError; never a crash.
  const Bytes bytes = read_file(file);
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    const Bytes prefix(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    try {
      const rec::McapContents c = rec::parse_mcap(prefix);
      if (c.complete) {  // DataEnd was in the prefix: every message is
        EXPECT_EQ(c.messages.size(), 30U) << n;
      }
    } catch (const rec::McapReadError&) {
      SUCCEED();
    }
  }
  // Every byte flipped in the chunk: refused (CRC, zstd) or, outside it, read; never a crash.
  for (std::size_t at = 8; at < bytes.size(); at += 3) {
    Bytes bad = bytes;
    bad[at] ^= 0x5A;
    try {
      for (const rec::McapMessage& m : rec::parse_mcap(bad).messages) {
        if (m.channel_id == 1) {
          (void)rec::decode_planner_cycle(m.data);
        }
      }
    } catch (const rec::McapReadError&) {
      SUCCEED();
    } catch (const rec::CdrError&) {
      SUCCEED();
    } catch (const std::length_error&) {  // a length field claiming more than memory allows
      SUCCEED();
    } catch (const std::bad_alloc&) {
      SUCCEED();
    }
  }
  EXPECT_THROW((void)rec::read_mcap((dir_ / "missing.mcap").string()), rec::McapReadError);
  EXPECT_THROW((void)rec::parse_mcap(Bytes{1, 2, 3}), rec::McapReadError);
}

TEST_F(PlannerCycleFile, ReplayFindsTheFirstDivergence) {
  core::PlannerConfig pc;
  pc.source_file.clear();
  pc.fuzzy.level1_rules = FUZZYNAV_SOURCE_DIR "/config/rules/obstacle_level1.fll";
  pc.fuzzy.level2_rules = FUZZYNAV_SOURCE_DIR "/config/rules/obstacle_level2.fll";
  pc.fuzzy.goal_level1_rules = FUZZYNAV_SOURCE_DIR "/config/rules/goal_level1.fll";
  pc.fuzzy.goal_level2_rules = FUZZYNAV_SOURCE_DIR "/config/rules/goal_level2.fll";
  const auto planner = core::make_planner(pc);
  auto state = planner->make_state();
  std::vector<rec::PlannerCycle> run;
  for (std::uint32_t i = 0; i < 30; ++i) {
    rec::PlannerCycle c = sample_cycle(i);
    c.pose.theta_rad = 0.1 * i;
    c.inputs_stale = false;
    c.limits = core::jackal_limits();
    for (auto& r : c.readings) {
      r.range_m = 1.0 + 0.1 * i;
      r.max_range_m = 5.0;
      r.cone_width_rad = 0.0;
      r.valid = true;
    }
    c.output = planner->step(c.input(), *state, c.now_ns);
    run.push_back(c);
  }
  // The fuzzy planner reports each point's level-2 steering beside its dangerousness.
  const core::Diagnostics& d = run.back().output.diag;
  ASSERT_EQ(d.point_count, 5U);
  EXPECT_TRUE(std::any_of(d.point_steering.begin(), d.point_steering.begin() + 5,
                          [](float t) { return t != 0.0F && t >= -1.0F && t <= 1.0F; }));
  // The recorded configuration rebuilt from its metadata gives the same planner.
  const rec::ConfigMetadata meta = rec::planner_config_metadata(pc);
  rec::RebuildOptions opts;
  opts.work_dir = dir_.string();
  const auto rebuilt = core::make_planner(rec::rebuild_planner_config(meta, opts));
  const fuzzynav::replay::ReplayResult same = fuzzynav::replay::replay(run, *rebuilt);
  EXPECT_EQ(same.differing, 0U);
  EXPECT_FALSE(same.first_divergence.has_value());

  // Without the reset of its first cycle, the robot was recorded from mid-run: compared,
  // counted apart, not a divergence.
  std::vector<rec::PlannerCycle> mid = run;
  mid[0].planner_calls = rec::kCallStep;
  mid[5].output.command.linear_mps += 0.25;
  const fuzzynav::replay::ReplayResult late = fuzzynav::replay::replay(mid, *rebuilt);
  EXPECT_EQ(late.differing, 0U);
  EXPECT_EQ(late.differing_mid_run, 1U);
  ASSERT_EQ(late.mid_run_robots.size(), 1U);
  EXPECT_EQ(late.mid_run_robots[0], "robot7");

  run[17].output.command.angular_radps = std::nextafter(run[17].output.command.angular_radps, 9.0);
  const fuzzynav::replay::ReplayResult diverged = fuzzynav::replay::replay(run, *rebuilt);
  EXPECT_EQ(diverged.differing, 1U);
  ASSERT_TRUE(diverged.first_divergence.has_value());
  EXPECT_EQ(diverged.cycles[*diverged.first_divergence].index, 17U);
  EXPECT_GT(diverged.max_abs_delta_angular, 0.0);
  const std::string text = fuzzynav::replay::describe_divergence(diverged.cycles[17]);
  EXPECT_NE(text.find("cycle 17"), std::string::npos) << text;
  EXPECT_NE(text.find(std::to_string(run[17].now_ns)), std::string::npos) << text;
}

}  // namespace
