// An identity that moves its writer into another robot's partition after creation: the Fast
// DDS API allows a publisher's partition to change at run time (set_qos), after its own stack
// checked the permissions for the first partition. Two cases: robot1's identity creates a
// sonar writer in partition robot1, switches the publisher to partition robot2 and writes
// sonar keyed robot2; operator2's identity (an operator bound to robot2 only) creates a goal
// writer in partition robot2, switches it to partition robot1 and writes goals keyed robot1.
// Whatever happens on the way (set_qos refused, the remote access control refusing the
// changed writer, or the service reading it in the other partition), the other robot must
// never appear in the service's tables. The goal case runs against a Fast DDS service only
// (see the cases below).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <ostream>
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

// Who moves which writer from where to where, keyed with the robot of the new partition.
struct Switch {
  const char* identity;
  Topic topic;  // sonar or goal
  const char* from;
  const char* to;
};

struct SwitchCase {
  const char* service;
  Switch move;
};
void PrintTo(const SwitchCase& c, std::ostream* os) {
  *os << c.service << " service, " << c.move.identity << " " << to_string(c.move.topic) << " "
      << c.move.from << " -> " << c.move.to;
}

class PartitionSwitch : public ::testing::TestWithParam<SwitchCase> {};

// The message the moved writer sends, keyed `robot`.
fuzzynav::msg::SonarScan message(fuzzynav::msg::SonarScan m, const std::string& robot,
                                 std::uint64_t seq) {
  m.robot_id(robot);
  m.readings().resize(1);
  m.readings()[0].range_m(1.0);
  m.readings()[0].max_range_m(5.0);
  m.readings()[0].valid(true);
  m.seq(seq);
  return m;
}
fuzzynav::msg::Goal message(fuzzynav::msg::Goal m, const std::string& robot, std::uint64_t seq) {
  m.robot_id(robot);
  m.x_m(-50.0);
  m.tolerance_m(0.5);
  m.active(true);
  m.seq(seq);
  return m;
}

// Creates the writer of `Msg` in partition move.from with move.identity's permissions, waits for
// the service to match it, moves it to move.to and writes for 2 s.
template <class PubSubType, class Msg>
void move_and_write(server::transport::Transport& service, const Switch& move) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(src("config/qos/fastdds_profiles.xml")),
            ReturnCode_t::RETCODE_OK);
  // Applies the file's default participant profile (its initial peers: loopback discovery
  // with Cyclone DDS), as the Fast DDS transport does.
  ASSERT_EQ(factory->load_profiles(), ReturnCode_t::RETCODE_OK);
  dds::DomainParticipantQos pqos = factory->get_default_participant_qos();
  server::fastdds::add_security_properties(pqos, identity(move.identity));
  dds::DomainParticipant* participant = factory->create_participant(kTransportDomain, pqos);
  ASSERT_NE(participant, nullptr);
  struct Cleanup {
    dds::DomainParticipantFactory* factory;
    dds::DomainParticipant* participant;
    ~Cleanup() {
      (void)participant->delete_contained_entities();
      (void)factory->delete_participant(participant);
    }
  } cleanup{factory, participant};
  dds::TypeSupport type(new PubSubType());
  ASSERT_EQ(type.register_type(participant), ReturnCode_t::RETCODE_OK);
  const std::string topic_name = std::string("fuzzynav/") + std::string(to_string(move.topic));
  dds::Topic* topic =
      participant->create_topic(topic_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back(move.from);
  dds::Publisher* publisher = participant->create_publisher(pub_qos);
  ASSERT_NE(publisher, nullptr);
  dds::DataWriter* writer = publisher->create_datawriter_with_profile(
      topic, std::string(to_string(move.topic)) + "_writer");
  ASSERT_NE(writer, nullptr) << move.identity << " may publish " << topic_name << " in partition "
                             << move.from;
  ASSERT_TRUE(wait_until([&] { return service.matched(move.topic) == 1; }, 20s));

  pub_qos.partition().clear();
  pub_qos.partition().push_back(move.to);
  const bool switched = publisher->set_qos(pub_qos) == ReturnCode_t::RETCODE_OK;
  std::printf("set_qos to partition %s: %s\n", move.to, switched ? "accepted" : "refused");

  const auto until = std::chrono::steady_clock::now() + 2s;
  for (std::uint64_t seq = 1; std::chrono::steady_clock::now() < until; ++seq) {
    Msg m = message(Msg(), move.to, seq);
    (void)writer->write(&m);
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);
}

TEST_P(PartitionSwitch, MovedWriterNeverFeedsAnotherRobot) {
  const Switch& move = GetParam().move;
  auto service = start_transport(Role::kService, GetParam().service, "svc", identity("fuzzynavd"),
                                 kTransportDomain);
  if (move.topic == Topic::kGoal) {
    move_and_write<fuzzynav::msg::GoalPubSubType, fuzzynav::msg::Goal>(*service, move);
  } else {
    move_and_write<fuzzynav::msg::SonarScanPubSubType, fuzzynav::msg::SonarScan>(*service, move);
  }
  const auto i = static_cast<std::size_t>(move.topic);
  std::printf("service: %s matched %zu, received %llu, identity mismatches %llu\n",
              std::string(to_string(move.topic)).c_str(), service->matched(move.topic),
              static_cast<unsigned long long>(service->counters().received[i]),
              static_cast<unsigned long long>(service->counters().identity_mismatches));
  EXPECT_FALSE(service->inbox().robots().find(move.to).has_value())
      << move.identity << "'s identity fed " << move.to << "'s slot after moving its writer to "
      << "partition " << move.to;
  service->stop();
}

INSTANTIATE_TEST_SUITE_P(
    Services, PartitionSwitch,
    ::testing::Values(SwitchCase{"fastdds", {"robot1", Topic::kSonar, "robot1", "robot2"}},
                      SwitchCase{"cyclonedds", {"robot1", Topic::kSonar, "robot1", "robot2"}},
                      // Fast DDS only: a Fast DDS operator2 never authenticates with a Cyclone
                      // DDS service (the side that starts the PKI-DH handshake follows from the
                      // two identities' GUIDs, which derive from their certificate subjects, and
                      // here it is Fast DDS: README "Security", mixed vendors).
                      SwitchCase{"fastdds", {"operator2", Topic::kGoal, "robot2", "robot1"}}),
    [](const auto& p) {
      return std::string(p.param.service) + "_" + p.param.move.identity + "_" +
             std::string(to_string(p.param.move.topic));
    });

}  // namespace
}  // namespace fuzzynav::testing
