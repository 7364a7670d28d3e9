// The Cyclone DDS adapter of the transport (C API, idlc types): creates the planned entities
// with QoS and network settings from config/qos/cyclonedds.xml and converts wire types
// (wire.hpp). Listener callbacks run on Cyclone's receive threads. Policy lives in
// server/transport/transport.hpp.

#include <dds/dds.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "server/cyclonedds/cyclone_config.hpp"
#include "server/cyclonedds/ros2_wire.hpp"
#include "server/cyclonedds/wire.hpp"
#include "server/realtime/doorbell.hpp"
#include "server/transport/backends.hpp"
#include "server/transport/config_search.hpp"

namespace fuzzynav::server::cyclonedds {

using transport::Topic;
using transport::TransportError;
using transport::Wire;

namespace {

std::string error_text(dds_return_t rc) {
  return dds_strretcode(rc < 0 ? rc : -rc);
}

dds_duration_t to_duration(double seconds) {
  return std::isinf(seconds) ? DDS_INFINITY
                             : static_cast<dds_duration_t>(std::llround(seconds * 1e9));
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

dds_qos_t* make_qos(const EndpointQos& q, bool writer, std::int32_t strength) {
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
  if (q.exclusive) {  // hot standby: the daemon's strength (dds.ownership_strength)
    dds_qset_ownership(qos, DDS_OWNERSHIP_EXCLUSIVE);
    if (writer) {
      dds_qset_ownership_strength(qos, strength);
    }
  }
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

}  // namespace

class CycloneDdsTransport;

// The listener argument of endpoint `e`; a reader's takes samples into a scratch message of its
// own (Cyclone may run two readers' listeners at once) and delivers them.
struct CycloneEndpoint {
  CycloneEndpoint(CycloneDdsTransport& o, std::size_t endpoint) : owner(o), e(endpoint) {}
  virtual ~CycloneEndpoint() = default;
  CycloneEndpoint(const CycloneEndpoint&) = delete;
  CycloneEndpoint& operator=(const CycloneEndpoint&) = delete;
  virtual void take(dds_entity_t /*reader*/) {}
  CycloneDdsTransport& owner;
  std::size_t e;
};

class CycloneDdsTransport final : public transport::Transport {
 public:
  using Transport::Transport;
  ~CycloneDdsTransport() override { stop(); }
  CycloneDdsTransport(const CycloneDdsTransport&) = delete;
  CycloneDdsTransport& operator=(const CycloneDdsTransport&) = delete;
  [[nodiscard]] std::string_view backend_name() const noexcept override { return "cyclonedds"; }

  // --- for the listeners (Cyclone's threads) ---
  template <class Sample, class Msg>
  void take_each(std::size_t e, dds_entity_t reader, Msg& scratch) {
    void* buffers[1] = {&scratch};
    dds_sample_info_t info;
    for (int i = 0;
         i < transport::kMaxTakesPerCallback && dds_take(reader, buffers, &info, 1, 1) > 0; ++i) {
      if (info.valid_data) {
        receive<Sample>(e, view(scratch.robot_id),
                        [&scratch](Sample& s) { return from_wire(scratch, s); });
      }
    }
  }
  // A ROS 2 profile reader: Cyclone lends each (unbounded) sample; handle(msg) delivers it.
  template <class Msg, class Handle>
  void take_loaned(dds_entity_t reader, Handle&& handle) {
    for (int i = 0; i < transport::kMaxTakesPerCallback; ++i) {
      void* buffers[1] = {nullptr};
      dds_sample_info_t info;
      if (dds_take(reader, buffers, &info, 1, 1) <= 0) {
        break;
      }
      if (info.valid_data) {
        handle(*static_cast<const Msg*>(buffers[0]));
      }
      (void)dds_return_loan(reader, buffers, 1);
    }
  }
  template <class Sample, class Fill>
  void receive_as(std::size_t e, std::string_view robot_id, Fill&& fill) {
    receive<Sample>(e, robot_id, std::forward<Fill>(fill));
  }
  using Transport::events;
  using Transport::options;
  using Transport::plan;
  using Transport::set_matched;

 protected:
  void open() override;
  bool create(std::size_t e) override;
  void wait_acknowledged(std::size_t e, std::int64_t timeout_ns) noexcept override;
  void close() noexcept override;
  bool send(std::size_t e, const transport::SonarSample& s) override {
    switch (plan().endpoints[e].wire) {
      case Wire::kLaserScan:
        return put(e, &ros2wire::to_ros(s, ros_));
      case Wire::kRange: {
        bool ok = s.reading_count > 0;
        for (std::size_t i = 0; i < s.reading_count; ++i) {
          ok = put(e, &ros2wire::to_ros(s, i, ros_)) && ok;
        }
        return ok;
      }
      default:
        to_wire(s, sonar_);
        return put(e, &sonar_.msg);
    }
  }
  bool send(std::size_t e, const transport::PoseSample& s) override {
    if (plan().endpoints[e].wire == Wire::kOdometry) {
      return put(e, &ros2wire::to_ros(s, ros_));
    }
    to_wire(s, pose_);
    return put(e, &pose_);
  }
  bool send(std::size_t e, const transport::GoalSample& s) override {
    if (plan().endpoints[e].wire == Wire::kPoseStamped) {
      return put(e, &ros2wire::to_ros(s, ros_));
    }
    to_wire(s, goal_);
    return put(e, &goal_);
  }
  bool send(std::size_t e, const transport::CommandSample& s) override {
    switch (plan().endpoints[e].wire) {
      case Wire::kTwist:
        return put(e, &ros2wire::to_twist(s, ros_));
      case Wire::kTwistStamped:
        return put(e, &ros2wire::to_twist_stamped(s, ros_));
      default:
        to_wire(s, command_);
        return put(e, &command_);
    }
  }
  bool send(std::size_t e, const transport::StatusSample& s) override {
    if (plan().endpoints[e].wire == Wire::kDiagnosticArray) {
      return put(e, &ros2wire::to_ros(s, ros_));
    }
    to_wire(s, status_);
    return put(e, &status_);
  }
  bool send(std::size_t e, const transport::DebugSample& s) override {
    to_wire(s, debug_);
    return put(e, &debug_.msg);
  }

 private:
  [[nodiscard]] bool put(std::size_t e, const void* msg) const {
    return entities_[e] > 0 && dds_write(entities_[e], msg) == DDS_RETCODE_OK;
  }
  std::pair<dds_entity_t, dds_entity_t> parents(const std::string& partition);
  std::unique_ptr<CycloneEndpoint> make_endpoint(std::size_t e);

  CycloneConfig config_;
  bool domain_acquired_ = false;
  dds_entity_t participant_ = 0;
  std::map<std::string, dds_entity_t> topics_;  // by DDS topic name; 0: refused
  std::map<std::string, std::pair<dds_entity_t, dds_entity_t>> parents_;  // by partition
  std::vector<dds_entity_t> entities_;                                    // by endpoint
  std::vector<std::unique_ptr<CycloneEndpoint>> listeners_;               // by endpoint
  // Send scratch of whichever thread drains the outbox (one at a time).
  SonarScanBuffer sonar_;
  fuzzynav_msg_Pose2D pose_{};
  fuzzynav_msg_Goal goal_{};
  fuzzynav_msg_SteeringCommand command_{};
  fuzzynav_msg_PlannerStatus status_{};
  PlannerDebugBuffer debug_;
  ros2wire::Ros2Out ros_;
};

namespace {

template <class Sample, class Msg>
struct CycloneReader final : CycloneEndpoint {
  using CycloneEndpoint::CycloneEndpoint;
  void take(dds_entity_t reader) override { owner.take_each<Sample>(e, reader, scratch); }
  Msg scratch{};
};

// Messages with lent sequence buffers (SonarScanBuffer, PlannerDebugBuffer).
template <class Sample, class Buffer>
requires requires(Buffer& b) {
  b.msg;
}
struct CycloneReader<Sample, Buffer> final : CycloneEndpoint {
  using CycloneEndpoint::CycloneEndpoint;
  void take(dds_entity_t reader) override { owner.take_each<Sample>(e, reader, scratch.msg); }
  Buffer scratch;
};

// A reader of the ROS 2 profile: the robot is the endpoint's namespace (no key on the wire);
// Range samples go through the robot's RangeAssembler, and a DiagnosticArray delivers each of
// fuzzynav's statuses under its hardware_id.
template <class Sample, class Msg>
struct CycloneRos2Reader final : CycloneEndpoint {
  CycloneRos2Reader(CycloneDdsTransport& o, std::size_t endpoint)
      : CycloneEndpoint(o, endpoint),
        ns(o.plan().endpoints[endpoint].robot ? o.plan().robots[*o.plan().endpoints[endpoint].robot]
                                              : std::string()),
        assembler(o.options().ros2, ns) {}
  void take(dds_entity_t reader) override {
    owner.take_loaned<Msg>(reader, [this](const Msg& m) { handle(m); });
  }
  void handle(const Msg& m) {
    const transport::Ros2Options& ro = owner.options().ros2;
    if constexpr (std::is_same_v<Msg, ros2wire::Range>) {
      using Result = transport::ros2::RangeAssembler::Result;
      const Result r = assembler.add(ros2wire::view_of(m), realtime::monotonic_now_ns(), scan);
      if (r == Result::kScan) {
        owner.receive_as<Sample>(e, ns, [this](Sample& s) {
          transport::ros2::copy_scan(scan, s);
          return true;
        });
      } else if (r != Result::kHeld) {
        owner.events().add(&transport::EventCounters::invalid_wire);
      }
    } else if constexpr (std::is_same_v<Msg, ros2wire::DiagnosticArray>) {
      for (std::uint32_t i = 0; i < m.status._length; ++i) {
        const ros2wire::DiagnosticStatus& d = m.status._buffer[i];
        const std::string_view id = ros2wire::text_of(d.hardware_id);
        if (transport::ros2::is_fuzzynav_status(ros2wire::text_of(d.name), id)) {
          owner.receive_as<Sample>(e, id, [&d](Sample& s) { return ros2wire::from_ros(d, s); });
        }
      }
    } else if constexpr (std::is_same_v<Msg, ros2wire::LaserScan>) {
      owner.receive_as<Sample>(e, ns,
                               [&](Sample& s) { return ros2wire::from_ros(m, ro, ns, ++seq, s); });
    } else if constexpr (std::is_same_v<Msg, ros2wire::PoseStamped>) {
      owner.receive_as<Sample>(
          e, ns, [&](Sample& s) { return ros2wire::from_ros(m, ro.goal_tolerance_m, ++seq, s); });
    } else {
      owner.receive_as<Sample>(e, ns, [&](Sample& s) { return ros2wire::from_ros(m, ++seq, s); });
    }
  }
  std::string ns;
  std::uint64_t seq = 0;
  transport::ros2::RangeAssembler assembler;
  transport::SonarSample scan;  // the assembler's output
};

CycloneEndpoint& endpoint_of(void* arg) {
  return *static_cast<CycloneEndpoint*>(arg);
}

void count_deadline(CycloneEndpoint& ep, std::uint64_t n) {
  ep.owner.events().add(&transport::EventCounters::deadline_missed,
                        transport::index(ep.owner.plan().endpoints[ep.e].topic), n);
}

// `reader` comes from Cyclone, not our table: transient-local data of a writer in this process
// is delivered inside dds_create_reader, before its handle is returned.
void on_data_available(dds_entity_t reader, void* arg) {
  endpoint_of(arg).take(reader);
}
void on_subscription_matched(dds_entity_t /*r*/, dds_subscription_matched_status_t s, void* arg) {
  endpoint_of(arg).owner.set_matched(endpoint_of(arg).e, s.current_count);
}
void on_publication_matched(dds_entity_t /*w*/, dds_publication_matched_status_t s, void* arg) {
  endpoint_of(arg).owner.set_matched(endpoint_of(arg).e, s.current_count);
}
void on_requested_deadline_missed(dds_entity_t /*r*/, dds_requested_deadline_missed_status_t s,
                                  void* arg) {
  count_deadline(endpoint_of(arg), s.total_count_change);
}
void on_offered_deadline_missed(dds_entity_t /*w*/, dds_offered_deadline_missed_status_t s,
                                void* arg) {
  count_deadline(endpoint_of(arg), s.total_count_change);
}
void on_liveliness_lost(dds_entity_t /*w*/, dds_liveliness_lost_status_t s, void* arg) {
  endpoint_of(arg).owner.events().add(&transport::EventCounters::liveliness_lost,
                                      s.total_count_change);
}
void on_liveliness_changed(dds_entity_t /*r*/, dds_liveliness_changed_status_t s, void* arg) {
  if (s.not_alive_count_change > 0) {
    endpoint_of(arg).owner.events().add(&transport::EventCounters::liveliness_changed,
                                        static_cast<std::uint64_t>(s.not_alive_count_change));
  }
}
void on_sample_lost(dds_entity_t /*r*/, dds_sample_lost_status_t s, void* arg) {
  endpoint_of(arg).owner.events().add(&transport::EventCounters::samples_lost,
                                      s.total_count_change);
}

dds_listener_t* make_listener(CycloneEndpoint& e, bool writer) {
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

}  // namespace

void CycloneDdsTransport::open() {
  if (!options().fastdds_discovery_servers.empty()) {
    throw TransportError(
        "cyclonedds: a Fast DDS Discovery Server has Fast DDS clients only "
        "(dds.fastdds_discovery_servers must be empty)");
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
    dds_qos_t* pqos = dds_create_qos();
    dds_qset_entity_name(pqos, options().participant_name.c_str());
    try {
      if (options().security.enabled) {
        add_security_properties(pqos, options().security);
      }
    } catch (...) {
      dds_delete_qos(pqos);
      throw;
    }
    participant_ =
        dds_create_participant(static_cast<dds_domainid_t>(options().domain_id), pqos, nullptr);
    dds_delete_qos(pqos);
    if (participant_ < 0) {
      throw TransportError("cyclonedds: cannot create a participant on domain " +
                           std::to_string(options().domain_id) + " (" + error_text(participant_) +
                           ")" + transport::security_refusal_text(options().security));
    }
    entities_.assign(plan().endpoints.size(), 0);
    listeners_.resize(plan().endpoints.size());
    const std::array<const dds_topic_descriptor_t*, transport::kTopicCount> descriptors = {
        &fuzzynav_msg_SonarScan_desc,     &fuzzynav_msg_Pose2D_desc,
        &fuzzynav_msg_Goal_desc,          &fuzzynav_msg_SteeringCommand_desc,
        &fuzzynav_msg_PlannerStatus_desc, &fuzzynav_msg_PlannerDebug_desc};
    const std::array<const dds_topic_descriptor_t*, transport::kWireCount> ros2_descriptors = {
        nullptr,
        &sensor_msgs_msg_dds__LaserScan__desc,
        &sensor_msgs_msg_dds__Range__desc,
        &nav_msgs_msg_dds__Odometry__desc,
        &geometry_msgs_msg_dds__PoseStamped__desc,
        &geometry_msgs_msg_dds__Twist__desc,
        &geometry_msgs_msg_dds__TwistStamped__desc,
        &diagnostic_msgs_msg_dds__DiagnosticArray__desc};
    for (const transport::Endpoint& ep : plan().endpoints) {
      if (topics_.count(ep.name) != 0) {
        continue;
      }
      const dds_topic_descriptor_t* descriptor =
          ep.wire == Wire::kFuzzynav ? descriptors[transport::index(ep.topic)]
                                     : ros2_descriptors[static_cast<std::size_t>(ep.wire)];
      const dds_entity_t dds_topic =
          dds_create_topic(participant_, descriptor, ep.name.c_str(), nullptr, nullptr);
      // Cyclone checks the permissions here too: a refused topic's endpoints fail in create().
      if (dds_topic < 0 && dds_topic != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
        throw TransportError("cyclonedds: cannot create topic " + ep.name + " (" +
                             error_text(dds_topic) + ")");
      }
      topics_[ep.name] = dds_topic < 0 ? 0 : dds_topic;
    }
  } catch (...) {
    close();
    throw;
  }
}

std::pair<dds_entity_t, dds_entity_t> CycloneDdsTransport::parents(const std::string& partition) {
  auto [it, added] = parents_.try_emplace(partition, participant_, participant_);
  if (added && !partition.empty()) {
    dds_qos_t* qos = dds_create_qos();
    dds_qset_partition1(qos, partition.c_str());
    it->second = {dds_create_publisher(participant_, qos, nullptr),
                  dds_create_subscriber(participant_, qos, nullptr)};
    dds_delete_qos(qos);
  }
  if (it->second.first < 0 || it->second.second < 0) {
    throw TransportError("cyclonedds: cannot create the publisher/subscriber of partition '" +
                         partition + "'");
  }
  return it->second;
}

std::unique_ptr<CycloneEndpoint> CycloneDdsTransport::make_endpoint(std::size_t e) {
  const transport::Endpoint& ep = plan().endpoints[e];
  if (ep.direction == transport::Direction::kWriter) {
    return std::make_unique<CycloneEndpoint>(*this, e);
  }
  switch (ep.wire) {
    case Wire::kLaserScan:
      return std::make_unique<CycloneRos2Reader<transport::SonarSample, ros2wire::LaserScan>>(*this,
                                                                                              e);
    case Wire::kRange:
      return std::make_unique<CycloneRos2Reader<transport::SonarSample, ros2wire::Range>>(*this, e);
    case Wire::kOdometry:
      return std::make_unique<CycloneRos2Reader<transport::PoseSample, ros2wire::Odometry>>(*this,
                                                                                            e);
    case Wire::kPoseStamped:
      return std::make_unique<CycloneRos2Reader<transport::GoalSample, ros2wire::PoseStamped>>(
          *this, e);
    case Wire::kTwist:
      return std::make_unique<CycloneRos2Reader<transport::CommandSample, ros2wire::Twist>>(*this,
                                                                                            e);
    case Wire::kTwistStamped:
      return std::make_unique<CycloneRos2Reader<transport::CommandSample, ros2wire::TwistStamped>>(
          *this, e);
    case Wire::kDiagnosticArray:
      return std::make_unique<
          CycloneRos2Reader<transport::StatusSample, ros2wire::DiagnosticArray>>(*this, e);
    case Wire::kFuzzynav:
      break;
  }
  switch (ep.topic) {
    case Topic::kSonar:
      return std::make_unique<CycloneReader<transport::SonarSample, SonarScanBuffer>>(*this, e);
    case Topic::kPose:
      return std::make_unique<CycloneReader<transport::PoseSample, fuzzynav_msg_Pose2D>>(*this, e);
    case Topic::kGoal:
      return std::make_unique<CycloneReader<transport::GoalSample, fuzzynav_msg_Goal>>(*this, e);
    case Topic::kCommand:
      return std::make_unique<
          CycloneReader<transport::CommandSample, fuzzynav_msg_SteeringCommand>>(*this, e);
    case Topic::kStatus:
      return std::make_unique<CycloneReader<transport::StatusSample, fuzzynav_msg_PlannerStatus>>(
          *this, e);
    case Topic::kDebug:
      return std::make_unique<CycloneReader<transport::DebugSample, PlannerDebugBuffer>>(*this, e);
  }
  return nullptr;
}

bool CycloneDdsTransport::create(std::size_t e) {
  const transport::Endpoint& ep = plan().endpoints[e];
  const dds_entity_t topic = topics_.at(ep.name);
  if (topic == 0) {
    return false;  // refused by the permissions at topic creation
  }
  const bool writer = ep.direction == transport::Direction::kWriter;
  const auto [pub, sub] = parents(ep.partition);
  listeners_[e] = make_endpoint(e);
  EndpointQos q = config_.endpoint(ep.topic, writer, options());
  if (ep.wire != Wire::kFuzzynav) {
    // The rmw profiles (ros2::qos_of): no deadline, no liveliness lease, volatile.
    const transport::ros2::Ros2Qos r = transport::ros2::qos_of(ep, options().ros2);
    q.reliability = r.reliable ? Reliability::kReliable : Reliability::kBestEffort;
    q.durability = Durability::kVolatile;
    q.history_depth = r.depth;
    q.deadline_s = kInfinite_s;
    q.liveliness = Liveliness::kAutomatic;
    q.lease_s = kInfinite_s;
  }
  dds_qos_t* qos = make_qos(q, writer, options().ownership_strength);
  dds_listener_t* listener = make_listener(*listeners_[e], writer);
  const dds_entity_t entity = writer ? dds_create_writer(pub, topic, qos, listener)
                                     : dds_create_reader(sub, topic, qos, listener);
  dds_delete_listener(listener);
  dds_delete_qos(qos);
  if (entity < 0 && entity != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
    throw TransportError(config_.path + ":" + std::to_string(q.line) + ": cannot create the " +
                         (writer ? "writer" : "reader") + " of " + ep.name + " (" +
                         error_text(entity) + ")");
  }
  entities_[e] = entity < 0 ? 0 : entity;
  return entity > 0;
}

void CycloneDdsTransport::wait_acknowledged(std::size_t e, std::int64_t timeout_ns) noexcept {
  if (entities_[e] > 0) {
    (void)dds_wait_for_acks(entities_[e], timeout_ns);
  }
}

void CycloneDdsTransport::close() noexcept {
  if (participant_ > 0) {
    // Deletes the topics, readers and writers too, after their listeners have returned.
    (void)dds_delete(participant_);
  }
  participant_ = 0;
  topics_.clear();
  parents_.clear();
  entities_.clear();
  listeners_.clear();  // after the entities: no listener of theirs runs any more
  if (domain_acquired_) {
    DomainRegistry::instance().release(options().domain_id);
    domain_acquired_ = false;
  }
}

std::unique_ptr<transport::Transport> make_cyclonedds_transport(
    const transport::TransportOptions& options) {
  return std::make_unique<CycloneDdsTransport>(options);
}

}  // namespace fuzzynav::server::cyclonedds
