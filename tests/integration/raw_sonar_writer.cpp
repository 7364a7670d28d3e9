#include "tests/integration/raw_sonar_writer.hpp"

#include <cmath>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>

#include "fuzzynav_msgs.h"
#include "fuzzynav_msgsPubSubTypes.h"

namespace fuzzynav::testing {

namespace dds = eprosima::fastdds::dds;

struct RawSonarWriter::Impl {
  dds::DomainParticipant* participant = nullptr;
  dds::DataWriter* writer = nullptr;
  std::uint64_t seq = 0;
};

RawSonarWriter::RawSonarWriter(int domain, const std::string& profiles_file) : impl_(new Impl) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  (void)factory->load_XML_profiles_file(profiles_file);
  impl_->participant = factory->create_participant(domain, factory->get_default_participant_qos());
  if (impl_->participant == nullptr) {
    throw std::runtime_error("raw writer: no participant");
  }
  dds::TypeSupport type(new fuzzynav::msg::SonarScanPubSubType());
  type.register_type(impl_->participant);
  dds::Topic* topic = impl_->participant->create_topic("fuzzynav/sonar", type.get_type_name(),
                                                       dds::TOPIC_QOS_DEFAULT);
  dds::Publisher* pub = impl_->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl_->writer = pub->create_datawriter_with_profile(topic, "sonar_writer");
  if (impl_->writer == nullptr) {
    throw std::runtime_error("raw writer: no data writer");
  }
}

RawSonarWriter::~RawSonarWriter() {
  impl_->participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
  delete impl_;
}

bool RawSonarWriter::matched() const {
  dds::PublicationMatchedStatus status;
  impl_->writer->get_publication_matched_status(status);
  return status.current_count > 0;
}

bool RawSonarWriter::write_ring(const std::string& robot_id, std::size_t count, bool unregister) {
  fuzzynav::msg::SonarScan scan;
  scan.robot_id(robot_id);
  scan.seq(++impl_->seq);
  scan.readings().resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    auto& r = scan.readings()[i];
    r.bearing_rad(-M_PI + 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(count));
    r.range_m(3.0);
    r.min_range_m(0.1);
    r.max_range_m(5.0);
    r.valid(true);
  }
  const bool written = impl_->writer->write(&scan);
  if (unregister) {
    (void)impl_->writer->unregister_instance(&scan, dds::HANDLE_NIL);
  }
  return written;
}

}  // namespace fuzzynav::testing
