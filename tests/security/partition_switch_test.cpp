// A robot identity that moves its writer into another robot's partition after creation: the
// Fast DDS API allows a publisher's partition to change at run time (set_qos), after its
// own stack checked the permissions for the first partition. robot1's identity creates a
// sonar writer in partition robot1, switches the publisher to partition robot2 and writes
// sonar keyed robot2. Whatever happens on the way (set_qos refused, the remote access control
// refusing the changed writer, or the service reading it in robot2's partition), robot2 must
// never appear in the service's tables.
#include <gtest/gtest.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>
#include <thread>

#include "fuzzynav_msgsPubSubTypes.h"
#include "server/fastdds/security_properties.hpp"
#include "server/transport/backends.hpp"
#include "tests/security/secure_fixture.hpp"

namespace fuzzynav::testing {
namespace {

using namespace std::chrono_literals;
namespace dds = eprosima::fastdds::dds;
using server::transport::Role;
using server::transport::Topic;

class PartitionSwitch : public ::testing::TestWithParam<const char*> {};

TEST_P(PartitionSwitch, MovedWriterNeverFeedsAnotherRobot) {
  auto service =
      start_transport(Role::kService, GetParam(), "svc", identity("fuzzynavd"), kTransportDomain);

  auto* factory = dds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(src("config/qos/fastdds_profiles.xml")),
            ReturnCode_t::RETCODE_OK);
  // Applies the file's default participant profile (its initial peers: loopback discovery
  // with Cyclone DDS), as the Fast DDS transport does.
  ASSERT_EQ(factory->load_profiles(), ReturnCode_t::RETCODE_OK);
  dds::DomainParticipantQos pqos = factory->get_default_participant_qos();
  server::fastdds::add_security_properties(pqos, identity("robot1"));
  dds::DomainParticipant* participant = factory->create_participant(kTransportDomain, pqos);
  ASSERT_NE(participant, nullptr);
  dds::TypeSupport type(new fuzzynav::msg::SonarScanPubSubType());
  ASSERT_EQ(type.register_type(participant), ReturnCode_t::RETCODE_OK);
  dds::Topic* topic =
      participant->create_topic("fuzzynav/sonar", type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back("robot1");
  dds::Publisher* publisher = participant->create_publisher(pub_qos);
  ASSERT_NE(publisher, nullptr);
  dds::DataWriter* writer = publisher->create_datawriter_with_profile(topic, "sonar_writer");
  ASSERT_NE(writer, nullptr) << "robot1 may publish sonar in its own partition";
  ASSERT_TRUE(wait_until([&] { return service->matched(Topic::kSonar) == 1; }, 20s));

  pub_qos.partition().clear();
  pub_qos.partition().push_back("robot2");
  const bool switched = publisher->set_qos(pub_qos) == ReturnCode_t::RETCODE_OK;
  std::printf("set_qos to partition robot2: %s\n", switched ? "accepted" : "refused");

  fuzzynav::msg::SonarScan m;
  m.robot_id("robot2");
  m.readings().resize(1);
  m.readings()[0].range_m(1.0);
  m.readings()[0].max_range_m(5.0);
  m.readings()[0].valid(true);
  const auto until = std::chrono::steady_clock::now() + 2s;
  for (std::uint64_t seq = 1; std::chrono::steady_clock::now() < until; ++seq) {
    m.seq(seq);
    (void)writer->write(&m);
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);
  std::printf("service: sonar matched %zu, received %llu, identity mismatches %llu\n",
              service->matched(Topic::kSonar),
              static_cast<unsigned long long>(
                  service->counters().received[static_cast<std::size_t>(Topic::kSonar)]),
              static_cast<unsigned long long>(service->counters().identity_mismatches));
  EXPECT_FALSE(service->inbox().robots().find("robot2").has_value())
      << "robot1's identity fed robot2's slot after moving its writer to partition robot2";
  (void)participant->delete_contained_entities();
  (void)factory->delete_participant(participant);
  service->stop();
}

INSTANTIATE_TEST_SUITE_P(Services, PartitionSwitch, ::testing::Values("fastdds", "cyclonedds"));

}  // namespace
}  // namespace fuzzynav::testing
