#include "tests/interop/fastdds_probe.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "server/transport/transport.hpp"
#include "tests/interop/interop_support.hpp"

namespace fuzzynav::interop {

std::string fastdds_profile_problem(int domain) {
  namespace dds = eprosima::fastdds::dds;
  const dds::DomainParticipant* p =
      dds::DomainParticipantFactory::get_instance()->lookup_participant(domain);
  if (p == nullptr || !p->get_qos().wire_protocol().builtin.initialPeersList.empty()) {
    return {};
  }
  // Fast DDS 2.9 resets its default participant QoS from loaded XML only when the first
  // participant of the process is created, so get_default_participant_qos() right after
  // load_XML_profiles_file() is still the built-in default for that first participant.
  return "the Fast DDS participant ignores the XML participant profile (no initial peers, so "
         "no loopback unicast discovery with Cyclone DDS): server/fastdds/fastdds_transport.cpp "
         "must call DomainParticipantFactory::load_profiles() after load_XML_profiles_file()";
}

std::string first_fastdds_participant_problem() {
  constexpr int kProbeDomain = 231;
  auto probe = server::transport::make_transport(
      options_for("fastdds", server::transport::Role::kOperator, kProbeDomain));
  probe->start();
  std::string problem = fastdds_profile_problem(kProbeDomain);
  probe->stop();
  return problem;
}

}  // namespace fuzzynav::interop
