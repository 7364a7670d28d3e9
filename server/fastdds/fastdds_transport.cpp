// The Fast DDS backend of the transport: DDS entities from the XML profiles of config/qos/
// ("<topic>_writer" / "<topic>_reader" data writer and reader profiles, and the file's default
// participant profile), listener threads delivering into the lock-free tables, and the
// publisher thread making every write.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzynav_msgs.h"
#include "fuzzynav_msgsPubSubTypes.h"
#include "server/fastdds/security_properties.hpp"
#include "server/transport/backends.hpp"

namespace fuzzynav::server::fastdds {

namespace dds = eprosima::fastdds::dds;
using transport::Topic;

static_assert(fuzzynav::msg::kMaxReadings == core::kMaxReadings);

namespace {

constexpr auto kIndex = [](Topic t) { return static_cast<std::size_t>(t); };
constexpr std::int64_t kDrainTimeoutNs = 500'000'000;

std::string_view view(const eprosima::fastrtps::fixed_string<63>& s) {
  return {s.c_str(), s.size()};
}

// Serialises XML loading: the participant factory is a process-wide singleton.
std::mutex& factory_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void add_security_properties(dds::DomainParticipantQos& qos, const transport::SecurityOptions& s) {
  const std::string problem = transport::security_files_problem(s);
  if (!problem.empty()) {
    throw transport::TransportError("fastdds: DDS Security: " + problem);
  }
  auto uri = [](const std::string& path) {
    return "file://" + std::filesystem::absolute(path).lexically_normal().string();
  };
  auto& p = qos.properties().properties();
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back(auth + "identity_ca", uri(s.identity_ca));
  p.emplace_back(auth + "identity_certificate", uri(s.identity_certificate));
  p.emplace_back(auth + "private_key", uri(s.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back(access + "permissions_ca", uri(s.permissions_ca));
  p.emplace_back(access + "governance", uri(s.governance));
  p.emplace_back(access + "permissions", uri(s.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// With the per-robot binding (SecurityOptions::bind_robots), the service reads sonar and pose
// and writes commands through one publisher and one subscriber per robot, in the partition
// named after it; the robot role puts all its endpoints in its own partition.
class FastDdsTransport final : public transport::Transport {
 public:
  explicit FastDdsTransport(const transport::TransportOptions& options) : Transport(options) {}
  ~FastDdsTransport() override { FastDdsTransport::stop(); }
  FastDdsTransport(const FastDdsTransport&) = delete;
  FastDdsTransport& operator=(const FastDdsTransport&) = delete;

  void start() override;
  void stop() noexcept override;
  [[nodiscard]] std::string_view backend_name() const noexcept override { return "fastdds"; }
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
  // One listener per reader: it owns the scratch message that take_next_sample fills, so
  // receiving reuses memory (the sonar sequence keeps its capacity).
  template <class Msg>
  class ReaderListener final : public dds::DataReaderListener {
   public:
    using Handler = void (FastDdsTransport::*)(const Msg&);
    // `robot` not empty: the reader of that robot's partition, which takes only its samples.
    ReaderListener(FastDdsTransport& owner, Topic topic, Handler handler, std::string robot = {})
        : owner_(owner), topic_(topic), handler_(handler), robot_(std::move(robot)) {}

    void on_data_available(dds::DataReader* reader) override {
      dds::SampleInfo info;
      // Bounded: a flood cannot pin the listener thread here forever.
      for (int i = 0;
           i < 1024 && reader->take_next_sample(&msg_, &info) == ReturnCode_t::RETCODE_OK; ++i) {
        if (!info.valid_data) {
          continue;
        }
        if (!robot_.empty() && view(msg_.robot_id()) != robot_) {
          owner_.refuse(topic_, robot_, view(msg_.robot_id()));
          continue;
        }
        (owner_.*handler_)(msg_);
      }
    }
    void on_subscription_matched(dds::DataReader* /*reader*/,
                                 const dds::SubscriptionMatchedStatus& status) override {
      owner_.count_matched(topic_, !robot_.empty(), status.current_count,
                           status.current_count_change);
    }
    void on_requested_deadline_missed(dds::DataReader* /*reader*/,
                                      const dds::RequestedDeadlineMissedStatus& status) override {
      owner_.count_deadline_missed(topic_, static_cast<std::uint64_t>(status.total_count_change));
    }
    void on_liveliness_changed(dds::DataReader* /*reader*/,
                               const dds::LivelinessChangedStatus& status) override {
      if (status.not_alive_count_change > 0) {
        owner_.count_liveliness_changed(static_cast<std::uint64_t>(status.not_alive_count_change));
      }
    }
    void on_sample_lost(dds::DataReader* /*reader*/, const dds::SampleLostStatus& status) override {
      owner_.count_samples_lost(static_cast<std::uint64_t>(status.total_count_change));
    }

   private:
    FastDdsTransport& owner_;
    Topic topic_;
    Handler handler_;
    std::string robot_;
    Msg msg_;
  };

  class WriterListener final : public dds::DataWriterListener {
   public:
    // `per_robot`: one of several writers of the topic (counts add up).
    WriterListener(FastDdsTransport& owner, Topic topic, bool per_robot = false)
        : owner_(owner), topic_(topic), per_robot_(per_robot) {}
    void on_publication_matched(dds::DataWriter* /*writer*/,
                                const dds::PublicationMatchedStatus& status) override {
      owner_.count_matched(topic_, per_robot_, status.current_count, status.current_count_change);
    }
    void on_offered_deadline_missed(dds::DataWriter* /*writer*/,
                                    const dds::OfferedDeadlineMissedStatus& status) override {
      owner_.count_deadline_missed(topic_, static_cast<std::uint64_t>(status.total_count_change));
    }
    void on_liveliness_lost(dds::DataWriter* /*writer*/,
                            const dds::LivelinessLostStatus& status) override {
      owner_.count_liveliness_lost(static_cast<std::uint64_t>(status.total_count_change));
    }

   private:
    FastDdsTransport& owner_;
    Topic topic_;
    bool per_robot_;
  };

  // The endpoints of one robot's partition (service role with the binding).
  struct RobotEndpoints {
    RobotEndpoints(FastDdsTransport& owner, const std::string& robot_id)
        : id(robot_id),
          command_listener(owner, Topic::kCommand, true),
          sonar_listener(owner, Topic::kSonar, &FastDdsTransport::on_sonar, robot_id),
          pose_listener(owner, Topic::kPose, &FastDdsTransport::on_pose, robot_id) {}
    std::string id;
    dds::Publisher* publisher = nullptr;
    dds::Subscriber* subscriber = nullptr;
    dds::DataWriter* command_writer = nullptr;
    WriterListener command_listener;
    ReaderListener<fuzzynav::msg::SonarScan> sonar_listener;
    ReaderListener<fuzzynav::msg::Pose2D> pose_listener;
  };

  // Topics read or written per robot partition by the service when the binding is on.
  [[nodiscard]] bool per_robot(Topic topic) const noexcept {
    return options().role == transport::Role::kService &&
           transport::robot_binding(options().security) &&
           (topic == Topic::kSonar || topic == Topic::kPose || topic == Topic::kCommand);
  }
  void count_matched(Topic topic, bool add, int current, int change) noexcept {
    auto& m = matched_[kIndex(topic)];
    if (add) {
      m.fetch_add(static_cast<std::size_t>(change), std::memory_order_relaxed);  // wraps down
    } else {
      m.store(static_cast<std::size_t>(current), std::memory_order_relaxed);
    }
  }
  void refuse(Topic topic, std::string_view partition, std::string_view robot_id) noexcept {
    transport::log_refused_sample(backend_name(), transport::to_string(topic), partition, robot_id,
                                  count_identity_mismatch());
  }
  void create_robot_endpoints();

  void on_sonar(const fuzzynav::msg::SonarScan& m);
  void on_pose(const fuzzynav::msg::Pose2D& m);
  void on_goal(const fuzzynav::msg::Goal& m);
  void on_command(const fuzzynav::msg::SteeringCommand& m);
  void on_status(const fuzzynav::msg::PlannerStatus& m);

  template <class PubSubType, class Msg>
  void create_endpoints(Topic topic, ReaderListener<Msg>* listener);
  void tear_down() noexcept;
  [[nodiscard]] dds::DataWriter* command_writer(std::string_view robot_id) const noexcept;

  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::array<dds::DataWriter*, transport::kTopicCount> writers_{};
  std::array<dds::DataReader*, transport::kTopicCount> readers_{};
  std::array<dds::Topic*, transport::kTopicCount> topics_{};
  std::vector<std::unique_ptr<RobotEndpoints>> robots_;
  std::array<std::unique_ptr<WriterListener>, transport::kTopicCount> writer_listeners_{};
  std::array<std::atomic<std::size_t>, transport::kTopicCount> matched_{};

  ReaderListener<fuzzynav::msg::SonarScan> sonar_listener_{*this, Topic::kSonar,
                                                           &FastDdsTransport::on_sonar};
  ReaderListener<fuzzynav::msg::Pose2D> pose_listener_{*this, Topic::kPose,
                                                       &FastDdsTransport::on_pose};
  ReaderListener<fuzzynav::msg::Goal> goal_listener_{*this, Topic::kGoal,
                                                     &FastDdsTransport::on_goal};
  ReaderListener<fuzzynav::msg::SteeringCommand> command_listener_{*this, Topic::kCommand,
                                                                   &FastDdsTransport::on_command};
  ReaderListener<fuzzynav::msg::PlannerStatus> status_listener_{*this, Topic::kStatus,
                                                                &FastDdsTransport::on_status};

  // Scratch messages of whichever thread holds the outbox (the publisher thread or a replying
  // listener, one at a time: Transport hands the outbox to one drainer).
  fuzzynav::msg::SonarScan sonar_msg_;
  fuzzynav::msg::Pose2D pose_msg_;
  fuzzynav::msg::Goal goal_msg_;
  fuzzynav::msg::SteeringCommand command_msg_;
  fuzzynav::msg::PlannerStatus status_msg_;
  bool started_ = false;
};

void FastDdsTransport::start() {
  if (started_) {
    return;
  }
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos pqos;
  {
    const std::lock_guard lock(factory_mutex());
    if (!options().qos_file.empty() &&
        factory->load_XML_profiles_file(options().qos_file) != ReturnCode_t::RETCODE_OK) {
      throw transport::TransportError(options().qos_file +
                                      ": Fast DDS could not load the XML profiles");
    }
    // Fast DDS 2.9 applies a loaded file's default participant profile to the factory default
    // only in load_profiles(); without it the first participant of a process would run on the
    // built-in QoS (no initial peers: no unicast discovery with Cyclone DDS on loopback).
    if (factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
      throw transport::TransportError(options().qos_file +
                                      ": Fast DDS could not apply the XML profiles");
    }
    pqos = factory->get_default_participant_qos();
  }
  pqos.name(options().participant_name);
  const transport::SecurityOptions& security = options().security;
  if (security.enabled) {
    add_security_properties(pqos, security);
  }
  participant_ = factory->create_participant(options().domain_id, pqos);
  if (participant_ == nullptr) {
    throw transport::TransportError(
        "fastdds: cannot create a participant on domain " + std::to_string(options().domain_id) +
        (security.enabled
             ? ": DDS Security refused the identity (" + security.identity_certificate +
                   "), governance (" + security.governance + ") or permissions (" +
                   security.permissions + "); the Fast DDS log above says which"
             : ""));
  }
  dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
  dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
  if (options().role == transport::Role::kRobot && transport::robot_binding(security)) {
    const std::string problem = transport::robot_partition_problem(security.partition);
    if (!problem.empty()) {
      tear_down();
      throw transport::TransportError("fastdds: DDS Security robot binding: " + problem);
    }
    pub_qos.partition().push_back(security.partition.c_str());
    sub_qos.partition().push_back(security.partition.c_str());
  }
  publisher_ = participant_->create_publisher(pub_qos);
  subscriber_ = participant_->create_subscriber(sub_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    tear_down();
    throw transport::TransportError("fastdds: cannot create publisher/subscriber");
  }
  try {
    create_endpoints<fuzzynav::msg::SonarScanPubSubType>(Topic::kSonar, &sonar_listener_);
    create_endpoints<fuzzynav::msg::Pose2DPubSubType>(Topic::kPose, &pose_listener_);
    create_endpoints<fuzzynav::msg::GoalPubSubType>(Topic::kGoal, &goal_listener_);
    create_endpoints<fuzzynav::msg::SteeringCommandPubSubType>(Topic::kCommand, &command_listener_);
    create_endpoints<fuzzynav::msg::PlannerStatusPubSubType>(Topic::kStatus, &status_listener_);
    create_robot_endpoints();
  } catch (...) {
    tear_down();
    throw;
  }
  start_publisher_thread();
  started_ = true;
}

template <class PubSubType, class Msg>
void FastDdsTransport::create_endpoints(Topic topic, ReaderListener<Msg>* listener) {
  const transport::Role role = options().role;
  if (!transport::publishes(role, topic) && !transport::subscribes(role, topic)) {
    return;
  }
  dds::TypeSupport type(new PubSubType());
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw transport::TransportError("fastdds: cannot register type " + type.get_type_name());
  }
  const std::string name = topic_name(topic);
  dds::Topic* dds_topic =
      participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (dds_topic == nullptr) {
    throw transport::TransportError("fastdds: cannot create topic " + name);
  }
  const std::string where = options().qos_file.empty() ? "(no QoS file)" : options().qos_file;
  const auto t = kIndex(topic);
  topics_[t] = dds_topic;
  if (per_robot(topic)) {
    return;  // create_robot_endpoints()
  }
  if (transport::publishes(role, topic)) {
    const std::string profile = std::string(transport::to_string(topic)) + "_writer";
    writer_listeners_[t] = std::make_unique<WriterListener>(*this, topic);
    writers_[t] = publisher_->create_datawriter_with_profile(
        dds_topic, profile, writer_listeners_[t].get(), dds::StatusMask::all());
    const transport::SecurityOptions& security = options().security;
    if (writers_[t] == nullptr && security.enabled && security.skip_denied_writers) {
      std::fprintf(stderr, "fastdds: no writer for %s (refused by %s); its samples are dropped\n",
                   name.c_str(), security.permissions.c_str());
    } else if (writers_[t] == nullptr) {
      throw transport::TransportError(
          where + ": no usable data_writer profile '" + profile + "' for " + name +
          (security.enabled
               ? ", or the permissions " + security.permissions + " do not allow publishing it"
               : ""));
    }
  }
  if (transport::subscribes(role, topic)) {
    const std::string profile = std::string(transport::to_string(topic)) + "_reader";
    readers_[t] = subscriber_->create_datareader_with_profile(dds_topic, profile, listener,
                                                              dds::StatusMask::all());
    if (readers_[t] == nullptr) {
      throw transport::TransportError(
          where + ": no usable data_reader profile '" + profile + "' for " + name +
          (options().security.enabled ? ", or the permissions " + options().security.permissions +
                                            " do not allow subscribing to it"
                                      : ""));
    }
  }
}

void FastDdsTransport::create_robot_endpoints() {
  if (!per_robot(Topic::kSonar)) {
    return;
  }
  const std::string where = options().qos_file.empty() ? "(no QoS file)" : options().qos_file;
  const std::string& permissions = options().security.permissions;
  for (const std::string& id : options().security.robots) {
    const std::string problem = transport::robot_partition_problem(id);
    if (!problem.empty()) {
      throw transport::TransportError("fastdds: DDS Security robot binding: " + problem);
    }
    auto& r = *robots_.emplace_back(std::make_unique<RobotEndpoints>(*this, id));
    dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(id.c_str());
    dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(id.c_str());
    r.publisher = participant_->create_publisher(pub_qos);
    r.subscriber = participant_->create_subscriber(sub_qos);
    if (r.publisher == nullptr || r.subscriber == nullptr) {
      throw transport::TransportError(
          "fastdds: cannot create the publisher/subscriber of "
          "partition " +
          id);
    }
    r.command_writer =
        r.publisher->create_datawriter_with_profile(topics_[kIndex(Topic::kCommand)], "cmd_writer",
                                                    &r.command_listener, dds::StatusMask::all());
    dds::DataReader* sonar = r.subscriber->create_datareader_with_profile(
        topics_[kIndex(Topic::kSonar)], "sonar_reader", &r.sonar_listener, dds::StatusMask::all());
    dds::DataReader* pose = r.subscriber->create_datareader_with_profile(
        topics_[kIndex(Topic::kPose)], "pose_reader", &r.pose_listener, dds::StatusMask::all());
    if (r.command_writer == nullptr || sonar == nullptr || pose == nullptr) {
      throw transport::TransportError(
          where + ": cannot create the command writer or the sonar/pose readers of robot " + id +
          " (its partition); do the permissions " + permissions + " allow partition '" + id +
          "' for them?");
    }
  }
}

dds::DataWriter* FastDdsTransport::command_writer(std::string_view robot_id) const noexcept {
  if (!per_robot(Topic::kCommand)) {
    return writers_[kIndex(Topic::kCommand)];
  }
  for (const auto& r : robots_) {
    if (r->id == robot_id) {
      return r->command_writer;
    }
  }
  return nullptr;  // a robot the binding does not serve: counted as a failed write
}

void FastDdsTransport::stop() noexcept {
  if (!started_) {
    return;
  }
  started_ = false;
  stop_publisher_thread(kDrainTimeoutNs);
  // Reliable commands (the final stop of a shutdown) reach their readers before we vanish.
  for (dds::DataWriter* w : writers_) {
    if (w != nullptr) {
      (void)w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t{0, 500'000'000});
    }
  }
  for (const auto& r : robots_) {
    if (r->command_writer != nullptr) {
      (void)r->command_writer->wait_for_acknowledgments(
          eprosima::fastrtps::Duration_t{0, 100'000'000});
    }
  }
  tear_down();
}

void FastDdsTransport::tear_down() noexcept {
  if (participant_ == nullptr) {
    return;
  }
  (void)participant_->delete_contained_entities();
  (void)dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  writers_.fill(nullptr);
  readers_.fill(nullptr);
  topics_.fill(nullptr);
  robots_.clear();  // after the entities: no listener of theirs runs any more
}

// --- receiving: wire message -> plain sample, on the listener thread ---

void FastDdsTransport::on_sonar(const fuzzynav::msg::SonarScan& m) {
  deliver_sonar(view(m.robot_id()), [&](transport::SonarSample& s) {
    s.seq = m.seq();
    s.stamp_ns = m.stamp_ns();
    const auto& in = m.readings();
    s.received_count = static_cast<std::uint32_t>(std::min<std::size_t>(in.size(), UINT32_MAX));
    s.reading_count = static_cast<std::uint32_t>(std::min(in.size(), core::kMaxReadings));
    for (std::size_t i = 0; i < s.reading_count; ++i) {
      core::RangeReading& r = s.readings[i];
      r.bearing_rad = in[i].bearing_rad();
      r.mount_x_m = in[i].mount_x_m();
      r.mount_y_m = in[i].mount_y_m();
      r.range_m = in[i].range_m();
      r.min_range_m = in[i].min_range_m();
      r.max_range_m = in[i].max_range_m();
      r.cone_width_rad = in[i].cone_width_rad();
      r.valid = in[i].valid();
    }
    return true;
  });
}

void FastDdsTransport::on_pose(const fuzzynav::msg::Pose2D& m) {
  deliver_pose(view(m.robot_id()), [&](transport::PoseSample& s) {
    s.seq = m.seq();
    s.stamp_ns = m.stamp_ns();
    s.pose = {m.x_m(), m.y_m(), m.theta_rad()};
    s.linear_mps = m.linear_mps();
    s.angular_radps = m.angular_radps();
    return true;
  });
}

void FastDdsTransport::on_goal(const fuzzynav::msg::Goal& m) {
  deliver_goal(view(m.robot_id()), [&](transport::GoalSample& s) {
    s.seq = m.seq();
    s.stamp_ns = m.stamp_ns();
    s.goal = {m.x_m(), m.y_m(), m.tolerance_m(), m.active()};
    return true;
  });
}

void FastDdsTransport::on_command(const fuzzynav::msg::SteeringCommand& m) {
  deliver_command(view(m.robot_id()), [&](transport::CommandSample& s) {
    s.seq = m.seq();
    s.stamp_ns = m.stamp_ns();
    s.command = {m.linear_mps(), m.angular_radps(), m.steering()};
    s.sonar_seq = m.sonar_seq();
    s.sonar_stamp_ns = m.sonar_stamp_ns();
    s.pose_seq = m.pose_seq();
    s.pose_stamp_ns = m.pose_stamp_ns();
    s.planner_status = static_cast<core::PlannerStatus>(m.planner_status());
    s.state = static_cast<transport::RobotState>(m.robot_state());
    s.safe_stop = m.safe_stop();
    return true;
  });
}

void FastDdsTransport::on_status(const fuzzynav::msg::PlannerStatus& m) {
  deliver_status(view(m.robot_id()), [&](transport::StatusSample& s) {
    s.seq = m.seq();
    s.stamp_ns = m.stamp_ns();
    s.state.assign({m.state().c_str(), m.state().size()});
    s.planner_status.assign({m.planner_status().c_str(), m.planner_status().size()});
    s.planner_mode.assign({m.planner_mode().c_str(), m.planner_mode().size()});
    s.goal_distance_m = m.goal_distance_m();
    s.goal_active = m.goal_active();
    s.sonar_stale = m.sonar_stale();
    s.pose_stale = m.pose_stale();
    s.cycles = m.cycles();
    s.overruns = m.overruns();
    s.skipped_slots = m.skipped_slots();
    s.invalid_samples = m.invalid_samples();
    s.stale_events = m.stale_events();
    s.deadline_missed = m.deadline_missed();
    s.liveliness_lost = m.liveliness_lost();
    s.commands = m.commands();
    s.compute = {m.compute_p50_us(), m.compute_p99_us(), m.compute_max_us()};
    s.lateness = {m.lateness_p50_us(), m.lateness_p99_us(), m.lateness_max_us()};
    s.latency = {m.latency_p50_us(), m.latency_p99_us(), m.latency_max_us()};
    s.last_error.assign({m.last_error().c_str(), m.last_error().size()});
    return true;
  });
}

// --- sending: plain sample -> wire message, on the publisher thread ---

bool FastDdsTransport::write(const transport::SonarSample& s) {
  dds::DataWriter* w = writers_[kIndex(Topic::kSonar)];
  auto& m = sonar_msg_;
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  auto& out = m.readings();
  out.resize(std::min<std::size_t>(s.reading_count, core::kMaxReadings));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const core::RangeReading& r = s.readings[i];
    out[i].bearing_rad(r.bearing_rad);
    out[i].mount_x_m(r.mount_x_m);
    out[i].mount_y_m(r.mount_y_m);
    out[i].range_m(r.range_m);
    out[i].min_range_m(r.min_range_m);
    out[i].max_range_m(r.max_range_m);
    out[i].cone_width_rad(r.cone_width_rad);
    out[i].valid(r.valid);
  }
  return w != nullptr && w->write(&m);
}

bool FastDdsTransport::write(const transport::PoseSample& s) {
  dds::DataWriter* w = writers_[kIndex(Topic::kPose)];
  auto& m = pose_msg_;
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.x_m(s.pose.x_m);
  m.y_m(s.pose.y_m);
  m.theta_rad(s.pose.theta_rad);
  m.linear_mps(s.linear_mps);
  m.angular_radps(s.angular_radps);
  return w != nullptr && w->write(&m);
}

bool FastDdsTransport::write(const transport::GoalSample& s) {
  dds::DataWriter* w = writers_[kIndex(Topic::kGoal)];
  auto& m = goal_msg_;
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.x_m(s.goal.x_m);
  m.y_m(s.goal.y_m);
  m.tolerance_m(s.goal.tolerance_m);
  m.active(s.goal.active);
  return w != nullptr && w->write(&m);
}

bool FastDdsTransport::write(const transport::CommandSample& s) {
  dds::DataWriter* w = command_writer(s.robot_id.view());
  auto& m = command_msg_;
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.linear_mps(s.command.linear_mps);
  m.angular_radps(s.command.angular_radps);
  m.steering(s.command.steering);
  m.sonar_seq(s.sonar_seq);
  m.sonar_stamp_ns(s.sonar_stamp_ns);
  m.pose_seq(s.pose_seq);
  m.pose_stamp_ns(s.pose_stamp_ns);
  m.planner_status(static_cast<std::uint8_t>(s.planner_status));
  m.robot_state(static_cast<std::uint8_t>(s.state));
  m.safe_stop(s.safe_stop);
  return w != nullptr && w->write(&m);
}

bool FastDdsTransport::write(const transport::StatusSample& s) {
  dds::DataWriter* w = writers_[kIndex(Topic::kStatus)];
  auto& m = status_msg_;
  m.robot_id(s.robot_id.c_str());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.state(s.state.c_str());
  m.planner_status(s.planner_status.c_str());
  m.planner_mode(s.planner_mode.c_str());
  m.goal_distance_m(s.goal_distance_m);
  m.goal_active(s.goal_active);
  m.sonar_stale(s.sonar_stale);
  m.pose_stale(s.pose_stale);
  m.cycles(s.cycles);
  m.overruns(s.overruns);
  m.skipped_slots(s.skipped_slots);
  m.invalid_samples(s.invalid_samples);
  m.stale_events(s.stale_events);
  m.deadline_missed(s.deadline_missed);
  m.liveliness_lost(s.liveliness_lost);
  m.commands(s.commands);
  m.compute_p50_us(s.compute.p50_us);
  m.compute_p99_us(s.compute.p99_us);
  m.compute_max_us(s.compute.max_us);
  m.lateness_p50_us(s.lateness.p50_us);
  m.lateness_p99_us(s.lateness.p99_us);
  m.lateness_max_us(s.lateness.max_us);
  m.latency_p50_us(s.latency.p50_us);
  m.latency_p99_us(s.latency.p99_us);
  m.latency_max_us(s.latency.max_us);
  m.last_error(s.last_error.c_str());
  return w != nullptr && w->write(&m);
}

std::unique_ptr<transport::Transport> make_fastdds_transport(
    const transport::TransportOptions& options) {
  return std::make_unique<FastDdsTransport>(options);
}

}  // namespace fuzzynav::server::fastdds
