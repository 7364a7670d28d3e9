#include "server/transport/transport.hpp"

#include <cstdio>

namespace fuzzynav::server::transport {

namespace {

constexpr std::int64_t kDrainTimeoutNs = 500'000'000;
// Reliable samples (the final stop of a shutdown) reach their readers before we vanish.
constexpr std::int64_t kAckTimeoutNs = 500'000'000;
constexpr std::int64_t kRobotAckTimeoutNs = 100'000'000;  // per robot partition

OutboxOptions outbox_options(const TransportOptions& o) {
  OutboxOptions out;
  out.role = o.role;
  out.max_robots = o.max_robots;
  out.reply_on_receive = o.reply_on_receive;
  out.hop_trace = o.hop_trace;
  return out;
}

}  // namespace

Transport::Transport(const TransportOptions& options)
    : options_(options),
      inbox_(options.role, options.max_robots, counters_, options.share),
      outbox_(outbox_options(options), counters_) {
  if (options.max_robots == 0) {
    throw TransportError("transport: max_robots must be at least 1");
  }
  inbox_.reply_through(&outbox_);
}

Transport::~Transport() = default;

std::string Transport::topic_name(Topic topic) const {
  std::string names;
  for (const Endpoint& e : plan_.endpoints) {
    if (e.topic == topic && names.find(e.name) == std::string::npos) {
      names += (names.empty() ? "" : ", ") + e.name;
    }
  }
  return names.empty() ? options_.topic_prefix + "/" + std::string(to_string(topic)) : names;
}

std::size_t Transport::matched(Topic topic) const noexcept {
  return matched_of(topic, nullptr);
}

std::size_t Transport::matched(Topic topic, std::string_view robot_id) const noexcept {
  return matched_of(topic, &robot_id);
}

std::size_t Transport::matched_of(Topic topic, const std::string_view* robot_id) const noexcept {
  std::size_t n = 0;
  if (matched_ != nullptr) {
    for (std::size_t e = 0; e < plan_.endpoints.size(); ++e) {
      const Endpoint& ep = plan_.endpoints[e];
      if (ep.topic == topic &&
          (robot_id == nullptr || !ep.robot || plan_.robots[*ep.robot] == *robot_id)) {
        n += matched_[e].load(std::memory_order_relaxed);
      }
    }
  }
  return n;
}

void Transport::set_matched(std::size_t e, std::size_t current) noexcept {
  matched_[e].store(current, std::memory_order_relaxed);
}

void Transport::start() {
  if (started_) {
    return;
  }
  const std::string backend(backend_name());
  try {
    plan_ = plan_endpoints(options_);
  } catch (const TransportError& e) {
    throw TransportError(backend + ": " + e.what());
  }
  served_ = std::make_unique<realtime::IdIndex>(plan_.robots.size());
  for (std::size_t r = 0; r < plan_.robots.size(); ++r) {
    served_->insert(r, plan_.robots[r]);
  }
  matched_ = std::make_unique<std::atomic<std::size_t>[]>(plan_.endpoints.size());
  open();
  try {
    create_all();
  } catch (...) {
    close();
    throw;
  }
  outbox_.start(*this);
  started_ = true;
}

void Transport::create_all() {
  const SecurityOptions& security = options_.security;
  const std::string where = options_.qos_file.empty() ? "(no QoS file)" : options_.qos_file;
  for (std::size_t e = 0; e < plan_.endpoints.size(); ++e) {
    if (create(e)) {
      continue;
    }
    const Endpoint& ep = plan_.endpoints[e];
    const bool writer = ep.direction == Direction::kWriter;
    const std::string& name = ep.name;
    // A robot's own writers carry its robot index in the ROS 2 profile, and an operator's goal
    // writers theirs with the binding: skippable too (the service's per-robot writers never).
    if (writer && (!ep.robot || options_.role != Role::kService) && security.enabled &&
        security.skip_denied_writers) {
      std::fprintf(stderr, "%s: no writer for %s (refused by %s); its samples are dropped\n",
                   std::string(backend_name()).c_str(), name.c_str(), security.permissions.c_str());
      continue;
    }
    std::string what = std::string(backend_name()) + ": " + where + ": cannot create the " + name +
                       (writer ? " writer" : " reader");
    if (ep.wire == Wire::kFuzzynav) {
      what += " (profile " + qos_profile_name(options_, ep.topic, ep.direction) + ")";
    }
    if (!ep.partition.empty()) {
      what += " in partition '" + ep.partition + "'";
    }
    if (security.enabled) {
      what += "; do the permissions " + security.permissions + " allow " +
              (writer ? "publishing" : "subscribing to") + " it" +
              (ep.partition.empty() ? "" : " in that partition") + "?";
    }
    throw TransportError(what);
  }
}

void Transport::stop() noexcept {
  if (!started_) {
    return;
  }
  started_ = false;
  outbox_.stop(kDrainTimeoutNs);
  for (std::size_t e = 0; e < plan_.endpoints.size(); ++e) {
    const Endpoint& ep = plan_.endpoints[e];
    if (ep.direction == Direction::kWriter) {
      wait_acknowledged(e, ep.robot ? kRobotAckTimeoutNs : kAckTimeoutNs);
    }
  }
  close();
  for (std::size_t e = 0; e < plan_.endpoints.size(); ++e) {
    matched_[e].store(0, std::memory_order_relaxed);
  }
}

std::string qos_profile_name(const TransportOptions& options, Topic topic, Direction direction) {
  const bool exclusive = topic == Topic::kCommand && options.exclusive_commands;
  return std::string(to_string(topic)) + (exclusive ? "_exclusive" : "") +
         (direction == Direction::kWriter ? "_writer" : "_reader");
}

void Transport::note_command(RobotState state) noexcept {
  const std::int64_t now = realtime::monotonic_now_ns();
  const std::int64_t last = last_command_ns_.exchange(now, std::memory_order_relaxed);
  if (last > 0) {
    const std::int64_t gap = now - last;
    std::int64_t longest = longest_command_gap_ns_.load(std::memory_order_relaxed);
    while (gap > longest && !longest_command_gap_ns_.compare_exchange_weak(
                                longest, gap, std::memory_order_relaxed)) {
    }
  }
  commands_received_.fetch_add(1, std::memory_order_relaxed);
  if (state == RobotState::kStale) {
    stale_commands_.fetch_add(1, std::memory_order_relaxed);
  }
}

CommandArrivals Transport::command_arrivals() const noexcept {
  CommandArrivals a;
  a.received = commands_received_.load(std::memory_order_relaxed);
  a.stale = stale_commands_.load(std::memory_order_relaxed);
  a.longest_gap_ns = longest_command_gap_ns_.load(std::memory_order_relaxed);
  a.last_ns = last_command_ns_.load(std::memory_order_relaxed);
  a.since_ns = arrivals_since_ns_.load(std::memory_order_relaxed);
  return a;
}

void Transport::reset_command_arrivals() noexcept {
  commands_received_.store(0, std::memory_order_relaxed);
  stale_commands_.store(0, std::memory_order_relaxed);
  longest_command_gap_ns_.store(0, std::memory_order_relaxed);
  last_command_ns_.store(0, std::memory_order_relaxed);
  arrivals_since_ns_.store(realtime::monotonic_now_ns(), std::memory_order_relaxed);
}

void Transport::refuse(std::size_t e, std::string_view robot_id) noexcept {
  const std::uint64_t n = counters_.add(&EventCounters::identity_mismatches);
  if (n != 1 && n % 1000 != 0) {
    return;  // the first and every 1000th: a flood cannot fill the log
  }
  const Endpoint& ep = plan_.endpoints[e];
  const std::string_view backend = backend_name();
  const std::string_view topic = to_string(ep.topic);
  std::fprintf(stderr,
               "%.*s: refused %.*s keyed '%.*s' from robot partition '%.*s' (identity "
               "mismatch, %llu so far)\n",
               static_cast<int>(backend.size()), backend.data(), static_cast<int>(topic.size()),
               topic.data(), static_cast<int>(robot_id.size()), robot_id.data(),
               static_cast<int>(ep.partition.size()), ep.partition.data(),
               static_cast<unsigned long long>(n));
}

template <class Sample>
bool Transport::write_shared(const Sample& s) {
  constexpr std::size_t t = index(kTopicOf<Sample>);
  if (const auto& e = plan_.writer[t]) {
    return send(*e, s);
  }
  // Per-robot writers; a robot without one is counted as a failed write.
  if (plan_.robot_writer[t].empty()) {
    return false;
  }
  const auto robot = served_->find(s.robot_id.view());
  return robot && send(plan_.robot_writer[t][*robot], s);
}

bool Transport::write(const SonarSample& s) {
  return write_shared(s);
}
bool Transport::write(const PoseSample& s) {
  return write_shared(s);
}
bool Transport::write(const GoalSample& s) {
  return write_shared(s);
}
bool Transport::write(const StatusSample& s) {
  return write_shared(s);
}
bool Transport::write(const CommandSample& s) {
  return write_shared(s);
}
bool Transport::write(const DebugSample& s) {
  return write_shared(s);
}

}  // namespace fuzzynav::server::transport
