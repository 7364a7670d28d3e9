#pragma once
// Hop stamps of the command path, for benchmarks (dds.hop_trace: true; off, nothing is
// allocated and each hop costs one predictable branch). Per command: ring -> the cycle's
// wake-up (its stamp_ns), wake-up -> hand-off to the outbox (the cycle's work), hand-off ->
// a writer has it (the publisher thread's wake-up, or the listener's spin), the DDS write
// call. Printed to stderr when the outbox stops.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

namespace fuzzynav::server::transport {

class HopTrace {
 public:
  enum Hop : std::uint8_t { kRingToWake, kWakeToHandoff, kHandoffToWriter, kWrite, kHopCount };
  explicit HopTrace(bool enabled);
  [[nodiscard]] bool enabled() const noexcept { return capacity_ != 0; }
  // One thread per hop at a time (the hops are recorded by the consumer of the outbox).
  void record(Hop hop, std::int64_t ns) noexcept;
  // Prints and clears the trace (the consumer has stopped).
  void print(std::string_view who);

 private:
  std::size_t capacity_ = 0;
  std::unique_ptr<std::int64_t[]> values_[kHopCount];
  std::size_t counts_[kHopCount] = {};
};

}  // namespace fuzzynav::server::transport
