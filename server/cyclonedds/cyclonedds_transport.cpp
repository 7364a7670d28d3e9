// The Cyclone DDS backend of the transport (C API, idlc types): the same topics, keys, QoS and
// events as server/fastdds/, with QoS and network settings from config/qos/cyclonedds.xml.
// Listener callbacks run on Cyclone's receive threads and deliver into the lock-free tables;
// the base class's publisher thread, or in event mode the listener whose scan woke the control
// thread (one at a time), makes every dds_write.

#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzynav_msgs.h"
#include "server/cyclonedds/cyclone_config.hpp"
#include "server/transport/backends.hpp"
#include "server/transport/config_search.hpp"

namespace fuzzynav::server::cyclonedds {

using transport::Topic;
using transport::TransportError;

static_assert(fuzzynav_msg_kMaxReadings == core::kMaxReadings);
static_assert(sizeof(fuzzynav_msg_SonarScan::robot_id) == transport::kMaxRobotIdLength + 1);
static_assert(sizeof(fuzzynav_msg_PlannerStatus::state) == transport::kMaxLabelLength + 1);
static_assert(sizeof(fuzzynav_msg_PlannerStatus::last_error) == transport::kMaxErrorLength + 1);

namespace {

constexpr auto kIndex = [](Topic t) { return static_cast<std::size_t>(t); };
constexpr std::int64_t kDrainTimeoutNs = 500'000'000;
constexpr dds_duration_t kAckTimeout = DDS_MSECS(500);
// A flood cannot pin a listener thread in one callback forever.
constexpr int kMaxTakesPerCallback = 1024;

std::string error_text(dds_return_t rc) {
  return dds_strretcode(rc < 0 ? rc : -rc);
}

dds_duration_t to_duration(double seconds) {
  return std::isinf(seconds) ? DDS_INFINITY
                             : static_cast<dds_duration_t>(std::llround(seconds * 1e9));
}

// The wire's char[N] is NUL-terminated by Cyclone; never read past it anyway.
template <std::size_t N>
std::string_view view(const char (&chars)[N]) {
  return {chars, strnlen(chars, N)};
}

template <std::size_t N, class Fixed>
void copy_to(char (&out)[N], const Fixed& in) {
  static_assert(Fixed::kCapacity < N);
  std::memcpy(out, in.c_str(), in.size() + 1);
}

// One Cyclone domain per domain id and process, created from the config text and shared by
// every transport of the process (a test runs a service and a robot side by side).
class DomainRegistry {
 public:
  static DomainRegistry& instance() {
    static DomainRegistry registry;
    return registry;
  }

  void acquire(int domain_id, const CycloneConfig& config) {
    const std::lock_guard lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it != domains_.end()) {
      if (it->second.xml != config.domain_xml) {
        throw TransportError(config.path + ": Cyclone DDS domain " + std::to_string(domain_id) +
                             " already runs in this process with another configuration");
      }
      ++it->second.users;
      return;
    }
    const dds_entity_t handle =
        dds_create_domain(static_cast<dds_domainid_t>(domain_id), config.domain_xml.c_str());
    if (handle < 0) {
      throw TransportError(config.path + ": Cyclone DDS rejected the <CycloneDDS> configuration " +
                           "for domain " + std::to_string(domain_id) + " (" + error_text(handle) +
                           "; its log above says why)");
    }
    domains_.emplace(domain_id, Entry{handle, config.domain_xml, 1});
  }

  void release(int domain_id) noexcept {
    const std::lock_guard lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it != domains_.end() && --it->second.users == 0) {
      (void)dds_delete(it->second.handle);
      domains_.erase(it);
    }
  }

 private:
  struct Entry {
    dds_entity_t handle;
    std::string xml;
    int users;
  };
  std::mutex mutex_;
  std::map<int, Entry> domains_;
};

dds_qos_t* make_qos(const EndpointQos& q, bool writer) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       q.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                               : DDS_RELIABILITY_BEST_EFFORT,
                       to_duration(writer ? q.max_blocking_s : 0.1));
  dds_qset_durability(qos, q.durability == Durability::kTransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.history_depth);
  dds_qset_deadline(qos, to_duration(q.deadline_s));
  dds_liveliness_kind_t kind = DDS_LIVELINESS_AUTOMATIC;
  if (q.liveliness == Liveliness::kManualByParticipant) {
    kind = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
  } else if (q.liveliness == Liveliness::kManualByTopic) {
    kind = DDS_LIVELINESS_MANUAL_BY_TOPIC;
  }
  dds_qset_liveliness(qos, kind, to_duration(q.lease_s));
  // @final types: plain XCDR1, which Fast DDS 2.9 reads and writes.
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

// DDS Security by participant QoS properties (Cyclone reads the same names as its <Security>
// XML section). The builtin plugins are shared libraries; Debian installs them beside libddsc
// in a private folder that the build found (FUZZYNAV_CYCLONE_SECURITY_DIR).
void add_security_properties(dds_qos_t* qos, const transport::SecurityOptions& s) {
  const std::string problem = transport::security_files_problem(s);
  if (!problem.empty()) {
    throw TransportError("cyclonedds: DDS Security: " + problem);
  }
  const std::filesystem::path dir = FUZZYNAV_CYCLONE_SECURITY_DIR;
  struct Plugin {
    const char* kind;  // property prefix
    const char* library;
    const char* init;
    const char* finalize;
  };
  for (const Plugin& p :
       {Plugin{"auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication"},
        Plugin{"access", "libdds_security_ac.so", "init_access_control", "finalize_access_control"},
        Plugin{"crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto"}}) {
    const std::filesystem::path library = dir / p.library;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(library, ec)) {
      throw TransportError("cyclonedds: DDS Security plugin " + library.string() +
                           " is not installed (Debian: libddsc0debian)");
    }
    const std::string prefix = std::string("dds.sec.") + p.kind + ".library.";
    dds_qset_prop(qos, (prefix + "path").c_str(), library.c_str());
    dds_qset_prop(qos, (prefix + "init").c_str(), p.init);
    dds_qset_prop(qos, (prefix + "finalize").c_str(), p.finalize);
  }
  auto uri = [](const std::string& path) {
    return "file:" + std::filesystem::absolute(path).lexically_normal().string();
  };
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", uri(s.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", uri(s.identity_certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", uri(s.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", uri(s.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", uri(s.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", uri(s.permissions).c_str());
}

void attach(dds_sequence_fuzzynav_msg_RangeReading& seq,
            std::array<fuzzynav_msg_RangeReading, fuzzynav_msg_kMaxReadings>& buffer) {
  seq._buffer = buffer.data();
  seq._maximum = fuzzynav_msg_kMaxReadings;
  seq._length = 0;
  seq._release = false;
}

}  // namespace

// With the per-robot binding (SecurityOptions::bind_robots), the service reads sonar and pose
// and writes commands through one publisher and one subscriber per robot, in the partition
// named after it; the robot role puts all its endpoints in its own partition.
class CycloneDdsTransport final : public transport::Transport {
 public:
  explicit CycloneDdsTransport(const transport::TransportOptions& options) : Transport(options) {
    // Sonar sequences lend fixed buffers of the IDL bound: Cyclone deserialises into them in
    // place and would reallocate only beyond _maximum, which the bound already rejects.
    attach(sonar_in_.readings, sonar_in_buffer_);
    attach(sonar_out_.readings, sonar_out_buffer_);
  }
  ~CycloneDdsTransport() override { CycloneDdsTransport::stop(); }
  CycloneDdsTransport(const CycloneDdsTransport&) = delete;
  CycloneDdsTransport& operator=(const CycloneDdsTransport&) = delete;

  void start() override;
  void stop() noexcept override;
  [[nodiscard]] std::string_view backend_name() const noexcept override { return "cyclonedds"; }
  [[nodiscard]] std::size_t matched(Topic topic) const noexcept override {
    return matched_[kIndex(topic)].load(std::memory_order_relaxed);
  }

 protected:
  bool write(const transport::SonarSample& s) override;
  bool write(const transport::PoseSample& s) override;
  bool write(const transport::GoalSample& s) override;
  bool write(const transport::CommandSample& s) override;
  bool write(const transport::StatusSample& s) override;

 private:
  struct RobotEndpoints;
  // The listener argument of one endpoint; `robot` is set on a robot partition's endpoints.
  struct Endpoint {
    CycloneDdsTransport* owner = nullptr;
    Topic topic = Topic::kSonar;
    RobotEndpoints* robot = nullptr;
  };
  using ReadingBuffer = std::array<fuzzynav_msg_RangeReading, fuzzynav_msg_kMaxReadings>;
  // The endpoints of one robot's partition (service role with the binding), with receive
  // scratch of their own: Cyclone may run two readers' listeners at once.
  struct RobotEndpoints {
    std::string id;
    dds_entity_t command_writer = 0;
    Endpoint command{};
    Endpoint sonar{};
    Endpoint pose{};
    fuzzynav_msg_SonarScan sonar_in{};
    ReadingBuffer sonar_in_buffer{};
    fuzzynav_msg_Pose2D pose_in{};
  };

  // Topics read or written per robot partition by the service when the binding is on.
  [[nodiscard]] bool per_robot(Topic topic) const noexcept {
    return options().role == transport::Role::kService &&
           transport::robot_binding(options().security) &&
           (topic == Topic::kSonar || topic == Topic::kPose || topic == Topic::kCommand);
  }
  void refuse(Topic topic, std::string_view partition, std::string_view robot_id) noexcept {
    transport::log_refused_sample(backend_name(), transport::to_string(topic), partition, robot_id,
                                  count_identity_mismatch());
  }
  void create_robot_endpoints();
  [[nodiscard]] dds_entity_t command_writer(std::string_view robot_id) const noexcept;
  static void count_matched(const Endpoint& e, std::uint32_t current, std::int32_t change) noexcept;

  void create_endpoints(Topic topic, const dds_topic_descriptor_t& descriptor);
  static dds_listener_t* make_listener(Endpoint& e, bool writer);
  void tear_down() noexcept;
  void take_all(Topic topic, dds_entity_t reader);
  bool write_msg(Topic topic, const void* msg) const;

  // `robot` not empty: the reader of that robot's partition, which takes only its samples.
  void on_sonar(dds_entity_t reader, fuzzynav_msg_SonarScan& scratch, std::string_view robot);
  void on_pose(dds_entity_t reader, fuzzynav_msg_Pose2D& scratch, std::string_view robot);
  void on_goal(dds_entity_t reader);
  void on_command(dds_entity_t reader);
  void on_status(dds_entity_t reader);

  // --- C callbacks: arg is the Endpoint ---
  static void on_data_available(dds_entity_t reader, void* arg);
  static void on_subscription_matched(dds_entity_t, dds_subscription_matched_status_t s, void* arg);
  static void on_publication_matched(dds_entity_t, dds_publication_matched_status_t s, void* arg);
  static void on_requested_deadline_missed(dds_entity_t, dds_requested_deadline_missed_status_t s,
                                           void* arg);
  static void on_offered_deadline_missed(dds_entity_t, dds_offered_deadline_missed_status_t s,
                                         void* arg);
  static void on_liveliness_lost(dds_entity_t, dds_liveliness_lost_status_t s, void* arg);
  static void on_liveliness_changed(dds_entity_t, dds_liveliness_changed_status_t s, void* arg);
  static void on_sample_lost(dds_entity_t, dds_sample_lost_status_t s, void* arg);

  CycloneConfig config_;
  bool domain_acquired_ = false;
  dds_entity_t participant_ = 0;
  std::array<dds_entity_t, transport::kTopicCount> writers_{};
  std::array<dds_entity_t, transport::kTopicCount> readers_{};
  std::array<Endpoint, transport::kTopicCount> endpoints_{};
  std::array<std::atomic<std::size_t>, transport::kTopicCount> matched_{};
  std::array<dds_entity_t, transport::kTopicCount> topics_{};
  // Parents of the default endpoints: the participant, or the robot role's partition.
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
  std::vector<std::unique_ptr<RobotEndpoints>> robots_;

  // Receive scratch, one per topic: only that topic's listener thread touches it.
  fuzzynav_msg_SonarScan sonar_in_{};
  fuzzynav_msg_Pose2D pose_in_{};
  fuzzynav_msg_Goal goal_in_{};
  fuzzynav_msg_SteeringCommand command_in_{};
  fuzzynav_msg_PlannerStatus status_in_{};
  // Send scratch of the publisher thread (the only writer caller).
  fuzzynav_msg_SonarScan sonar_out_{};
  fuzzynav_msg_Pose2D pose_out_{};
  fuzzynav_msg_Goal goal_out_{};
  fuzzynav_msg_SteeringCommand command_out_{};
  fuzzynav_msg_PlannerStatus status_out_{};
  ReadingBuffer sonar_in_buffer_{};
  ReadingBuffer sonar_out_buffer_{};
  bool started_ = false;
};

void CycloneDdsTransport::start() {
  if (started_) {
    return;
  }
  std::string path = options().qos_file;
  if (path.empty()) {
    path = transport::default_qos_file("cyclonedds");
    if (path.empty()) {
      throw TransportError(
          "cyclonedds: no configuration given (dds.cyclonedds_config) and no installed "
          "qos/cyclonedds.xml found");
    }
  }
  config_ = load_cyclone_config(path);
  DomainRegistry::instance().acquire(options().domain_id, config_);
  domain_acquired_ = true;
  try {
    const transport::SecurityOptions& security = options().security;
    dds_qos_t* pqos = dds_create_qos();
    dds_qset_entity_name(pqos, options().participant_name.c_str());
    try {
      if (security.enabled) {
        add_security_properties(pqos, security);
      }
    } catch (...) {
      dds_delete_qos(pqos);
      throw;
    }
    participant_ =
        dds_create_participant(static_cast<dds_domainid_t>(options().domain_id), pqos, nullptr);
    dds_delete_qos(pqos);
    if (participant_ < 0) {
      throw TransportError(
          "cyclonedds: cannot create a participant on domain " +
          std::to_string(options().domain_id) + " (" + error_text(participant_) + ")" +
          (security.enabled
               ? ": DDS Security refused the identity (" + security.identity_certificate +
                     "), governance (" + security.governance + ") or permissions (" +
                     security.permissions + "); the Cyclone log above says which"
               : ""));
    }
    publisher_ = participant_;
    subscriber_ = participant_;
    if (options().role == transport::Role::kRobot && transport::robot_binding(security)) {
      const std::string problem = transport::robot_partition_problem(security.partition);
      if (!problem.empty()) {
        throw TransportError("cyclonedds: DDS Security robot binding: " + problem);
      }
      dds_qos_t* qos = dds_create_qos();
      dds_qset_partition1(qos, security.partition.c_str());
      publisher_ = dds_create_publisher(participant_, qos, nullptr);
      subscriber_ = dds_create_subscriber(participant_, qos, nullptr);
      dds_delete_qos(qos);
      if (publisher_ < 0 || subscriber_ < 0) {
        throw TransportError("cyclonedds: cannot create the publisher/subscriber of partition " +
                             security.partition);
      }
    }
    create_endpoints(Topic::kSonar, fuzzynav_msg_SonarScan_desc);
    create_endpoints(Topic::kPose, fuzzynav_msg_Pose2D_desc);
    create_endpoints(Topic::kGoal, fuzzynav_msg_Goal_desc);
    create_endpoints(Topic::kCommand, fuzzynav_msg_SteeringCommand_desc);
    create_endpoints(Topic::kStatus, fuzzynav_msg_PlannerStatus_desc);
    create_robot_endpoints();
  } catch (...) {
    tear_down();
    throw;
  }
  start_publisher_thread();
  started_ = true;
}

dds_listener_t* CycloneDdsTransport::make_listener(Endpoint& e, bool writer) {
  dds_listener_t* l = dds_create_listener(&e);
  if (writer) {
    dds_lset_publication_matched(l, &on_publication_matched);
    dds_lset_offered_deadline_missed(l, &on_offered_deadline_missed);
    dds_lset_liveliness_lost(l, &on_liveliness_lost);
  } else {
    dds_lset_data_available(l, &on_data_available);
    dds_lset_subscription_matched(l, &on_subscription_matched);
    dds_lset_requested_deadline_missed(l, &on_requested_deadline_missed);
    dds_lset_liveliness_changed(l, &on_liveliness_changed);
    dds_lset_sample_lost(l, &on_sample_lost);
  }
  return l;
}

void CycloneDdsTransport::create_endpoints(Topic topic, const dds_topic_descriptor_t& descriptor) {
  const transport::Role role = options().role;
  const bool pub = transport::publishes(role, topic);
  const bool sub = transport::subscribes(role, topic);
  if (!pub && !sub) {
    return;
  }
  const std::string name = topic_name(topic);
  const dds_entity_t dds_topic =
      dds_create_topic(participant_, &descriptor, name.c_str(), nullptr, nullptr);
  // Cyclone checks the permissions when the topic is created (either direction allows it) and
  // again per endpoint. Only a refused writer may be left out (skip_denied_writers).
  const transport::SecurityOptions& security = options().security;
  auto refused = [&](bool writer) {
    if (!writer || !security.skip_denied_writers) {
      throw TransportError("cyclonedds: the permissions " + security.permissions +
                           " do not allow " + (writer ? "publishing " : "subscribing to ") + name);
    }
    std::fprintf(stderr, "cyclonedds: no writer for %s (refused by %s); its samples are dropped\n",
                 name.c_str(), security.permissions.c_str());
  };
  if (dds_topic == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
    refused(!sub);
    return;
  }
  if (dds_topic < 0) {
    throw TransportError("cyclonedds: cannot create topic " + name + " (" + error_text(dds_topic) +
                         ")");
  }
  const auto t = kIndex(topic);
  topics_[t] = dds_topic;
  if (per_robot(topic)) {
    return;  // create_robot_endpoints()
  }
  auto create = [&](bool writer) {
    const EndpointQos& q = writer ? config_.writer(topic) : config_.reader(topic);
    dds_qos_t* qos = make_qos(q, writer);
    endpoints_[t] = {this, topic, nullptr};
    dds_listener_t* listener = make_listener(endpoints_[t], writer);
    const dds_entity_t entity = writer ? dds_create_writer(publisher_, dds_topic, qos, listener)
                                       : dds_create_reader(subscriber_, dds_topic, qos, listener);
    dds_delete_listener(listener);
    dds_delete_qos(qos);
    if (entity == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
      refused(writer);
      return dds_entity_t{0};
    }
    if (entity < 0) {
      throw TransportError(config_.path + ":" + std::to_string(q.line) + ": cannot create the " +
                           (writer ? "writer" : "reader") + " of " + name + " (" +
                           error_text(entity) + ")");
    }
    return entity;
  };
  if (pub) {
    writers_[t] = create(true);
  }
  if (sub) {
    readers_[t] = create(false);
  }
}

void CycloneDdsTransport::create_robot_endpoints() {
  if (!per_robot(Topic::kSonar)) {
    return;
  }
  const std::string& permissions = options().security.permissions;
  for (const std::string& id : options().security.robots) {
    const std::string problem = transport::robot_partition_problem(id);
    if (!problem.empty()) {
      throw TransportError("cyclonedds: DDS Security robot binding: " + problem);
    }
    auto& r = *robots_.emplace_back(std::make_unique<RobotEndpoints>());
    r.id = id;
    attach(r.sonar_in.readings, r.sonar_in_buffer);
    r.command = {this, Topic::kCommand, &r};
    r.sonar = {this, Topic::kSonar, &r};
    r.pose = {this, Topic::kPose, &r};
    dds_qos_t* pqos = dds_create_qos();
    dds_qset_partition1(pqos, id.c_str());
    const dds_entity_t pub = dds_create_publisher(participant_, pqos, nullptr);
    const dds_entity_t sub = dds_create_subscriber(participant_, pqos, nullptr);
    dds_delete_qos(pqos);
    if (pub < 0 || sub < 0) {
      throw TransportError("cyclonedds: cannot create the publisher/subscriber of partition " + id);
    }
    auto create = [&](Endpoint& e, bool writer) {
      const EndpointQos& q = writer ? config_.writer(e.topic) : config_.reader(e.topic);
      dds_qos_t* qos = make_qos(q, writer);
      dds_listener_t* listener = make_listener(e, writer);
      const dds_entity_t dds_topic = topics_[kIndex(e.topic)];
      const dds_entity_t entity = writer ? dds_create_writer(pub, dds_topic, qos, listener)
                                         : dds_create_reader(sub, dds_topic, qos, listener);
      dds_delete_listener(listener);
      dds_delete_qos(qos);
      if (entity < 0) {
        throw TransportError("cyclonedds: cannot create the " + topic_name(e.topic) + " " +
                             (writer ? "writer" : "reader") + " of robot " + id + " (" +
                             error_text(entity) + "); do the permissions " + permissions +
                             " allow partition '" + id + "' for it?");
      }
      return entity;
    };
    r.command_writer = create(r.command, true);
    (void)create(r.sonar, false);
    (void)create(r.pose, false);
  }
}

dds_entity_t CycloneDdsTransport::command_writer(std::string_view robot_id) const noexcept {
  if (!per_robot(Topic::kCommand)) {
    return writers_[kIndex(Topic::kCommand)];
  }
  for (const auto& r : robots_) {
    if (r->id == robot_id) {
      return r->command_writer;
    }
  }
  return 0;  // a robot the binding does not serve: counted as a failed write
}

void CycloneDdsTransport::count_matched(const Endpoint& e, std::uint32_t current,
                                        std::int32_t change) noexcept {
  auto& m = e.owner->matched_[kIndex(e.topic)];
  if (e.robot != nullptr) {
    m.fetch_add(static_cast<std::size_t>(change), std::memory_order_relaxed);  // wraps down
  } else {
    m.store(current, std::memory_order_relaxed);
  }
}

void CycloneDdsTransport::stop() noexcept {
  if (!started_) {
    return;
  }
  started_ = false;
  stop_publisher_thread(kDrainTimeoutNs);
  // Reliable commands (the final stop of a shutdown) reach their readers before we vanish.
  for (const dds_entity_t w : writers_) {
    if (w > 0) {
      (void)dds_wait_for_acks(w, kAckTimeout);
    }
  }
  for (const auto& r : robots_) {
    if (r->command_writer > 0) {
      (void)dds_wait_for_acks(r->command_writer, DDS_MSECS(100));
    }
  }
  tear_down();
}

void CycloneDdsTransport::tear_down() noexcept {
  if (participant_ > 0) {
    // Deletes the topics, readers and writers too, after their listeners have returned.
    (void)dds_delete(participant_);
  }
  participant_ = 0;
  publisher_ = 0;
  subscriber_ = 0;
  writers_.fill(0);
  readers_.fill(0);
  topics_.fill(0);
  robots_.clear();  // after the entities: no listener of theirs runs any more
  for (auto& m : matched_) {
    m.store(0, std::memory_order_relaxed);
  }
  if (domain_acquired_) {
    DomainRegistry::instance().release(options().domain_id);
    domain_acquired_ = false;
  }
}

// --- listener callbacks (Cyclone's threads) ---

// `reader` comes from Cyclone, not readers_[]: transient-local data of a writer in this process
// is delivered inside dds_create_reader, before its handle is returned.
void CycloneDdsTransport::on_data_available(dds_entity_t reader, void* arg) {
  const auto& e = *static_cast<const Endpoint*>(arg);
  switch (e.topic) {
    case Topic::kSonar:
      if (e.robot != nullptr) {
        e.owner->on_sonar(reader, e.robot->sonar_in, e.robot->id);
      } else {
        e.owner->on_sonar(reader, e.owner->sonar_in_, {});
      }
      break;
    case Topic::kPose:
      if (e.robot != nullptr) {
        e.owner->on_pose(reader, e.robot->pose_in, e.robot->id);
      } else {
        e.owner->on_pose(reader, e.owner->pose_in_, {});
      }
      break;
    case Topic::kGoal:
      e.owner->on_goal(reader);
      break;
    case Topic::kCommand:
      e.owner->on_command(reader);
      break;
    case Topic::kStatus:
      e.owner->on_status(reader);
      break;
  }
}

void CycloneDdsTransport::on_subscription_matched(dds_entity_t /*reader*/,
                                                  dds_subscription_matched_status_t s, void* arg) {
  count_matched(*static_cast<const Endpoint*>(arg), s.current_count, s.current_count_change);
}

void CycloneDdsTransport::on_publication_matched(dds_entity_t /*writer*/,
                                                 dds_publication_matched_status_t s, void* arg) {
  count_matched(*static_cast<const Endpoint*>(arg), s.current_count, s.current_count_change);
}

void CycloneDdsTransport::on_requested_deadline_missed(dds_entity_t /*reader*/,
                                                       dds_requested_deadline_missed_status_t s,
                                                       void* arg) {
  const auto& e = *static_cast<const Endpoint*>(arg);
  e.owner->count_deadline_missed(e.topic, s.total_count_change);
}

void CycloneDdsTransport::on_offered_deadline_missed(dds_entity_t /*writer*/,
                                                     dds_offered_deadline_missed_status_t s,
                                                     void* arg) {
  const auto& e = *static_cast<const Endpoint*>(arg);
  e.owner->count_deadline_missed(e.topic, s.total_count_change);
}

void CycloneDdsTransport::on_liveliness_lost(dds_entity_t /*writer*/,
                                             dds_liveliness_lost_status_t s, void* arg) {
  static_cast<const Endpoint*>(arg)->owner->count_liveliness_lost(s.total_count_change);
}

void CycloneDdsTransport::on_liveliness_changed(dds_entity_t /*reader*/,
                                                dds_liveliness_changed_status_t s, void* arg) {
  if (s.not_alive_count_change > 0) {
    static_cast<const Endpoint*>(arg)->owner->count_liveliness_changed(
        static_cast<std::uint64_t>(s.not_alive_count_change));
  }
}

void CycloneDdsTransport::on_sample_lost(dds_entity_t /*reader*/, dds_sample_lost_status_t s,
                                         void* arg) {
  static_cast<const Endpoint*>(arg)->owner->count_samples_lost(s.total_count_change);
}

// --- receiving: wire message -> plain sample, on the listener thread. Each take fills the
// topic's scratch message in place (no loan, no allocation for bounded sizes). ---

namespace {
template <class Msg, class Deliver>
void take_each(dds_entity_t reader, Msg& scratch, Deliver&& deliver) {
  void* buffers[1] = {&scratch};
  dds_sample_info_t info;
  for (int i = 0; i < kMaxTakesPerCallback && dds_take(reader, buffers, &info, 1, 1) > 0; ++i) {
    if (info.valid_data) {
      deliver(static_cast<const Msg&>(scratch));
    }
  }
}
}  // namespace

void CycloneDdsTransport::on_sonar(dds_entity_t reader, fuzzynav_msg_SonarScan& scratch,
                                   std::string_view robot) {
  take_each(reader, scratch, [&](const fuzzynav_msg_SonarScan& m) {
    if (!robot.empty() && view(m.robot_id) != robot) {
      refuse(Topic::kSonar, robot, view(m.robot_id));
      return;
    }
    deliver_sonar(view(m.robot_id), [&](transport::SonarSample& s) {
      s.seq = m.seq;
      s.stamp_ns = m.stamp_ns;
      s.received_count = m.readings._length;
      s.reading_count = std::min<std::uint32_t>(m.readings._length, core::kMaxReadings);
      for (std::size_t i = 0; i < s.reading_count; ++i) {
        const fuzzynav_msg_RangeReading& in = m.readings._buffer[i];
        s.readings[i] = {in.bearing_rad, in.mount_x_m,   in.mount_y_m,      in.range_m,
                         in.min_range_m, in.max_range_m, in.cone_width_rad, in.valid};
      }
      return true;
    });
  });
}

void CycloneDdsTransport::on_pose(dds_entity_t reader, fuzzynav_msg_Pose2D& scratch,
                                  std::string_view robot) {
  take_each(reader, scratch, [&](const fuzzynav_msg_Pose2D& m) {
    if (!robot.empty() && view(m.robot_id) != robot) {
      refuse(Topic::kPose, robot, view(m.robot_id));
      return;
    }
    deliver_pose(view(m.robot_id), [&](transport::PoseSample& s) {
      s.seq = m.seq;
      s.stamp_ns = m.stamp_ns;
      s.pose = {m.x_m, m.y_m, m.theta_rad};
      s.linear_mps = m.linear_mps;
      s.angular_radps = m.angular_radps;
      return true;
    });
  });
}

void CycloneDdsTransport::on_goal(dds_entity_t reader) {
  take_each(reader, goal_in_, [&](const fuzzynav_msg_Goal& m) {
    deliver_goal(view(m.robot_id), [&](transport::GoalSample& s) {
      s.seq = m.seq;
      s.stamp_ns = m.stamp_ns;
      s.goal = {m.x_m, m.y_m, m.tolerance_m, m.active};
      return true;
    });
  });
}

void CycloneDdsTransport::on_command(dds_entity_t reader) {
  take_each(reader, command_in_, [&](const fuzzynav_msg_SteeringCommand& m) {
    deliver_command(view(m.robot_id), [&](transport::CommandSample& s) {
      s.seq = m.seq;
      s.stamp_ns = m.stamp_ns;
      s.command = {m.linear_mps, m.angular_radps, m.steering};
      s.sonar_seq = m.sonar_seq;
      s.sonar_stamp_ns = m.sonar_stamp_ns;
      s.pose_seq = m.pose_seq;
      s.pose_stamp_ns = m.pose_stamp_ns;
      s.planner_status = static_cast<core::PlannerStatus>(m.planner_status);
      s.state = static_cast<transport::RobotState>(m.robot_state);
      s.safe_stop = m.safe_stop;
      return true;
    });
  });
}

void CycloneDdsTransport::on_status(dds_entity_t reader) {
  take_each(reader, status_in_, [&](const fuzzynav_msg_PlannerStatus& m) {
    deliver_status(view(m.robot_id), [&](transport::StatusSample& s) {
      s.seq = m.seq;
      s.stamp_ns = m.stamp_ns;
      s.state.assign(view(m.state));
      s.planner_status.assign(view(m.planner_status));
      s.planner_mode.assign(view(m.planner_mode));
      s.goal_distance_m = m.goal_distance_m;
      s.goal_active = m.goal_active;
      s.sonar_stale = m.sonar_stale;
      s.pose_stale = m.pose_stale;
      s.cycles = m.cycles;
      s.overruns = m.overruns;
      s.skipped_slots = m.skipped_slots;
      s.invalid_samples = m.invalid_samples;
      s.stale_events = m.stale_events;
      s.deadline_missed = m.deadline_missed;
      s.liveliness_lost = m.liveliness_lost;
      s.commands = m.commands;
      s.compute = {m.compute_p50_us, m.compute_p99_us, m.compute_max_us};
      s.lateness = {m.lateness_p50_us, m.lateness_p99_us, m.lateness_max_us};
      s.latency = {m.latency_p50_us, m.latency_p99_us, m.latency_max_us};
      s.last_error.assign(view(m.last_error));
      return true;
    });
  });
}

// --- sending: plain sample -> wire message, on the publisher thread ---

bool CycloneDdsTransport::write_msg(Topic topic, const void* msg) const {
  const dds_entity_t w = writers_[kIndex(topic)];
  return w > 0 && dds_write(w, msg) == DDS_RETCODE_OK;
}

bool CycloneDdsTransport::write(const transport::SonarSample& s) {
  auto& m = sonar_out_;
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.readings._length = std::min<std::uint32_t>(s.reading_count, core::kMaxReadings);
  for (std::size_t i = 0; i < m.readings._length; ++i) {
    const core::RangeReading& r = s.readings[i];
    m.readings._buffer[i] = {r.bearing_rad, r.mount_x_m,   r.mount_y_m,      r.range_m,
                             r.min_range_m, r.max_range_m, r.cone_width_rad, r.valid};
  }
  return write_msg(Topic::kSonar, &m);
}

bool CycloneDdsTransport::write(const transport::PoseSample& s) {
  auto& m = pose_out_;
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.x_m = s.pose.x_m;
  m.y_m = s.pose.y_m;
  m.theta_rad = s.pose.theta_rad;
  m.linear_mps = s.linear_mps;
  m.angular_radps = s.angular_radps;
  return write_msg(Topic::kPose, &m);
}

bool CycloneDdsTransport::write(const transport::GoalSample& s) {
  auto& m = goal_out_;
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.x_m = s.goal.x_m;
  m.y_m = s.goal.y_m;
  m.tolerance_m = s.goal.tolerance_m;
  m.active = s.goal.active;
  return write_msg(Topic::kGoal, &m);
}

bool CycloneDdsTransport::write(const transport::CommandSample& s) {
  auto& m = command_out_;
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  m.linear_mps = s.command.linear_mps;
  m.angular_radps = s.command.angular_radps;
  m.steering = s.command.steering;
  m.sonar_seq = s.sonar_seq;
  m.sonar_stamp_ns = s.sonar_stamp_ns;
  m.pose_seq = s.pose_seq;
  m.pose_stamp_ns = s.pose_stamp_ns;
  m.planner_status = static_cast<std::uint8_t>(s.planner_status);
  m.robot_state = static_cast<std::uint8_t>(s.state);
  m.safe_stop = s.safe_stop;
  const dds_entity_t w = command_writer(s.robot_id.view());
  return w > 0 && dds_write(w, &m) == DDS_RETCODE_OK;
}

bool CycloneDdsTransport::write(const transport::StatusSample& s) {
  auto& m = status_out_;
  copy_to(m.robot_id, s.robot_id);
  m.seq = s.seq;
  m.stamp_ns = s.stamp_ns;
  copy_to(m.state, s.state);
  copy_to(m.planner_status, s.planner_status);
  copy_to(m.planner_mode, s.planner_mode);
  m.goal_distance_m = s.goal_distance_m;
  m.goal_active = s.goal_active;
  m.sonar_stale = s.sonar_stale;
  m.pose_stale = s.pose_stale;
  m.cycles = s.cycles;
  m.overruns = s.overruns;
  m.skipped_slots = s.skipped_slots;
  m.invalid_samples = s.invalid_samples;
  m.stale_events = s.stale_events;
  m.deadline_missed = s.deadline_missed;
  m.liveliness_lost = s.liveliness_lost;
  m.commands = s.commands;
  m.compute_p50_us = s.compute.p50_us;
  m.compute_p99_us = s.compute.p99_us;
  m.compute_max_us = s.compute.max_us;
  m.lateness_p50_us = s.lateness.p50_us;
  m.lateness_p99_us = s.lateness.p99_us;
  m.lateness_max_us = s.lateness.max_us;
  m.latency_p50_us = s.latency.p50_us;
  m.latency_p99_us = s.latency.p99_us;
  m.latency_max_us = s.latency.max_us;
  copy_to(m.last_error, s.last_error);
  return write_msg(Topic::kStatus, &m);
}

std::unique_ptr<transport::Transport> make_cyclonedds_transport(
    const transport::TransportOptions& options) {
  return std::make_unique<CycloneDdsTransport>(options);
}

}  // namespace fuzzynav::server::cyclonedds
