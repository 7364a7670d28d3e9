#pragma once
// Looks inside the Fast DDS participant that a fastdds transport created, to tell a known
// backend defect from an interoperability failure.
#include <string>

namespace fuzzynav::interop {

// Empty when the Fast DDS participant on `domain` was built from the XML participant profile
// (unicast initial peers on 127.0.0.1); otherwise why not. No participant: empty.
std::string fastdds_profile_problem(int domain);

// The same for a fresh Fast DDS transport of this process. Call it before any other Fast DDS
// participant exists: it then stands for the first (and only) participant of another process
// of this build, such as a daemon, a simulator or interop_peer.
std::string first_fastdds_participant_problem();

}  // namespace fuzzynav::interop
