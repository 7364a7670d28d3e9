#include "server/transport/hop_trace.hpp"

#include <algorithm>
#include <cstdio>

namespace fuzzynav::server::transport {

namespace {
// Values kept per hop (the first ones of a run; enough for a 10,000-sample e2e).
constexpr std::size_t kHopTraceCapacity = 1 << 16;
}  // namespace

HopTrace::HopTrace(bool enabled) {
  if (!enabled) {
    return;
  }
  capacity_ = kHopTraceCapacity;
  for (auto& v : values_) {
    v = std::make_unique<std::int64_t[]>(capacity_);
  }
}

void HopTrace::record(Hop hop, std::int64_t ns) noexcept {
  if (counts_[hop] < capacity_) {
    values_[hop][counts_[hop]++] = ns;
  }
}

void HopTrace::print(std::string_view who) {
  if (!enabled()) {
    return;
  }
  static constexpr const char* kNames[kHopCount] = {
      "sonar ring -> control cycle wake-up (command stamp)",
      "wake-up -> command handed to the outbox (the cycle's work)",
      "hand-off -> a writer thread has it (publisher wake-up or listener spin)", "DDS write call"};
  for (std::size_t h = 0; h < kHopCount; ++h) {
    std::int64_t* v = values_[h].get();
    const std::size_t n = counts_[h];
    if (n == 0) {
      continue;
    }
    std::sort(v, v + n);  // the run is over: the trace may be reordered
    auto at = [&](double q) {
      return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(n - 1))]) / 1e3;
    };
    std::fprintf(stderr, "hops %.*s: %s: n %zu p50 %.1f us p99 %.1f us max %.1f us\n",
                 static_cast<int>(who.size()), who.data(), kNames[h], n, at(0.5), at(0.99),
                 at(1.0));
    counts_[h] = 0;
  }
}

}  // namespace fuzzynav::server::transport
