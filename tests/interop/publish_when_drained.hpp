#pragma once
// Shared by the interop tests that publish from a polling loop.
#include <gtest/gtest.h>

#include "server/transport/transport.hpp"

namespace fuzzynav::interop {

// Publishes again only once the previous samples left the outbox: the tests' polling loops can
// outpace the publisher thread (TSan, a loaded machine), and a full outbox refuses by design.
template <class... Samples>
void publish_when_drained(server::transport::Transport& t, const Samples&... samples) {
  if (t.outbox().empty()) {
    ([&] { EXPECT_TRUE(t.outbox().publish(samples)); }(), ...);
  }
}

}  // namespace fuzzynav::interop
