#pragma once
// Looks inside the Fast DDS participant that a fastdds transport created, to tell a known
// backend defect from an interoperability failure.
#include <string>

namespace fuzzynav::interop {

// Empty when the Fast DDS participant on `domain` was built from the XML participant profile
// (unicast initial peers on 127.0.0.1); otherwise why not. No participant: empty.
std::string fastdds_profile_problem(int domain);

}  // namespace fuzzynav::interop
