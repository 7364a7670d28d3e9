// dds.shared_memory: false on a Fast DDS participant (server/fastdds/participant_transports.hpp):
// the shipped profile's SHM transport goes, UDP stays; the built-in set becomes UDPv4; a
// participant with nothing but shared memory is refused with the profile file's name.
// dds.fastdds_discovery_servers: the participant becomes a Discovery Server client of the
// servers, with the GUID prefixes `fastdds discovery -i N` gives them, and no initial peers.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "server/fastdds/participant_transports.hpp"
#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;

int count_shm(const dds::DomainParticipantQos& q) {
  int n = 0;
  for (const auto& d : q.transport().user_transports) {
    n += std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(d) != nullptr ? 1 : 0;
  }
  return n;
}

int count_udp(const dds::DomainParticipantQos& q) {
  int n = 0;
  for (const auto& d : q.transport().user_transports) {
    n += std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(d) != nullptr ? 1 : 0;
  }
  return n;
}

TEST(FastDdsTransports, TheShippedProfileLosesItsSharedMemoryAndKeepsUdp) {
  const std::string profiles = FUZZYNAV_SOURCE_DIR "/config/qos/fastdds_profiles.xml";
  auto* factory = dds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(profiles), ReturnCode_t::RETCODE_OK);
  ASSERT_EQ(factory->load_profiles(), ReturnCode_t::RETCODE_OK);
  dds::DomainParticipantQos q = factory->get_default_participant_qos();
  ASSERT_FALSE(q.transport().use_builtin_transports);
  ASSERT_EQ(count_shm(q), 1);  // the profile as shipped: SHM and UDP on loopback
  ASSERT_EQ(count_udp(q), 1);
  drop_shared_memory(q, profiles);
  EXPECT_EQ(count_shm(q), 0);
  ASSERT_EQ(q.transport().user_transports.size(), 1U);
  EXPECT_EQ(count_udp(q), 1);
  // The profile's own UDP descriptor (its 127.0.0.1 whitelist), not a default one.
  const auto kept = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(
      q.transport().user_transports.front());
  ASSERT_NE(kept, nullptr);
  ASSERT_EQ(kept->interfaceWhiteList.size(), 1U);
  EXPECT_EQ(kept->interfaceWhiteList.front(), "127.0.0.1");
}

TEST(FastDdsTransports, TheBuiltInSetBecomesUdpAlone) {
  dds::DomainParticipantQos q;
  ASSERT_TRUE(q.transport().use_builtin_transports);
  drop_shared_memory(q, "");
  EXPECT_FALSE(q.transport().use_builtin_transports);
  EXPECT_EQ(count_shm(q), 0);
  EXPECT_EQ(count_udp(q), 1);
}

TEST(FastDdsTransports, SharedMemoryAloneIsRefusedNamingTheProfile) {
  dds::DomainParticipantQos q;
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.push_back(std::make_shared<rtps::SharedMemTransportDescriptor>());
  try {
    drop_shared_memory(q, "my_profiles.xml");
    FAIL() << "no error";
  } catch (const transport::TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("my_profiles.xml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dds.shared_memory"), std::string::npos) << e.what();
  }
}

dds::DomainParticipantQos shipped_participant_qos() {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  EXPECT_EQ(factory->load_XML_profiles_file(FUZZYNAV_SOURCE_DIR "/config/qos/fastdds_profiles.xml"),
            ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(factory->load_profiles(), ReturnCode_t::RETCODE_OK);
  return factory->get_default_participant_qos();
}

TEST(FastDdsTransports, DiscoveryServersMakeTheParticipantTheirClient) {
  namespace fr = eprosima::fastrtps::rtps;
  dds::DomainParticipantQos q = shipped_participant_qos();
  const fr::BuiltinAttributes& b = q.wire_protocol().builtin;
  ASSERT_EQ(b.discovery_config.discoveryProtocol, fr::DiscoveryProtocol_t::SIMPLE);
  ASSERT_EQ(b.initialPeersList.size(), 1U);  // 127.0.0.1

  use_discovery_servers(q, {{"127.0.0.1", 11816}, {"10.0.0.5", 11811}});
  EXPECT_EQ(b.discovery_config.discoveryProtocol, fr::DiscoveryProtocol_t::CLIENT);
  EXPECT_EQ(b.initialPeersList.size(), 0U);
  const std::vector<eprosima::fastdds::rtps::RemoteServerAttributes> servers(
      b.discovery_config.m_DiscoveryServers.begin(), b.discovery_config.m_DiscoveryServers.end());
  ASSERT_EQ(servers.size(), 2U);
  // The prefix of `fastdds discovery -i N` is 44.53.N.5f.45.50.52.4f.53.49.4d.41.
  struct Expected {
    const char* prefix;
    const char* address;
    std::uint32_t port;
  };
  const std::array<Expected, 2> expected = {{
      {"44.53.00.5f.45.50.52.4f.53.49.4d.41", "127.0.0.1", 11816},
      {"44.53.01.5f.45.50.52.4f.53.49.4d.41", "10.0.0.5", 11811},
  }};
  for (std::size_t i = 0; i < servers.size(); ++i) {
    fr::GuidPrefix_t prefix;
    std::istringstream(expected[i].prefix) >> prefix;
    EXPECT_EQ(servers[i].guidPrefix, prefix) << i;
    ASSERT_EQ(servers[i].metatrafficUnicastLocatorList.size(), 1U);
    const fr::Locator_t& l = *servers[i].metatrafficUnicastLocatorList.begin();
    EXPECT_EQ(l.kind, LOCATOR_KIND_UDPv4);
    EXPECT_EQ(fr::IPLocator::ip_to_string(l), expected[i].address);
    EXPECT_EQ(l.port, expected[i].port);
  }
}

TEST(FastDdsTransports, NoDiscoveryServersLeaveSimpleDiscovery) {
  dds::DomainParticipantQos q = shipped_participant_qos();
  const dds::DomainParticipantQos before = q;
  use_discovery_servers(q, {});
  EXPECT_TRUE(q == before);
}

}  // namespace
}  // namespace fuzzynav::server::fastdds
