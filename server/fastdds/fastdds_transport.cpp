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
#include <utility>
#include <vector>

#include "fuzzynav_msgsPubSubTypes.h"
#include "server/fastdds/participant_transports.hpp"
#include "server/fastdds/security_properties.hpp"
#include "server/fastdds/wire.hpp"
#include "server/transport/backends.hpp"

namespace fuzzynav::server::fastdds {

namespace dds = eprosima::fastdds::dds;
using transport::Topic;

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
  bool send(std::size_t e, const transport::SonarSample& s) override { return put(e, s, sonar_); }
  bool send(std::size_t e, const transport::PoseSample& s) override { return put(e, s, pose_); }
  bool send(std::size_t e, const transport::GoalSample& s) override { return put(e, s, goal_); }
  bool send(std::size_t e, const transport::CommandSample& s) override {
    return put(e, s, command_);
  }
  bool send(std::size_t e, const transport::StatusSample& s) override { return put(e, s, status_); }

 private:
  // The listener of endpoint `e`: counts its events; a reader's takes samples into a scratch
  // message of its own (the sonar sequence keeps its capacity) and delivers them.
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

  template <class PubSubType>
  void create_topic(Topic topic);
  std::pair<dds::Publisher*, dds::Subscriber*> parents(const std::string& partition);
  template <class Msg, class Sample>
  bool create_reader(std::size_t e);
  template <class Sample, class Msg>
  bool put(std::size_t e, const Sample& s, Msg& m) {
    dds::DataWriter* w = writers_[e];
    to_wire(s, m);
    return w != nullptr && w->write(&m);
  }

  dds::DomainParticipant* participant_ = nullptr;
  std::array<dds::Topic*, transport::kTopicCount> topics_{};
  std::map<std::string, std::pair<dds::Publisher*, dds::Subscriber*>> parents_;  // by partition
  std::vector<dds::DataWriter*> writers_;             // by endpoint (nullptr: a reader, or refused)
  std::vector<std::unique_ptr<Listener>> listeners_;  // by endpoint

  // Send scratch of whichever thread drains the outbox (one at a time).
  msg::SonarScan sonar_;
  msg::Pose2D pose_;
  msg::Goal goal_;
  msg::SteeringCommand command_;
  msg::PlannerStatus status_;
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
    create_topic<msg::SonarScanPubSubType>(Topic::kSonar);
    create_topic<msg::Pose2DPubSubType>(Topic::kPose);
    create_topic<msg::GoalPubSubType>(Topic::kGoal);
    create_topic<msg::SteeringCommandPubSubType>(Topic::kCommand);
    create_topic<msg::PlannerStatusPubSubType>(Topic::kStatus);
  } catch (...) {
    close();
    throw;
  }
}

template <class PubSubType>
void FastDdsTransport::create_topic(Topic topic) {
  if (!plan().topics[transport::index(topic)]) {
    return;
  }
  dds::TypeSupport type(new PubSubType());
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw transport::TransportError("fastdds: cannot register type " + type.get_type_name());
  }
  const std::string name = topic_name(topic);
  topics_[transport::index(topic)] =
      participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (topics_[transport::index(topic)] == nullptr) {
    throw transport::TransportError("fastdds: cannot create topic " + name);
  }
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
  const std::string profile = std::string(transport::to_string(ep.topic)) + "_reader";
  dds::DataReader* reader =
      parents(ep.partition)
          .second->create_datareader_with_profile(topics_[transport::index(ep.topic)], profile,
                                                  listener.get(), dds::StatusMask::all());
  listeners_[e] = std::move(listener);
  return reader != nullptr;
}

bool FastDdsTransport::create(std::size_t e) {
  const transport::Endpoint& ep = plan().endpoints[e];
  if (ep.direction == transport::Direction::kWriter) {
    listeners_[e] = std::make_unique<Listener>(*this, e);
    const std::string profile = std::string(transport::to_string(ep.topic)) + "_writer";
    writers_[e] =
        parents(ep.partition)
            .first->create_datawriter_with_profile(topics_[transport::index(ep.topic)], profile,
                                                   listeners_[e].get(), dds::StatusMask::all());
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
  topics_.fill(nullptr);
  parents_.clear();
  writers_.clear();
  listeners_.clear();  // after the entities: no listener of theirs runs any more
}

std::unique_ptr<transport::Transport> make_fastdds_transport(
    const transport::TransportOptions& options) {
  return std::make_unique<FastDdsTransport>(options);
}

}  // namespace fuzzynav::server::fastdds
