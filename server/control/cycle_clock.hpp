#pragma once
// The absolute-deadline schedule of the control loop, as pure arithmetic on times passed in:
// slots are start + k * period; a cycle is an overrun when it ends after slot + budget; slots
// that passed while a cycle ran are skipped (counted), never run in a burst to catch up.
#include <cstdint>

namespace fuzzynav::server::control {

struct CycleOutcome {
  std::int64_t lateness_ns = 0;  // wake-up after the slot start
  std::int64_t compute_ns = 0;   // wake-up to end of work
  std::int64_t slack_ns = 0;     // slot + budget - end (negative: overrun)
  bool overrun = false;
  std::uint64_t skipped_slots = 0;
  std::int64_t next_slot_ns = 0;
};

class CycleClock {
 public:
  CycleClock(std::int64_t first_slot_ns, std::int64_t period_ns, std::int64_t budget_ns) noexcept
      : next_slot_ns_(first_slot_ns), period_ns_(period_ns), budget_ns_(budget_ns) {}

  [[nodiscard]] std::int64_t next_slot_ns() const noexcept { return next_slot_ns_; }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }

  // The cycle of slot next_slot_ns() woke at wake_ns and finished at end_ns.
  CycleOutcome complete(std::int64_t wake_ns, std::int64_t end_ns) noexcept {
    CycleOutcome o;
    const std::int64_t slot = next_slot_ns_;
    o.lateness_ns = wake_ns - slot;
    o.compute_ns = end_ns - wake_ns;
    o.slack_ns = slot + budget_ns_ - end_ns;
    o.overrun = o.slack_ns < 0;
    std::int64_t next = slot + period_ns_;
    if (end_ns >= next) {
      o.skipped_slots = static_cast<std::uint64_t>((end_ns - slot) / period_ns_);
      next = slot + static_cast<std::int64_t>(o.skipped_slots + 1) * period_ns_;
    }
    next_slot_ns_ = next;
    o.next_slot_ns = next;
    return o;
  }

 private:
  std::int64_t next_slot_ns_;
  std::int64_t period_ns_;
  std::int64_t budget_ns_;
};

}  // namespace fuzzynav::server::control
