#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>
#include <thread>

#include "fuzzynav_msgs.h"
#include "fuzzynav_msgsPubSubTypes.h"
#include "tests/bench/latency/pong.hpp"

namespace fuzzynav::bench {

namespace dds = eprosima::fastdds::dds;

namespace {

class EchoListener final : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    for (int i = 0; i < 1024 && reader->take_next_sample(&scan_, &info) == ReturnCode_t::RETCODE_OK;
         ++i) {
      if (!info.valid_data || writer_ == nullptr) {
        continue;
      }
      command_.robot_id(scan_.robot_id());
      command_.seq(++seq_);
      command_.sonar_seq(scan_.seq());
      command_.sonar_stamp_ns(scan_.stamp_ns());
      command_.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::steady_clock::now().time_since_epoch())
                            .count());
      command_.robot_state(1);  // active
      if (writer_->write(&command_)) {
        echoes_.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }
  dds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> echoes_{0};

 private:
  fuzzynav::msg::SonarScan scan_;
  fuzzynav::msg::SteeringCommand command_;
  std::uint64_t seq_ = 0;
};

}  // namespace

void forget_fastdds_profiles() {
  eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
}

std::uint64_t run_fastdds_pong(const PongOptions& options, const std::atomic<bool>& stop) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(options.qos_file) != ReturnCode_t::RETCODE_OK ||
      factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(options.qos_file + ": Fast DDS could not load the XML profiles");
  }
  dds::DomainParticipantQos pqos = factory->get_default_participant_qos();
  pqos.name("fuzzynav_bench_pong");
  dds::DomainParticipant* participant = factory->create_participant(options.domain_id, pqos);
  if (participant == nullptr) {
    throw std::runtime_error("pong: cannot create a Fast DDS participant");
  }
  EchoListener listener;
  dds::TypeSupport scan_type(new fuzzynav::msg::SonarScanPubSubType());
  dds::TypeSupport command_type(new fuzzynav::msg::SteeringCommandPubSubType());
  scan_type.register_type(participant);
  command_type.register_type(participant);
  dds::Topic* scan_topic = participant->create_topic(
      options.topic_prefix + "/sonar", scan_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  dds::Topic* command_topic = participant->create_topic(
      options.topic_prefix + "/cmd", command_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  dds::Publisher* publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  dds::Subscriber* subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  dds::DataWriter* writer =
      publisher == nullptr || command_topic == nullptr
          ? nullptr
          : publisher->create_datawriter_with_profile(command_topic, "cmd_writer");
  listener.writer_ = writer;
  dds::DataReader* reader =
      subscriber == nullptr || scan_topic == nullptr
          ? nullptr
          : subscriber->create_datareader_with_profile(scan_topic, "sonar_reader", &listener);
  if (writer == nullptr || reader == nullptr) {
    participant->delete_contained_entities();
    factory->delete_participant(participant);
    throw std::runtime_error(options.qos_file + ": no cmd_writer / sonar_reader profile");
  }
  while (!stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::uint64_t echoes = listener.echoes_.load();
  // The reader goes first so that no callback runs while the writer is deleted.
  subscriber->delete_datareader(reader);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return echoes;
}

}  // namespace fuzzynav::bench
