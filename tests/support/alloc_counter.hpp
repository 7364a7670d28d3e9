#pragma once
// Counts heap allocations made by the calling thread while a scope is armed.
// Linking fuzzynav::alloc_counter replaces the global operator new/delete family; the
// counter is thread-local, so DDS or logging threads do not pollute a control-thread count.
#include <cstddef>
#include <cstdint>

namespace fuzzynav::testing {

// Number of operator new / malloc-family calls on this thread since the process began.
std::uint64_t thread_allocation_count() noexcept;

class AllocationScope {
 public:
  AllocationScope() noexcept : start_(thread_allocation_count()) {}
  [[nodiscard]] std::uint64_t allocations() const noexcept {
    return thread_allocation_count() - start_;
  }

 private:
  std::uint64_t start_;
};

}  // namespace fuzzynav::testing
