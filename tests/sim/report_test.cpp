#include <gtest/gtest.h>

#include <limits>
#include <sstream>

#include "sim_client/report/episode_report.hpp"
#include "sim_client/report/json_writer.hpp"
#include "sim_client/report/svg.hpp"

namespace fuzzynav::sim {
namespace {

EpisodeResult episode(const std::string& planner, Outcome o, double time_s, double metric) {
  EpisodeResult r;
  r.world.assign(1, 'w');  // (a literal here trips a GCC 12 -Wrestrict false positive)
  r.planner = planner;
  r.sensor = "ring16";
  r.outcome = o;
  r.time_s = time_s;
  r.sim_time_s = time_s;
  r.path_length_m = 2.0 * time_s;
  r.smoothness = 1.0;
  r.barn_metric = metric;
  r.trap_events = o == Outcome::kStuck ? 2 : 0;
  return r;
}

TEST(Report, JsonEscapesStringsAndWritesNullForNonFinite) {
  std::ostringstream s;
  JsonWriter j(s);
  j.begin_object()
      .field("a\"b", "x\\y\n\x01")
      .field("n", std::numeric_limits<double>::quiet_NaN())
      .field("v", 0.1)
      .key("l")
      .begin_array()
      .value(true)
      .value(std::uint64_t{3})
      .end_array()
      .end_object();
  EXPECT_EQ(s.str(), R"({"a\"b":"x\\y\n\u0001","n":null,"v":0.1,"l":[true,3]})");
}

TEST(Report, SummaryRatesOverAllMeansOverReached) {
  const std::vector<EpisodeResult> eps{
      episode("apf", Outcome::kReached, 10.0, 0.4), episode("apf", Outcome::kReached, 20.0, 0.2),
      episode("apf", Outcome::kCollision, 3.0, 0.0), episode("apf", Outcome::kStuck, 30.0, 0.0),
      episode("vfh", Outcome::kTimeout, 100.0, 0.0)};
  const auto s = summarize(eps);
  ASSERT_EQ(s.size(), 2U);
  EXPECT_EQ(s[0].planner, "apf");
  EXPECT_EQ(s[0].episodes, 4U);
  EXPECT_DOUBLE_EQ(s[0].success_rate, 0.5);
  EXPECT_DOUBLE_EQ(s[0].collision_rate, 0.25);
  EXPECT_DOUBLE_EQ(s[0].stuck_rate, 0.25);
  EXPECT_DOUBLE_EQ(s[0].mean_time_s, 15.0);  // reached episodes only
  EXPECT_DOUBLE_EQ(s[0].mean_path_length_m, 30.0);
  EXPECT_DOUBLE_EQ(s[0].mean_barn_metric, 0.15);  // over all four
  EXPECT_DOUBLE_EQ(s[0].mean_trap_events, 0.5);
  EXPECT_DOUBLE_EQ(s[1].timeout_rate, 1.0);
  EXPECT_TRUE(std::isnan(s[1].mean_time_s));  // nothing reached
  const std::string table = markdown_table(s);
  EXPECT_NE(table.find("| apf | ring16 | 4 | 50.0 % | 25.0 % | 0.0 % | 25.0 % | 15.0 | 30.00 |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| vfh | ring16 | 1 | 0.0 % | 0.0 % | 100.0 % | 0.0 % | – |"),
            std::string::npos)
      << table;
  std::ostringstream json;
  write_summary_json(json, s, eps);
  EXPECT_NE(json.str().find(R"("planner":"vfh","sensor":"ring16","episodes":1)"),
            std::string::npos);
  EXPECT_NE(json.str().find(R"("outcome":"stuck")"), std::string::npos);
}

TEST(Report, CsvRowMatchesHeader) {
  std::ostringstream s;
  write_csv_header(s);
  write_csv_row(s, episode("fuzzy/escape", Outcome::kReached, 12.5, 0.25));
  std::istringstream in(s.str());
  std::string header;
  std::string row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(row.rfind("w,fuzzy/escape,ring16,0,reached,12.500,", 0), 0U) << row;
}

TEST(Report, SvgDrawsWorldPathAndCollision) {
  const World w = parse_world(
      "start 0 0 0\ngoal 5 0\ncircle 2 1 0.3\nsegment 0 2 5 2\n"
      "polygon 3 -2 4 -2 4 -1\n",
      "<svg>");
  EpisodeResult r = episode("apf", Outcome::kCollision, 2.0, 0.0);
  r.robot_radius_m = 0.3;
  r.path = {{0, 0, 0, 0, 0.5, 0, 0.1, 1}, {1, 1, 0, 0, 0.5, 0, 0.9, 1}};
  r.collision_point_m = Eigen::Vector2d(1, 0);
  r.trap_points_m = {{0.5, 0}};
  std::ostringstream s;
  write_episode_svg(s, w, r, PathColour::kDanger, 1.0);
  const std::string svg = s.str();
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  EXPECT_NE(svg.find("<circle"), std::string::npos);
  EXPECT_NE(svg.find("<polygon"), std::string::npos);
  EXPECT_NE(svg.find("fill=\"orange\""), std::string::npos);  // trap
  EXPECT_NE(svg.find("stroke=\"red\""), std::string::npos);   // collision
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

}  // namespace
}  // namespace fuzzynav::sim
