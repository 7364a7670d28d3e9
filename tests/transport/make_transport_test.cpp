// make_transport(): an unknown backend is a clear error.
#include <gtest/gtest.h>

#include <string>

#include "server/transport/transport.hpp"

namespace fuzzynav::server::transport {
namespace {

TEST(MakeTransport, UnknownBackendIsAClearError) {
  TransportOptions o;
  o.backend = "zeromq";
  try {
    (void)make_transport(o);
    FAIL() << "expected TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown transport backend 'zeromq'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fuzzynav::server::transport
