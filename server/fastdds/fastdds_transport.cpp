// The Fast DDS adapter of the transport: creates the planned entities from the XML profiles of
// config/qos/ ("<topic>_writer" / "<topic>_reader" data writer and reader profiles, and the
// file's default participant profile) and converts wire types (wire.hpp). Policy lives in
// server/transport/transport.hpp.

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
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fuzzynav_msgsPubSubTypes.h"
#include "ros2_msgsPubSubTypes.h"
#include "server/fastdds/participant_transports.hpp"
#include "server/fastdds/ros2_wire.hpp"
#include "server/fastdds/security_properties.hpp"
#include "server/fastdds/wire.hpp"
#include "server/transport/backends.hpp"

namespace fuzzynav::server::fastdds {

namespace dds = eprosima::fastdds::dds;
using transport::Topic;
using transport::Wire;

namespace {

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

class FastDdsTransport final : public transport::Transport {
 public:
  using Transport::Transport;
  ~FastDdsTransport() override { stop(); }
  FastDdsTransport(const FastDdsTransport&) = delete;
  FastDdsTransport& operator=(const FastDdsTransport&) = delete;
  [[nodiscard]] std::string_view backend_name() const noexcept override { return "fastdds"; }

 protected:
  void open() override;
  bool create(std::size_t e) override;
  void wait_acknowledged(std::size_t e, std::int64_t timeout_ns) noexcept override;
  void close() noexcept override;
  bool send(std::size_t e, const transport::SonarSample& s) override {
    switch (plan().endpoints[e].wire) {
      case Wire::kLaserScan:
        return put_ros(e, s, ros_.scan);
      case Wire::kRange: {
        bool ok = s.reading_count > 0;
        for (std::size_t i = 0; i < s.reading_count; ++i) {
          ros2wire::to_ros(s, i, ros_.range);
          ok = write_ros(e, &ros_.range) && ok;
        }
        return ok;
      }
      default:
        return put(e, s, sonar_);
    }
  }
  bool send(std::size_t e, const transport::PoseSample& s) override {
    return plan().endpoints[e].wire == Wire::kOdometry ? put_ros(e, s, ros_.odom)
                                                       : put(e, s, pose_);
  }
  bool send(std::size_t e, const transport::GoalSample& s) override {
    return plan().endpoints[e].wire == Wire::kPoseStamped ? put_ros(e, s, ros_.goal)
                                                          : put(e, s, goal_);
  }
  bool send(std::size_t e, const transport::CommandSample& s) override {
    switch (plan().endpoints[e].wire) {
      case Wire::kTwist:
        return put_ros(e, s, ros_.twist);
      case Wire::kTwistStamped:
        return put_ros(e, s, ros_.twist_stamped);
      default:
        return put(e, s, command_);
    }
  }
  bool send(std::size_t e, const transport::StatusSample& s) override {
    return plan().endpoints[e].wire == Wire::kDiagnosticArray ? put_ros(e, s, ros_.diagnostics)
                                                              : put(e, s, status_);
  }
  bool send(std::size_t e, const transport::DebugSample& s) override { return put(e, s, debug_); }

 private:
  // The listener of endpoint `e`: counts its events; a reader's takes samples into a scratch
  // message of its own (the sonar and debug sequences keep their capacity) and delivers them.
  class Listener : public dds::DataReaderListener, public dds::DataWriterListener {
   public:
    Listener(FastDdsTransport& owner, std::size_t e) : owner_(owner), e_(e) {}
    void on_subscription_matched(dds::DataReader* /*r*/,
                                 const dds::SubscriptionMatchedStatus& status) override {
      owner_.set_matched(e_, static_cast<std::size_t>(status.current_count));
    }
    void on_publication_matched(dds::DataWriter* /*w*/,
                                const dds::PublicationMatchedStatus& status) override {
      owner_.set_matched(e_, static_cast<std::size_t>(status.current_count));
    }
    void on_requested_deadline_missed(dds::DataReader* /*r*/,
                                      const dds::RequestedDeadlineMissedStatus& status) override {
      count_deadline(status.total_count_change);
    }
    void on_offered_deadline_missed(dds::DataWriter* /*w*/,
                                    const dds::OfferedDeadlineMissedStatus& status) override {
      count_deadline(status.total_count_change);
    }
    void on_liveliness_changed(dds::DataReader* /*r*/,
                               const dds::LivelinessChangedStatus& status) override {
      if (status.not_alive_count_change > 0) {
        owner_.events().add(&transport::EventCounters::liveliness_changed,
                            static_cast<std::uint64_t>(status.not_alive_count_change));
      }
    }
    void on_liveliness_lost(dds::DataWriter* /*w*/,
                            const dds::LivelinessLostStatus& status) override {
      owner_.events().add(&transport::EventCounters::liveliness_lost,
                          static_cast<std::uint64_t>(status.total_count_change));
    }
    void on_sample_lost(dds::DataReader* /*r*/, const dds::SampleLostStatus& status) override {
      owner_.events().add(&transport::EventCounters::samples_lost,
                          static_cast<std::uint64_t>(status.total_count_change));
    }

   protected:
    void count_deadline(int change) {
      owner_.events().add(&transport::EventCounters::deadline_missed,
                          transport::index(owner_.plan().endpoints[e_].topic),
                          static_cast<std::uint64_t>(change));
    }
    FastDdsTransport& owner_;
    std::size_t e_;
  };

  template <class Msg, class Sample>
  class Reader final : public Listener {
   public:
    using Listener::Listener;
    void on_data_available(dds::DataReader* reader) override {
      dds::SampleInfo info;
      for (int i = 0; i < transport::kMaxTakesPerCallback &&
                      reader->take_next_sample(&msg_, &info) == ReturnCode_t::RETCODE_OK;
           ++i) {
        if (info.valid_data) {
          owner_.receive<Sample>(e_, robot_id_of(msg_.robot_id()),
                                 [this](Sample& s) { return from_wire(msg_, s); });
        }
      }
    }

   private:
    Msg msg_;
  };

  // A reader of the ROS 2 profile: the robot is the endpoint's namespace (no key on the wire);
  // Range samples go through the robot's RangeAssembler, and a DiagnosticArray delivers each
  // of fuzzynav's statuses under its hardware_id.
  template <class Msg, class Sample>
  class Ros2Reader final : public Listener {
   public:
    Ros2Reader(FastDdsTransport& owner, std::size_t e)
        : Listener(owner, e),
          ns_(owner.plan().endpoints[e].robot
                  ? owner.plan().robots[*owner.plan().endpoints[e].robot]
                  : std::string()),
          assembler_(owner.options().ros2, ns_) {}
    void on_data_available(dds::DataReader* reader) override {
      dds::SampleInfo info;
      for (int i = 0; i < transport::kMaxTakesPerCallback &&
                      reader->take_next_sample(&msg_, &info) == ReturnCode_t::RETCODE_OK;
           ++i) {
        if (info.valid_data) {
          handle();
        }
      }
    }

   private:
    void handle() {
      const transport::Ros2Options& o = owner_.options().ros2;
      if constexpr (std::is_same_v<Msg, ros2wire::Range>) {
        using Result = transport::ros2::RangeAssembler::Result;
        const Result r =
            assembler_.add(ros2wire::view_of(msg_), realtime::monotonic_now_ns(), scan_);
        if (r == Result::kScan) {
          owner_.receive<transport::SonarSample>(e_, ns_, [this](transport::SonarSample& s) {
            transport::ros2::copy_scan(scan_, s);
            return true;
          });
        } else if (r != Result::kHeld) {
          owner_.events().add(&transport::EventCounters::invalid_wire);
        }
      } else if constexpr (std::is_same_v<Msg, ros2wire::DiagnosticArray>) {
        for (const ros2wire::DiagnosticStatus& d : msg_.status()) {
          if (transport::ros2::is_fuzzynav_status(d.name(), d.hardware_id())) {
            owner_.receive<Sample>(e_, d.hardware_id(),
                                   [&d](Sample& s) { return ros2wire::from_ros(d, s); });
          }
        }
      } else if constexpr (std::is_same_v<Msg, ros2wire::LaserScan>) {
        owner_.receive<Sample>(
            e_, ns_, [&](Sample& s) { return ros2wire::from_ros(msg_, o, ns_, ++seq_, s); });
      } else if constexpr (std::is_same_v<Msg, ros2wire::PoseStamped>) {
        owner_.receive<Sample>(e_, ns_, [&](Sample& s) {
          return ros2wire::from_ros(msg_, o.goal_tolerance_m, ++seq_, s);
        });
      } else {
        owner_.receive<Sample>(e_, ns_,
                               [&](Sample& s) { return ros2wire::from_ros(msg_, ++seq_, s); });
      }
    }
    Msg msg_;
    std::string ns_;
    std::uint64_t seq_ = 0;
    transport::ros2::RangeAssembler assembler_;
    transport::SonarSample scan_;  // the assembler's output
  };

  template <class PubSubType>
  void create_topic(const std::string& name);
  template <class Msg, class Sample>
  bool create_ros2_reader(std::size_t e);
  bool create_ros2(std::size_t e);
  std::pair<dds::Publisher*, dds::Subscriber*> parents(const std::string& partition);
  template <class Msg, class Sample>
  bool create_reader(std::size_t e);
  template <class Sample, class Msg>
  bool put(std::size_t e, const Sample& s, Msg& m) {
    dds::DataWriter* w = writers_[e];
    to_wire(s, m);
    return w != nullptr && w->write(&m);
  }
  template <class Sample, class Msg>
  bool put_ros(std::size_t e, const Sample& s, Msg& m) {
    ros2wire::to_ros(s, m);
    return write_ros(e, &m);
  }
  bool write_ros(std::size_t e, void* m) { return writers_[e] != nullptr && writers_[e]->write(m); }

  dds::DomainParticipant* participant_ = nullptr;
  std::map<std::string, dds::Topic*> topics_;  // by DDS topic name
  std::map<std::string, std::pair<dds::Publisher*, dds::Subscriber*>> parents_;  // by partition
  std::vector<dds::DataWriter*> writers_;             // by endpoint (nullptr: a reader, or refused)
  std::vector<std::unique_ptr<Listener>> listeners_;  // by endpoint

  // Send scratch of whichever thread drains the outbox (one at a time).
  msg::SonarScan sonar_;
  msg::Pose2D pose_;
  msg::Goal goal_;
  msg::SteeringCommand command_;
  msg::PlannerStatus status_;
  msg::PlannerDebug debug_;
  struct Ros2Scratch {
    ros2wire::LaserScan scan;
    ros2wire::Range range;
    ros2wire::Odometry odom;
    ros2wire::PoseStamped goal;
    ros2wire::Twist twist;
    ros2wire::TwistStamped twist_stamped;
    ros2wire::DiagnosticArray diagnostics;
  } ros_;
};

void FastDdsTransport::open() {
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
  if (!options().shared_memory) {
    drop_shared_memory(pqos, options().qos_file);
  }
  use_discovery_servers(pqos, options().fastdds_discovery_servers);
  if (options().security.enabled) {
    add_security_properties(pqos, options().security);
  }
  participant_ = factory->create_participant(options().domain_id, pqos);
  if (participant_ == nullptr) {
    throw transport::TransportError("fastdds: cannot create a participant on domain " +
                                    std::to_string(options().domain_id) +
                                    transport::security_refusal_text(options().security));
  }
  writers_.assign(plan().endpoints.size(), nullptr);
  listeners_.resize(plan().endpoints.size());
  try {
    for (const transport::Endpoint& ep : plan().endpoints) {
      switch (ep.wire) {
        case Wire::kFuzzynav:
          switch (ep.topic) {
            case Topic::kSonar:
              create_topic<msg::SonarScanPubSubType>(ep.name);
              break;
            case Topic::kPose:
              create_topic<msg::Pose2DPubSubType>(ep.name);
              break;
            case Topic::kGoal:
              create_topic<msg::GoalPubSubType>(ep.name);
              break;
            case Topic::kCommand:
              create_topic<msg::SteeringCommandPubSubType>(ep.name);
              break;
            case Topic::kStatus:
              create_topic<msg::PlannerStatusPubSubType>(ep.name);
              break;
            case Topic::kDebug:
              create_topic<msg::PlannerDebugPubSubType>(ep.name);
              break;
          }
          break;
        case Wire::kLaserScan:
          create_topic<sensor_msgs::msg::dds_::LaserScan_PubSubType>(ep.name);
          break;
        case Wire::kRange:
          create_topic<sensor_msgs::msg::dds_::Range_PubSubType>(ep.name);
          break;
        case Wire::kOdometry:
          create_topic<nav_msgs::msg::dds_::Odometry_PubSubType>(ep.name);
          break;
        case Wire::kPoseStamped:
          create_topic<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(ep.name);
          break;
        case Wire::kTwist:
          create_topic<geometry_msgs::msg::dds_::Twist_PubSubType>(ep.name);
          break;
        case Wire::kTwistStamped:
          create_topic<geometry_msgs::msg::dds_::TwistStamped_PubSubType>(ep.name);
          break;
        case Wire::kDiagnosticArray:
          create_topic<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(ep.name);
          break;
      }
    }
  } catch (...) {
    close();
    throw;
  }
}

template <class PubSubType>
void FastDdsTransport::create_topic(const std::string& name) {
  if (topics_.count(name) != 0) {
    return;
  }
  dds::TypeSupport type(new PubSubType());
  // Registering a name twice is refused only when the types differ: fine for one type.
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw transport::TransportError("fastdds: cannot register type " + type.get_type_name());
  }
  dds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw transport::TransportError("fastdds: cannot create topic " + name);
  }
  topics_[name] = topic;
}

std::pair<dds::Publisher*, dds::Subscriber*> FastDdsTransport::parents(
    const std::string& partition) {
  auto [it, added] = parents_.try_emplace(partition);
  if (added) {
    dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
    dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
    if (!partition.empty()) {
      pub_qos.partition().push_back(partition.c_str());
      sub_qos.partition().push_back(partition.c_str());
    }
    it->second = {participant_->create_publisher(pub_qos),
                  participant_->create_subscriber(sub_qos)};
  }
  if (it->second.first == nullptr || it->second.second == nullptr) {
    throw transport::TransportError(
        "fastdds: cannot create the publisher/subscriber of partition '" + partition + "'");
  }
  return it->second;
}

template <class Msg, class Sample>
bool FastDdsTransport::create_reader(std::size_t e) {
  const transport::Endpoint& ep = plan().endpoints[e];
  auto listener = std::make_unique<Reader<Msg, Sample>>(*this, e);
  const std::string profile = transport::qos_profile_name(options(), ep.topic, ep.direction);
  dds::DataReader* reader =
      parents(ep.partition)
          .second->create_datareader_with_profile(topics_.at(ep.name), profile, listener.get(),
                                                  dds::StatusMask::all());
  listeners_[e] = std::move(listener);
  return reader != nullptr;
}

namespace {

// The rmw profiles (transport::ros2::qos_of) on top of the file's defaults; no deadline, no
// data sharing, payloads sized per sample (the ROS types are unbounded), plain CDR.
template <class Qos>
void apply_ros2_qos(Qos& q, const transport::ros2::Ros2Qos& r) {
  q.reliability().kind =
      r.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = r.depth;
  q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  q.data_sharing().off();
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  if constexpr (std::is_same_v<Qos, dds::DataWriterQos>) {
    q.representation().m_value.clear();
    q.representation().m_value.push_back(dds::XCDR_DATA_REPRESENTATION);
  }
}

}  // namespace

template <class Msg, class Sample>
bool FastDdsTransport::create_ros2_reader(std::size_t e) {
  const transport::Endpoint& ep = plan().endpoints[e];
  auto listener = std::make_unique<Ros2Reader<Msg, Sample>>(*this, e);
  dds::Subscriber* sub = parents(ep.partition).second;
  dds::DataReaderQos q = sub->get_default_datareader_qos();
  apply_ros2_qos(q, transport::ros2::qos_of(ep, options().ros2));
  dds::DataReader* reader =
      sub->create_datareader(topics_.at(ep.name), q, listener.get(), dds::StatusMask::all());
  listeners_[e] = std::move(listener);
  return reader != nullptr;
}

bool FastDdsTransport::create_ros2(std::size_t e) {
  const transport::Endpoint& ep = plan().endpoints[e];
  if (ep.direction == transport::Direction::kWriter) {
    listeners_[e] = std::make_unique<Listener>(*this, e);
    dds::Publisher* pub = parents(ep.partition).first;
    dds::DataWriterQos q = pub->get_default_datawriter_qos();
    apply_ros2_qos(q, transport::ros2::qos_of(ep, options().ros2));
    writers_[e] =
        pub->create_datawriter(topics_.at(ep.name), q, listeners_[e].get(), dds::StatusMask::all());
    return writers_[e] != nullptr;
  }
  switch (ep.wire) {
    case Wire::kLaserScan:
      return create_ros2_reader<ros2wire::LaserScan, transport::SonarSample>(e);
    case Wire::kRange:
      return create_ros2_reader<ros2wire::Range, transport::SonarSample>(e);
    case Wire::kOdometry:
      return create_ros2_reader<ros2wire::Odometry, transport::PoseSample>(e);
    case Wire::kPoseStamped:
      return create_ros2_reader<ros2wire::PoseStamped, transport::GoalSample>(e);
    case Wire::kTwist:
      return create_ros2_reader<ros2wire::Twist, transport::CommandSample>(e);
    case Wire::kTwistStamped:
      return create_ros2_reader<ros2wire::TwistStamped, transport::CommandSample>(e);
    case Wire::kDiagnosticArray:
      return create_ros2_reader<ros2wire::DiagnosticArray, transport::StatusSample>(e);
    case Wire::kFuzzynav:
      break;
  }
  return false;
}

bool FastDdsTransport::create(std::size_t e) {
  const transport::Endpoint& ep = plan().endpoints[e];
  if (ep.wire != Wire::kFuzzynav) {
    return create_ros2(e);
  }
  if (ep.direction == transport::Direction::kWriter) {
    listeners_[e] = std::make_unique<Listener>(*this, e);
    const std::string profile = transport::qos_profile_name(options(), ep.topic, ep.direction);
    dds::Publisher* pub = parents(ep.partition).first;
    if (ep.topic == Topic::kCommand && options().exclusive_commands) {
      // Hot standby: the strength is the daemon's (dds.ownership_strength), the rest the file's.
      dds::DataWriterQos q;
      if (pub->get_datawriter_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
        return false;
      }
      q.ownership_strength().value = static_cast<std::uint32_t>(options().ownership_strength);
      writers_[e] = pub->create_datawriter(topics_.at(ep.name), q, listeners_[e].get(),
                                           dds::StatusMask::all());
    } else {
      writers_[e] = pub->create_datawriter_with_profile(
          topics_.at(ep.name), profile, listeners_[e].get(), dds::StatusMask::all());
    }
    return writers_[e] != nullptr;
  }
  switch (ep.topic) {
    case Topic::kSonar:
      return create_reader<msg::SonarScan, transport::SonarSample>(e);
    case Topic::kPose:
      return create_reader<msg::Pose2D, transport::PoseSample>(e);
    case Topic::kGoal:
      return create_reader<msg::Goal, transport::GoalSample>(e);
    case Topic::kCommand:
      return create_reader<msg::SteeringCommand, transport::CommandSample>(e);
    case Topic::kStatus:
      return create_reader<msg::PlannerStatus, transport::StatusSample>(e);
    case Topic::kDebug:
      return create_reader<msg::PlannerDebug, transport::DebugSample>(e);
  }
  return false;
}

void FastDdsTransport::wait_acknowledged(std::size_t e, std::int64_t timeout_ns) noexcept {
  if (writers_[e] != nullptr) {
    (void)writers_[e]->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t{static_cast<std::int32_t>(timeout_ns / 1'000'000'000),
                                       static_cast<std::uint32_t>(timeout_ns % 1'000'000'000)});
  }
}

void FastDdsTransport::close() noexcept {
  if (participant_ == nullptr) {
    return;
  }
  (void)participant_->delete_contained_entities();
  (void)dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  topics_.clear();
  parents_.clear();
  writers_.clear();
  listeners_.clear();  // after the entities: no listener of theirs runs any more
}

std::unique_ptr<transport::Transport> make_fastdds_transport(
    const transport::TransportOptions& options) {
  return std::make_unique<FastDdsTransport>(options);
}

}  // namespace fuzzynav::server::fastdds
