#include "sim_client/replay/replay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include "core/util/xml_escape.hpp"

namespace fuzzynav::replay {
namespace {

std::string number(double v) {
  std::array<char, 96> buf{};
  std::snprintf(buf.data(), buf.size(), "%.17g (%a)", v, v);
  return buf.data();
}

std::string fixed(double v, int digits) {
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", digits, v);
  return buf.data();
}

std::string command_text(const core::Command& c, core::PlannerStatus s) {
  return "linear " + number(c.linear_mps) + ", angular " + number(c.angular_radps) + ", steering " +
         number(c.steering) + ", status " + std::string(core::to_string(s));
}

}  // namespace

bool ReplayedCycle::differs() const {
  return !record::bitwise_equal(recorded, replayed) || recorded_status != replayed_status;
}

ReplayResult replay(const std::vector<ReplayPart>& parts) {
  ReplayResult r;
  struct RobotState {
    std::unique_ptr<core::PlannerState> state;
    const core::Planner* made_by = nullptr;
  };
  std::map<std::string, RobotState> robots;
  std::set<std::string> mid_run;
  std::size_t index = 0;
  for (const ReplayPart& part : parts) {
    const core::Planner& planner = *part.planner;
    for (const record::PlannerCycle& rec : *part.cycles) {
      const std::size_t i = index++;
      const std::uint8_t calls = rec.planner_calls;
      RobotState& robot = robots[rec.robot_id];
      std::unique_ptr<core::PlannerState>& state = robot.state;
      const bool known = (calls & (record::kCallFreshState | record::kCallReset)) != 0;
      const auto mark_mid_run = [&] {
        if (mid_run.insert(rec.robot_id).second &&
            std::find(r.mid_run_robots.begin(), r.mid_run_robots.end(), rec.robot_id) ==
                r.mid_run_robots.end()) {
          r.mid_run_robots.push_back(rec.robot_id);
        }
      };
      if (!state || (calls & record::kCallFreshState) != 0 || robot.made_by != &planner) {
        // A state is only ever used by the planner that made it: a configuration that changes
        // without kCallFreshState (files of different runs) starts afresh, state unknown.
        state = planner.make_state();
        robot.made_by = &planner;
        if (!known) {
          mark_mid_run();
        }
      }
      if (known) {
        mid_run.erase(rec.robot_id);  // its state is known again
      } else if (rec.dropped_before > 0) {
        mark_mid_run();  // cycles lost: its state is unknown from here
      }
      if ((calls & record::kCallReset) != 0) {
        planner.reset(*state);
      }
      if ((calls & record::kCallNewGoal) != 0) {
        planner.new_goal(*state, rec.goal, rec.now_ns);
      }
      if ((calls & record::kCallStopped) != 0) {
        planner.stopped(*state);
        ++r.stops;
      }
      if ((calls & record::kCallStep) == 0) {
        continue;
      }
      const core::PlannerOutput out = planner.step(rec.input(), *state, rec.now_ns);
      ReplayedCycle c;
      c.index = i;
      c.robot_id = rec.robot_id;
      c.now_ns = rec.now_ns;
      c.pose = rec.pose;
      c.recorded = rec.output.command;
      c.replayed = out.command;
      c.recorded_status = rec.output.status;
      c.replayed_status = out.status;
      c.mid_run = mid_run.contains(rec.robot_id);
      if (c.differs()) {
        if (c.mid_run) {
          ++r.differing_mid_run;
        } else {
          ++r.differing;
          if (!r.first_divergence) {
            r.first_divergence = r.cycles.size();
          }
        }
      }
      r.max_abs_delta_linear =
          std::max(r.max_abs_delta_linear, std::abs(c.replayed.linear_mps - c.recorded.linear_mps));
      r.max_abs_delta_angular = std::max(
          r.max_abs_delta_angular, std::abs(c.replayed.angular_radps - c.recorded.angular_radps));
      r.cycles.push_back(std::move(c));
    }
  }
  r.robots = robots.size();
  return r;
}

ReplayResult replay(const std::vector<record::PlannerCycle>& recording,
                    const core::Planner& planner) {
  return replay(std::vector<ReplayPart>{{&recording, &planner}});
}

std::string describe_divergence(const ReplayedCycle& c) {
  return "cycle " + std::to_string(c.index) + " (" + c.robot_id + ", now_ns " +
         std::to_string(c.now_ns) +
         "):\n  recorded: " + command_text(c.recorded, c.recorded_status) +
         "\n  replayed: " + command_text(c.replayed, c.replayed_status);
}

void write_markdown(std::ostream& out, const std::string& file, const std::string& config_label,
                    const ReplayResult& r) {
  out << "# fuzzynav-replay: " << file << "\n\n"
      << "Replayed with " << config_label << ".\n\n"
      << "| cycles | robots | differing cycles | max abs delta linear (m/s) | "
         "max abs delta angular (rad/s) |\n"
      << "|---:|---:|---:|---:|---:|\n"
      << "| " << r.cycles.size() << " | " << r.robots << " | " << r.differing << " | "
      << fixed(r.max_abs_delta_linear, 6) << " | " << fixed(r.max_abs_delta_angular, 6) << " |\n\n";
  if (r.stops > 0) {
    out << r.stops << " cycle(s) were safe stops of the loop (planner.stopped, no step).\n\n";
  }
  if (!r.mid_run_robots.empty()) {
    out << "Recorded from mid-run (no fresh state or reset in their first cycle: their planner "
           "state at the start is unknown, so they were replayed from a fresh one and their "
           "differences are counted apart):";
    for (const std::string& id : r.mid_run_robots) {
      out << ' ' << id;
    }
    out << "; " << r.differing_mid_run << " of their cycles differ.\n\n";
  }
  if (r.first_divergence) {
    const ReplayedCycle& c = r.cycles[*r.first_divergence];
    out << "First difference: " << describe_divergence(c) << "\n\n";
    out << "| cycle | robot | t (s) | recorded linear | replayed linear | recorded angular | "
           "replayed angular |\n|---:|---|---:|---:|---:|---:|---:|\n";
    std::size_t shown = 0;
    for (const ReplayedCycle& x : r.cycles) {
      if (!x.differs()) {
        continue;
      }
      if (++shown > 20) {
        out << "| ... | | | | | | |\n";
        break;
      }
      out << "| " << x.index << " | " << x.robot_id << " | "
          << fixed(static_cast<double>(x.now_ns) * 1e-9, 3) << " | "
          << fixed(x.recorded.linear_mps, 4) << " | " << fixed(x.replayed.linear_mps, 4) << " | "
          << fixed(x.recorded.angular_radps, 4) << " | " << fixed(x.replayed.angular_radps, 4)
          << " |\n";
    }
  } else {
    out << "Every command is bit-identical.\n";
  }
}

void write_svg(std::ostream& out, const std::string& file, const ReplayResult& r) {
  constexpr double kW = 900, kPlotH = 200, kLeft = 60, kRight = 20, kTop = 40, kGap = 50;
  double t_max = 1e-9;
  double lin_max = 1e-9, ang_max = 1e-9;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  bool first = true;
  for (const ReplayedCycle& c : r.cycles) {
    t_max = std::max(t_max, static_cast<double>(c.now_ns) * 1e-9);
    for (const core::Command* k : {&c.recorded, &c.replayed}) {
      if (std::isfinite(k->linear_mps)) {
        lin_max = std::max(lin_max, std::abs(k->linear_mps));
      }
      if (std::isfinite(k->angular_radps)) {
        ang_max = std::max(ang_max, std::abs(k->angular_radps));
      }
    }
    if (first) {
      x_min = x_max = c.pose.x_m;
      y_min = y_max = c.pose.y_m;
      first = false;
    }
    x_min = std::min(x_min, c.pose.x_m);
    x_max = std::max(x_max, c.pose.x_m);
    y_min = std::min(y_min, c.pose.y_m);
    y_max = std::max(y_max, c.pose.y_m);
  }
  const double plot_w = kW - kLeft - kRight;
  const double path_h = 300;
  const double height = kTop + 2 * (kPlotH + kGap) + path_h + kGap;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << kLeft << "\" y=\"20\">fuzzynav-replay " << core::util::xml_escape(file)
      << ": recorded (blue) vs"
      << " replayed (red), " << r.differing << " of " << r.cycles.size()
      << " cycles differ</text>\n";
  const auto trace = [&](double top, double scale, const char* label, auto value) {
    const double mid = top + kPlotH / 2;
    out << "<rect x=\"" << kLeft << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
        << kPlotH << "\" fill=\"none\" stroke=\"#999\"/>\n"
        << "<line x1=\"" << kLeft << "\" y1=\"" << mid << "\" x2=\"" << kLeft + plot_w << "\" y2=\""
        << mid << "\" stroke=\"#ddd\"/>\n"
        << "<text x=\"" << kLeft << "\" y=\"" << top - 6 << "\">" << label << " (±"
        << fixed(scale, 3) << "), time 0.." << fixed(t_max, 1) << " s</text>\n";
    for (int which = 0; which < 2; ++which) {
      out << "<polyline fill=\"none\" stroke=\"" << (which == 0 ? "#1f5fbf" : "#d0302a")
          << "\" stroke-width=\"" << (which == 0 ? 2.5 : 1.2) << "\" points=\"";
      for (const ReplayedCycle& c : r.cycles) {
        const double v = value(which == 0 ? c.recorded : c.replayed);
        if (!std::isfinite(v)) {
          continue;
        }
        out << fixed(kLeft + plot_w * static_cast<double>(c.now_ns) * 1e-9 / t_max, 2) << ','
            << fixed(mid - (kPlotH / 2) * v / scale, 2) << ' ';
      }
      out << "\"/>\n";
    }
  };
  trace(kTop + 10, lin_max, "linear m/s", [](const core::Command& c) { return c.linear_mps; });
  trace(kTop + 10 + kPlotH + kGap, ang_max, "angular rad/s",
        [](const core::Command& c) { return c.angular_radps; });
  const double path_top = kTop + 10 + 2 * (kPlotH + kGap);
  const double span = std::max({x_max - x_min, y_max - y_min, 1e-6});
  const double s = std::min(plot_w, path_h) / span;
  out << "<text x=\"" << kLeft << "\" y=\"" << path_top - 6 << "\">recorded path (world frame, "
      << fixed(span, 2) << " m across)</text>\n"
      << "<polyline fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\" points=\"";
  for (const ReplayedCycle& c : r.cycles) {
    out << fixed(kLeft + (c.pose.x_m - x_min) * s, 2) << ','
        << fixed(path_top + path_h - (c.pose.y_m - y_min) * s, 2) << ' ';
  }
  out << "\"/>\n</svg>\n";
}

}  // namespace fuzzynav::replay
