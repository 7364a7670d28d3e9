#include "server/viz/live_feed.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string_view>
#include <utility>

#include "core/planner/planner.hpp"
#include "server/record/cdr_writer.hpp"
#include "server/record/ros2_schemas.hpp"
#include "server/transport/samples.hpp"

namespace fuzzynav::server::viz {

namespace ros2 = record::ros2;
using nlohmann::json;
using transport::RobotState;

namespace {

constexpr std::size_t kScanBins = 360;  // 1-degree bins around the robot centre
constexpr std::string_view kMapFrame = "map";

std::int64_t period_ns(double rate_hz) {
  return rate_hz > 0.0 ? static_cast<std::int64_t>(1e9 / rate_hz) : 0;
}

ChannelSpec cdr_channel(std::string topic, const ros2::Schema& schema) {
  return {std::move(topic), "cdr", schema.name, schema.text, std::string(ros2::Schema::kEncoding)};
}
ChannelSpec json_channel(std::string topic, std::string schema_name, std::string schema) {
  return {std::move(topic), "json", std::move(schema_name), std::move(schema), "jsonschema"};
}

ros2::Header header(std::uint64_t wall_ns, std::string frame) {
  return {ros2::time_from_ns(wall_ns), std::move(frame)};
}

ros2::Pose pose_of(double x, double y, double theta) {
  return {{x, y, 0.0}, ros2::quaternion_from_yaw(theta)};
}

std::string_view state_text(RobotState s) {
  return transport::to_string(s);
}

// A number JSON can carry (NaN and infinities become null through nlohmann anyway, but a
// finite value keeps the page's arithmetic simple).
double finite_or(double v, double fallback) {
  return std::isfinite(v) ? v : fallback;
}

}  // namespace

// Encoders' buffers, kept between polls (no allocation once the largest message was seen).
struct LiveFeed::Scratch {
  record::CdrWriter cdr;
  ros2::LaserScan scan;
  ros2::Path path;
  ros2::TFMessage tf;
};

struct LiveFeed::Robot {
  std::uint32_t slot_state = 0;  // the inbox directory's claim this feed belongs to; 0: none
  std::string id;
  std::uint32_t scan = 0, pose = 0, path = 0, cmd = 0, goal = 0, status = 0, planner = 0;
  // Receive stamps of the samples already sent (a new stamp is a new sample).
  std::int64_t sonar_rx = -1, pose_rx = -1, cmd_rx = -1, goal_rx = -1, status_rx = -1,
               debug_rx = -1;
  std::int64_t heard_ns = 0;  // the newest receive stamp of any sample
  std::int64_t next_scan_ns = 0, next_pose_ns = 0, next_cmd_ns = 0, next_path_ns = 0,
               next_goal_ns = 0;
  std::deque<std::pair<double, double>> trail;  // the recent path, oldest first
  // The newest status, kept for /fuzzynav/robots.
  bool have_status = false;
  transport::StatusSample last_status;
  std::int64_t status_heard_ns = 0;
  bool have_debug = false;
  core::PlannerMode mode = core::PlannerMode::kStopped;
};

LiveFeed::LiveFeed(transport::Inbox& inbox, FoxgloveServer& server, FeedOptions options)
    : inbox_(inbox),
      server_(server),
      options_(options),
      robots_(inbox.robots().capacity()),
      scratch_(std::make_unique<Scratch>()) {
  tf_channel_ = server_.add_channel(cdr_channel("/tf", ros2::tf_message_schema()));
  robots_channel_ =
      server_.add_channel(json_channel("/fuzzynav/robots", "fuzzynav.Robots", robots_schema()));
}

LiveFeed::~LiveFeed() = default;

void LiveFeed::adopt(std::size_t slot, Robot& r, std::int64_t now_ns) {
  drop(r);
  r = Robot{};
  r.slot_state = inbox_.robots().state(slot);
  r.id = std::string(inbox_.robots().id(slot).view());
  r.heard_ns = now_ns;
  const std::string p = "/" + r.id;
  r.scan = server_.add_channel(cdr_channel(p + "/scan", ros2::laser_scan_schema()));
  r.pose = server_.add_channel(cdr_channel(p + "/pose", ros2::pose_stamped_schema()));
  r.path = server_.add_channel(cdr_channel(p + "/path", ros2::path_schema()));
  r.cmd = server_.add_channel(cdr_channel(p + "/cmd_vel", ros2::twist_schema()));
  r.goal = server_.add_channel(cdr_channel(p + "/goal", ros2::pose_stamped_schema()));
  r.status =
      server_.add_channel(json_channel(p + "/status", "fuzzynav.PlannerStatus", status_schema()));
  r.planner = server_.add_channel(
      json_channel(p + "/planner", "fuzzynav.PlannerView", planner_view_schema()));
  ++stats_.robots_seen;
}

void LiveFeed::drop(Robot& r) {
  if (r.slot_state == 0) {
    return;
  }
  for (std::uint32_t c : {r.scan, r.pose, r.path, r.cmd, r.goal, r.status, r.planner}) {
    server_.remove_channel(c);
  }
  r.slot_state = 0;
}

void LiveFeed::send(std::uint32_t channel, std::uint64_t wall_ns, const std::string& text) {
  server_.publish(channel, wall_ns,
                  std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                                text.size()));
  ++stats_.messages;
}

void LiveFeed::send(std::uint32_t channel, std::uint64_t wall_ns,
                    std::span<const std::uint8_t> bytes) {
  server_.publish(channel, wall_ns, bytes);
  ++stats_.messages;
}

void LiveFeed::poll(std::int64_t now_ns, std::uint64_t wall_ns) {
  const realtime::RobotDirectory& directory = inbox_.robots();
  const std::size_t n = std::min(directory.size(), robots_.size());
  const auto expire_ns = static_cast<std::int64_t>(options_.expire_s * 1e9);
  for (std::size_t slot = 0; slot < n; ++slot) {
    Robot& r = robots_[slot];
    const std::uint32_t state = directory.state(slot);
    if (!realtime::RobotDirectory::is_live(state)) {
      drop(r);
      continue;
    }
    if (state != r.slot_state) {
      adopt(slot, r, now_ns);
    }
    feed_robot(slot, r, now_ns, wall_ns);
    if (now_ns - r.heard_ns > expire_ns) {
      drop(r);
      inbox_.release_robot(slot);
      ++stats_.robots_expired;
    }
  }
  std::size_t live = 0;
  for (const Robot& r : robots_) {
    live += r.slot_state != 0 ? 1 : 0;
  }
  stats_.robots_now = live;
  if (now_ns >= next_robots_ns_) {
    publish_robots(wall_ns, now_ns);
    next_robots_ns_ = now_ns + period_ns(options_.robots_rate_hz);
  }
}

void LiveFeed::feed_robot(std::size_t slot, Robot& r, std::int64_t now_ns, std::uint64_t wall_ns) {
  const std::int64_t scan_period = period_ns(options_.scan_rate_hz);
  record::CdrWriter& w = scratch_->cdr;
  const std::string base_frame = r.id + "/base_link";

  if (const transport::PoseSample* p = inbox_.latest_pose(slot);
      p != nullptr && p->receive_ns != r.pose_rx) {
    r.heard_ns = std::max(r.heard_ns, p->receive_ns);
    // The trail takes every pose (a point per path_spacing_m); the channels a rate.
    const double x = p->pose.x_m;
    const double y = p->pose.y_m;
    if (std::isfinite(x) && std::isfinite(y) &&
        (r.trail.empty() || std::hypot(x - r.trail.back().first, y - r.trail.back().second) >=
                                options_.path_spacing_m)) {
      r.trail.emplace_back(x, y);
      while (r.trail.size() > options_.path_points) {
        r.trail.pop_front();
      }
    }
    if (now_ns >= r.next_pose_ns) {
      r.pose_rx = p->receive_ns;
      r.next_pose_ns = now_ns + scan_period;
      const ros2::PoseStamped ps{header(wall_ns, std::string(kMapFrame)),
                                 pose_of(x, y, p->pose.theta_rad)};
      send(r.pose, wall_ns, ros2::encode(w, ps));
      ros2::TFMessage& tf = scratch_->tf;
      tf.transforms.resize(1);
      tf.transforms[0].header = header(wall_ns, std::string(kMapFrame));
      tf.transforms[0].child_frame_id = base_frame;
      tf.transforms[0].transform = {{x, y, 0.0}, ros2::quaternion_from_yaw(p->pose.theta_rad)};
      send(tf_channel_, wall_ns, ros2::encode(w, tf));
    }
  }
  if (now_ns >= r.next_path_ns && !r.trail.empty() && server_.has_subscribers(r.path)) {
    r.next_path_ns = now_ns + period_ns(options_.path_rate_hz);
    ros2::Path& path = scratch_->path;
    path.header = header(wall_ns, std::string(kMapFrame));
    path.poses.resize(r.trail.size());
    for (std::size_t i = 0; i < r.trail.size(); ++i) {
      path.poses[i] = {path.header, pose_of(r.trail[i].first, r.trail[i].second, 0.0)};
    }
    send(r.path, wall_ns, ros2::encode(w, path));
  }

  if (const transport::SonarSample* s = inbox_.latest_sonar(slot);
      s != nullptr && s->receive_ns != r.sonar_rx && now_ns >= r.next_scan_ns) {
    r.sonar_rx = s->receive_ns;
    r.heard_ns = std::max(r.heard_ns, s->receive_ns);
    r.next_scan_ns = now_ns + scan_period;
    if (server_.has_subscribers(r.scan)) {
      // Each reading's end point as seen from the robot centre, nearest per bin; +Inf where
      // no reading returned (REP-117).
      ros2::LaserScan& scan = scratch_->scan;
      scan.header = header(wall_ns, base_frame);
      const double inc = 2.0 * std::numbers::pi / kScanBins;
      scan.angle_min = static_cast<float>(-std::numbers::pi);
      scan.angle_increment = static_cast<float>(inc);
      scan.angle_max = static_cast<float>(-std::numbers::pi + inc * (kScanBins - 1));
      scan.range_min = 0.0F;
      scan.range_max = 0.0F;
      scan.ranges.assign(kScanBins, std::numeric_limits<float>::infinity());
      scan.intensities.clear();
      const std::size_t count = std::min<std::size_t>(s->reading_count, s->readings.size());
      for (std::size_t i = 0; i < count; ++i) {
        const core::RangeReading& rd = s->readings[i];
        if (!rd.valid || !std::isfinite(rd.range_m) || !std::isfinite(rd.bearing_rad) ||
            rd.range_m >= rd.max_range_m || rd.range_m < rd.min_range_m) {
          continue;
        }
        const double ex = rd.mount_x_m + rd.range_m * std::cos(rd.bearing_rad);
        const double ey = rd.mount_y_m + rd.range_m * std::sin(rd.bearing_rad);
        const double range = std::hypot(ex, ey);
        if (!std::isfinite(range)) continue;
        scan.range_max = std::max(scan.range_max, static_cast<float>(rd.max_range_m));
        const auto bin = std::min<std::size_t>(
            kScanBins - 1, static_cast<std::size_t>((std::atan2(ey, ex) + std::numbers::pi) / inc));
        scan.ranges[bin] = std::min(scan.ranges[bin], static_cast<float>(range));
      }
      send(r.scan, wall_ns, ros2::encode(w, scan));
    }
  }

  if (const transport::CommandSample* c = inbox_.latest_command(slot);
      c != nullptr && c->receive_ns != r.cmd_rx && now_ns >= r.next_cmd_ns) {
    r.cmd_rx = c->receive_ns;
    r.heard_ns = std::max(r.heard_ns, c->receive_ns);
    r.next_cmd_ns = now_ns + scan_period;
    const ros2::Twist t{{c->command.linear_mps, 0.0, 0.0}, {0.0, 0.0, c->command.angular_radps}};
    send(r.cmd, wall_ns, ros2::encode(w, t));
  }

  // The goal when it changes, and every 2 s for clients that joined since.
  if (const transport::GoalSample* g = inbox_.latest_goal(slot);
      g != nullptr && (g->receive_ns != r.goal_rx || now_ns >= r.next_goal_ns)) {
    r.goal_rx = g->receive_ns;
    r.next_goal_ns = now_ns + 2'000'000'000;
    if (g->goal.active) {
      const ros2::PoseStamped ps{header(wall_ns, std::string(kMapFrame)),
                                 pose_of(g->goal.x_m, g->goal.y_m, 0.0)};
      send(r.goal, wall_ns, ros2::encode(w, ps));
    }
  }

  if (const transport::StatusSample* s = inbox_.latest_status(slot);
      s != nullptr && s->receive_ns != r.status_rx) {
    r.status_rx = s->receive_ns;
    r.heard_ns = std::max(r.heard_ns, s->receive_ns);
    r.have_status = true;
    r.last_status = *s;
    r.status_heard_ns = s->receive_ns;
    if (server_.has_subscribers(r.status)) {
      const json j = {
          {"robot_id", std::string(s->robot_id.view())},
          {"seq", s->seq},
          {"state", std::string(s->state.view())},
          {"planner_status", std::string(s->planner_status.view())},
          {"planner_mode", std::string(s->planner_mode.view())},
          {"goal_active", s->goal_active},
          {"goal_distance_m", finite_or(s->goal_distance_m, 0.0)},
          {"sonar_stale", s->sonar_stale},
          {"pose_stale", s->pose_stale},
          {"cycles", s->cycles},
          {"overruns", s->overruns},
          {"skipped_slots", s->skipped_slots},
          {"invalid_samples", s->invalid_samples},
          {"stale_events", s->stale_events},
          {"deadline_missed", s->deadline_missed},
          {"liveliness_lost", s->liveliness_lost},
          {"commands", s->commands},
          {"records_dropped", s->records_dropped},
          {"compute_us",
           {{"p50", s->compute.p50_us}, {"p99", s->compute.p99_us}, {"max", s->compute.max_us}}},
          {"lateness_us",
           {{"p50", s->lateness.p50_us}, {"p99", s->lateness.p99_us}, {"max", s->lateness.max_us}}},
          {"latency_us",
           {{"p50", s->latency.p50_us}, {"p99", s->latency.p99_us}, {"max", s->latency.max_us}}},
          {"last_error", std::string(s->last_error.view())}};
      send(r.status, wall_ns, j.dump());
    }
  }

  if (const transport::DebugSample* d = inbox_.latest_debug(slot);
      d != nullptr && d->receive_ns != r.debug_rx) {
    r.debug_rx = d->receive_ns;
    r.heard_ns = std::max(r.heard_ns, d->receive_ns);
    r.have_debug = true;
    r.mode = d->planner_mode;
    if (server_.has_subscribers(r.planner)) {
      const double px = d->pose.x_m;
      const double py = d->pose.y_m;
      const double th = d->pose.theta_rad;
      const double c = std::cos(th);
      const double sn = std::sin(th);
      json rays = json::array();
      const std::size_t points = std::min<std::size_t>(d->point_count, d->points.size());
      for (std::size_t i = 0; i < points; ++i) {
        const transport::DebugPoint& q = d->points[i];
        const auto mx = static_cast<double>(q.mount_x_m);
        const auto my = static_cast<double>(q.mount_y_m);
        const auto rg = static_cast<double>(q.range_m);
        const auto max_range = static_cast<double>(q.max_range_m);
        // The sensor origin and the reading's end point (its max range when nothing
        // returned) in the world frame.
        const double ox = px + c * mx - sn * my;
        const double oy = py + sn * mx + c * my;
        const bool hit = q.valid && std::isfinite(rg) && rg < max_range;
        const double range = hit ? rg : finite_or(max_range, 0.0);
        const double a = th + static_cast<double>(q.bearing_rad);
        if (!std::isfinite(ox) || !std::isfinite(oy) || !std::isfinite(a)) continue;
        rays.push_back({{"ox", ox},
                        {"oy", oy},
                        {"x", ox + range * std::cos(a)},
                        {"y", oy + range * std::sin(a)},
                        {"danger", finite_or(static_cast<double>(q.danger), 0.0)},
                        {"steering", finite_or(static_cast<double>(q.steering), 0.0)},
                        {"valid", q.valid},
                        {"hit", hit}});
      }
      json cells = json::array();
      const std::size_t memory = std::min<std::size_t>(d->memory_count, d->memory.size());
      for (std::size_t i = 0; i < memory; ++i) {
        cells.push_back(
            {static_cast<double>(d->memory[i].x_m), static_cast<double>(d->memory[i].y_m)});
      }
      json trail = json::array();
      for (const auto& [x, y] : r.trail) {
        trail.push_back({x, y});
      }
      const json j = {
          {"robot_id", r.id},
          {"seq", d->seq},
          {"stamp_ns", d->stamp_ns},
          {"cycle", d->cycle},
          {"pose", {{"x", px}, {"y", py}, {"theta", th}}},
          {"goal",
           {{"x", d->goal.x_m},
            {"y", d->goal.y_m},
            {"tolerance", d->goal.tolerance_m},
            {"active", d->goal.active}}},
          {"subgoal",
           d->has_subgoal ? json{{"x", d->subgoal_x_m}, {"y", d->subgoal_y_m}} : json(nullptr)},
          {"command",
           {{"linear", d->command.linear_mps},
            {"angular", d->command.angular_radps},
            {"steering", d->command.steering}}},
          {"state", std::string(state_text(d->state))},
          {"planner_status", std::string(core::to_string(d->planner_status))},
          {"planner_mode", std::string(core::to_string(d->planner_mode))},
          {"goal_danger", d->goal_danger},
          {"goal_attention", d->goal_attention},
          {"max_danger", d->max_danger},
          {"goal_distance_m", d->goal_distance_m},
          {"searches", d->searches},
          {"trap_events", d->trap_events},
          {"memory_points", d->memory_points},
          {"lateness_us", d->lateness_us},
          {"compute_us", d->compute_us},
          {"rays", std::move(rays)},
          {"memory",
           {{"resolution_m", static_cast<double>(d->memory_resolution_m)},
            {"cells", std::move(cells)}}},
          {"path", std::move(trail)}};
      send(r.planner, wall_ns, j.dump());
    }
  }
}

void LiveFeed::publish_robots(std::uint64_t wall_ns, std::int64_t now_ns) {
  json list = json::array();
  for (const Robot& r : robots_) {
    if (r.slot_state == 0) continue;
    json row = {{"id", r.id}, {"age_s", static_cast<double>(now_ns - r.heard_ns) / 1e9}};
    if (r.have_status) {
      const transport::StatusSample& s = r.last_status;
      row.update({{"state", std::string(s.state.view())},
                  {"planner_status", std::string(s.planner_status.view())},
                  {"planner_mode", std::string(s.planner_mode.view())},
                  {"goal_active", s.goal_active},
                  {"goal_distance_m", finite_or(s.goal_distance_m, 0.0)},
                  {"cycles", s.cycles},
                  {"overruns", s.overruns},
                  {"commands", s.commands},
                  {"invalid_samples", s.invalid_samples},
                  {"stale_events", s.stale_events},
                  {"deadline_missed", s.deadline_missed},
                  {"compute_p99_us", s.compute.p99_us},
                  {"lateness_p99_us", s.lateness.p99_us},
                  {"last_error", std::string(s.last_error.view())},
                  {"status_age_s", static_cast<double>(now_ns - r.status_heard_ns) / 1e9}});
    } else {
      // Heard on some topic, but no fuzzynavd status yet (no daemon, or it has not seen it).
      row.update({{"state", "unknown"},
                  {"planner_status", ""},
                  {"planner_mode", r.have_debug ? std::string(core::to_string(r.mode)) : ""}});
    }
    list.push_back(std::move(row));
  }
  send(robots_channel_, wall_ns,
       json{{"stamp_ns", static_cast<std::int64_t>(wall_ns)}, {"robots", std::move(list)}}.dump());
}

std::string LiveFeed::robots_schema() {
  return json{{"$schema", "https://json-schema.org/draft/2020-12/schema"},
              {"title", "fuzzynav.Robots"},
              {"type", "object"},
              {"required", {"stamp_ns", "robots"}},
              {"properties",
               {{"stamp_ns", {{"type", "integer"}}},
                {"robots",
                 {{"type", "array"},
                  {"items",
                   {{"type", "object"},
                    {"required", {"id", "state", "age_s"}},
                    {"properties",
                     {{"id", {{"type", "string"}}},
                      {"state", {{"type", "string"}}},
                      {"planner_status", {{"type", "string"}}},
                      {"planner_mode", {{"type", "string"}}},
                      {"goal_active", {{"type", "boolean"}}},
                      {"goal_distance_m", {{"type", "number"}}},
                      {"cycles", {{"type", "integer"}}},
                      {"overruns", {{"type", "integer"}}},
                      {"commands", {{"type", "integer"}}},
                      {"invalid_samples", {{"type", "integer"}}},
                      {"stale_events", {{"type", "integer"}}},
                      {"deadline_missed", {{"type", "integer"}}},
                      {"compute_p99_us", {{"type", "number"}}},
                      {"lateness_p99_us", {{"type", "number"}}},
                      {"last_error", {{"type", "string"}}},
                      {"age_s", {{"type", "number"}}},
                      {"status_age_s", {{"type", "number"}}}}}}}}}}}}
      .dump();
}

std::string LiveFeed::planner_view_schema() {
  const json xy = {{"type", "object"},
                   {"required", {"x", "y"}},
                   {"properties", {{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}}}};
  const json pair = {
      {"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 2}};
  return json{
      {"$schema", "https://json-schema.org/draft/2020-12/schema"},
      {"title", "fuzzynav.PlannerView"},
      {"type", "object"},
      {"required",
       {"robot_id", "seq", "pose", "goal", "command", "state", "planner_status", "planner_mode",
        "goal_danger", "goal_attention", "lateness_us", "compute_us", "rays", "memory", "path"}},
      {"properties",
       {{"robot_id", {{"type", "string"}}},
        {"seq", {{"type", "integer"}}},
        {"stamp_ns", {{"type", "integer"}}},
        {"cycle", {{"type", "integer"}}},
        {"pose",
         {{"type", "object"},
          {"properties",
           {{"x", {{"type", "number"}}},
            {"y", {{"type", "number"}}},
            {"theta", {{"type", "number"}}}}}}},
        {"goal",
         {{"type", "object"},
          {"properties",
           {{"x", {{"type", "number"}}},
            {"y", {{"type", "number"}}},
            {"tolerance", {{"type", "number"}}},
            {"active", {{"type", "boolean"}}}}}}},
        {"subgoal", {{"oneOf", {xy, {{"type", "null"}}}}}},
        {"command",
         {{"type", "object"},
          {"properties",
           {{"linear", {{"type", "number"}}},
            {"angular", {{"type", "number"}}},
            {"steering", {{"type", "number"}}}}}}},
        {"state", {{"type", "string"}}},
        {"planner_status", {{"type", "string"}}},
        {"planner_mode", {{"type", "string"}}},
        {"goal_danger", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
        {"goal_attention", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
        {"max_danger", {{"type", "number"}}},
        {"goal_distance_m", {{"type", "number"}}},
        {"searches", {{"type", "integer"}}},
        {"trap_events", {{"type", "integer"}}},
        {"memory_points", {{"type", "integer"}}},
        {"lateness_us", {{"type", "number"}}},
        {"compute_us", {{"type", "number"}}},
        {"rays",
         {{"type", "array"},
          {"items",
           {{"type", "object"},
            {"required", {"ox", "oy", "x", "y", "danger", "steering", "valid"}},
            {"properties",
             {{"ox", {{"type", "number"}}},
              {"oy", {{"type", "number"}}},
              {"x", {{"type", "number"}}},
              {"y", {{"type", "number"}}},
              {"danger", {{"type", "number"}}},
              {"steering", {{"type", "number"}}},
              {"valid", {{"type", "boolean"}}},
              {"hit", {{"type", "boolean"}}}}}}}}},
        {"memory",
         {{"type", "object"},
          {"properties",
           {{"resolution_m", {{"type", "number"}}},
            {"cells", {{"type", "array"}, {"items", pair}}}}}}},
        {"path", {{"type", "array"}, {"items", pair}}}}}}
      .dump();
}

std::string LiveFeed::status_schema() {
  const json timing = {{"type", "object"},
                       {"properties",
                        {{"p50", {{"type", "number"}}},
                         {"p99", {{"type", "number"}}},
                         {"max", {{"type", "number"}}}}}};
  json props = json::object();
  for (const char* k : {"robot_id", "state", "planner_status", "planner_mode", "last_error"}) {
    props[k] = {{"type", "string"}};
  }
  for (const char* k : {"goal_active", "sonar_stale", "pose_stale"}) {
    props[k] = {{"type", "boolean"}};
  }
  for (const char* k :
       {"seq", "cycles", "overruns", "skipped_slots", "invalid_samples", "stale_events",
        "deadline_missed", "liveliness_lost", "commands", "records_dropped"}) {
    props[k] = {{"type", "integer"}};
  }
  props["goal_distance_m"] = {{"type", "number"}};
  for (const char* k : {"compute_us", "lateness_us", "latency_us"}) {
    props[k] = timing;
  }
  return json{{"$schema", "https://json-schema.org/draft/2020-12/schema"},
              {"title", "fuzzynav.PlannerStatus"},
              {"type", "object"},
              {"required", {"robot_id", "seq", "state"}},
              {"properties", props}}
      .dump();
}

}  // namespace fuzzynav::server::viz
