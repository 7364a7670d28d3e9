#include "sim_client/app/bench.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "core/planner/planner_factory.hpp"
#include "sim_client/link/link.hpp"

namespace fuzzynav::sim {

std::vector<World> load_worlds(const std::vector<std::string>& paths) {
  std::vector<World> worlds;
  for (const std::string& p : paths) {
    if (std::filesystem::is_directory(p)) {
      std::vector<std::string> files;
      for (const auto& entry : std::filesystem::directory_iterator(p)) {
        if (entry.is_regular_file() && entry.path().extension() == ".txt") {
          files.push_back(entry.path().string());
        }
      }
      std::sort(files.begin(), files.end());
      if (files.empty()) {
        throw WorldError(p + ":0: no *.txt world files in this folder");
      }
      for (const std::string& f : files) {
        worlds.push_back(load_world(f));
      }
    } else {
      worlds.push_back(load_world(p));
    }
  }
  return worlds;
}

std::uint64_t episode_seed(std::uint64_t base, std::size_t world_index, int run) {
  return base * 1'000'003ULL + static_cast<std::uint64_t>(world_index) * 1'009ULL +
         static_cast<std::uint64_t>(run);
}

namespace {

struct Job {
  std::size_t world;
  std::size_t planner;
  std::size_t sensor;
  int run;
};

// One thread's planners, built on first use per configuration and robot radius (a planner
// may size itself from the radius at construction).
class PlannerCache {
 public:
  explicit PlannerCache(const BenchPlan& plan) : plan_(plan) {}

  const core::Planner& get(std::size_t planner, double radius_m) {
    auto& slot = planners_[{planner, radius_m}];
    if (!slot) {
      core::PlannerConfig c = plan_.planner_base;
      c.kind = plan_.planners[planner].kind;
      c.mode = plan_.planners[planner].mode;
      c.limits.radius_m = radius_m;
      slot = core::make_planner(c);
    }
    return *slot;
  }

 private:
  const BenchPlan& plan_;
  std::map<std::pair<std::size_t, double>, std::unique_ptr<core::Planner>> planners_;
};

}  // namespace

BenchResult run_bench(const BenchPlan& plan, const EpisodeSink& sink,
                      const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<ObstacleMap> maps;
  maps.reserve(plan.worlds.size());
  for (const World& w : plan.worlds) {
    maps.emplace_back(w);
  }

  std::vector<Job> jobs;
  for (std::size_t w = 0; w < plan.worlds.size(); ++w) {
    for (std::size_t p = 0; p < plan.planners.size(); ++p) {
      for (std::size_t s = 0; s < plan.sensors.size(); ++s) {
        for (int run = 0; run < plan.runs; ++run) {
          jobs.push_back({w, p, s, run});
        }
      }
    }
  }
  BenchResult result;
  result.episodes.resize(jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;

  const auto worker = [&] {
    PlannerCache cache(plan);
    try {
      for (std::size_t i = next++; i < jobs.size() && !failed; i = next++) {
        const Job& job = jobs[i];
        const World& world = plan.worlds[job.world];
        EpisodeSpec spec;
        spec.world = &world;
        spec.map = &maps[job.world];
        spec.sensor = &plan.sensors[job.sensor];
        spec.limits = plan.planner_base.limits;
        spec.config = plan.episode;
        spec.planner_label = plan.planners[job.planner].label;
        spec.seed = episode_seed(plan.seed, job.world, job.run);
        const double radius = world.robot_radius_m.value_or(spec.limits.radius_m);
        const auto link = make_inproc_link(cache.get(job.planner, radius));
        EpisodeResult r = run_episode(spec, *link);
        if (sink) {
          sink(world, r);
        }
        r.path.clear();
        r.path.shrink_to_fit();
        result.episodes[i] = std::move(r);
        ++done;
      }
    } catch (...) {
      const std::lock_guard lock(error_mutex);
      if (!error) {
        error = std::current_exception();
      }
      failed = true;
    }
  };

  const auto start = std::chrono::steady_clock::now();
  {
    std::vector<std::jthread> threads;
    const int n = std::clamp(plan.jobs, 1, 256);
    threads.reserve(static_cast<std::size_t>(n));
    for (int t = 0; t < n; ++t) {
      threads.emplace_back(worker);
    }
    while (done < jobs.size() && !failed) {
      if (progress) {
        progress(done, jobs.size());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  if (error) {
    std::rethrow_exception(error);
  }
  if (progress) {
    progress(done, jobs.size());
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const EpisodeResult& r : result.episodes) {
    result.sim_time_s += r.sim_time_s;
  }
  return result;
}

}  // namespace fuzzynav::sim
