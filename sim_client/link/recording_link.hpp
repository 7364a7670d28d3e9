#pragma once
// fuzzynav-sim run --record FILE.mcap (issue 20): the in-process link, lockstep like
// make_inproc_link, that also records every planner cycle (input, now_ns, output and
// diagnostics) with the planner configuration to an MCAP file (server/record/planner_cycle.hpp),
// on the episode's own thread (the simulation is not real-time).
#include <memory>
#include <string>

#include "core/planner/planner.hpp"
#include "core/planner/planner_config.hpp"
#include "sim_client/link/link.hpp"

namespace fuzzynav::sim {

// The file is created at once (throws McapError or std::runtime_error when it cannot be, or a
// file of `config` cannot be read) and closed by finish() or the link's destructor. The
// planner must be make_planner(config) and outlive the link.
std::unique_ptr<PlannerLink> make_recording_inproc_link(const core::Planner& planner,
                                                        const core::PlannerConfig& config,
                                                        const std::string& path,
                                                        const std::string& robot_id);

}  // namespace fuzzynav::sim
