#pragma once
// The one bounded wait of the tests: polls `done` until it holds or `timeout` passes.
#include <chrono>
#include <thread>

namespace fuzzynav::testing {

template <class Pred>
bool wait_until(Pred&& done, std::chrono::milliseconds timeout,
                std::chrono::milliseconds poll = std::chrono::milliseconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) {
      return true;
    }
    std::this_thread::sleep_for(poll);
  }
  return done();
}

}  // namespace fuzzynav::testing
