// The recording link: make_inproc_link over a planner that forwards every call to the real one
// and writes each step (input, now_ns, output) to the recording.
#include "sim_client/link/recording_link.hpp"

#include <exception>
#include <optional>
#include <stdexcept>

#include "server/record/planner_cycle.hpp"
#include "server/record/recorded_config.hpp"

namespace fuzzynav::sim {
namespace {

class RecordingPlanner final : public core::Planner {
 public:
  RecordingPlanner(const core::Planner& inner, const core::PlannerConfig& config,
                   const std::string& path, const std::string& robot_id)
      : inner_(inner) {
    writer_.emplace(path, robot_id, record::planner_config_metadata(config));
  }

  std::unique_ptr<core::PlannerState> make_state() const override { return inner_.make_state(); }

  // Records on the caller's thread (the simulation is not real-time). A write error is kept
  // and rethrown by rethrow_error(): step() itself never throws.
  core::PlannerOutput step(const core::PlannerInput& input, core::PlannerState& state,
                           std::int64_t now_ns) const noexcept override {
    const core::PlannerOutput out = inner_.step(input, state, now_ns);
    if (writer_ && !error_) {
      try {
        writer_->write(input, out, now_ns);
      } catch (...) {
        error_ = std::current_exception();
      }
    }
    return out;
  }

  void new_goal(core::PlannerState& state, const core::Goal& goal,
                std::int64_t now_ns) const noexcept override {
    inner_.new_goal(state, goal, now_ns);
  }
  void stopped(core::PlannerState& state) const noexcept override { inner_.stopped(state); }
  void reset(core::PlannerState& state) const noexcept override { inner_.reset(state); }
  std::string_view name() const noexcept override { return inner_.name(); }

  void rethrow_error() const {
    if (error_) {
      std::rethrow_exception(error_);
    }
  }
  void close() {
    if (writer_ && !error_) {
      writer_->close();
    }
  }

 private:
  const core::Planner& inner_;
  mutable std::optional<record::PlannerCycleWriter> writer_;
  mutable std::exception_ptr error_;
};

class RecordingInprocLink final : public PlannerLink {
 public:
  RecordingInprocLink(const core::Planner& planner, const core::PlannerConfig& config,
                      const std::string& path, const std::string& robot_id)
      : recorder_(planner, config, path, robot_id), link_(make_inproc_link(recorder_)) {}

  void start(const EpisodeSetup& setup) override { link_->start(setup); }

  // Throws what writing the recording threw (McapError: disk full, ...).
  LinkCommand exchange(const SensorFrame& frame, const RobotSnapshot& robot, const core::Goal& goal,
                       std::int64_t sim_time_ns) override {
    const LinkCommand cmd = link_->exchange(frame, robot, goal, sim_time_ns);
    recorder_.rethrow_error();
    return cmd;
  }

  void finish() noexcept override {
    link_->finish();
    try {
      recorder_.close();
    } catch (...) {  // NOLINT(bugprone-empty-catch): finish() never throws; the file stays
    }                // readable up to its last complete chunk
  }

  [[nodiscard]] std::string_view name() const noexcept override { return link_->name(); }

 private:
  RecordingPlanner recorder_;
  std::unique_ptr<PlannerLink> link_;
};

}  // namespace

std::unique_ptr<PlannerLink> make_recording_inproc_link(const core::Planner& planner,
                                                        const core::PlannerConfig& config,
                                                        const std::string& path,
                                                        const std::string& robot_id) {
  return std::make_unique<RecordingInprocLink>(planner, config, path, robot_id);
}

}  // namespace fuzzynav::sim
