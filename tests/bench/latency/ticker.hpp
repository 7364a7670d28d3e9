#pragma once
// Calls a function at a fixed rate on its own thread, on absolute deadlines (missed slots are
// skipped and counted, never bursted), optionally under SCHED_FIFO: the robots' clock.
#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>
#include <utility>

#include "tests/bench/latency/bench_env.hpp"

namespace fuzzynav::bench {

class Ticker {
 public:
  // fn(slot_ns): called once per slot; slot_ns is the slot's nominal time. phase_ns >= 0: the
  // slots lie on the absolute grid k * period + phase_ns (tickers with spread phases take
  // turns instead of all firing at once); < 0: the first slot is one period from now.
  Ticker(double rate_hz, int fifo_priority, std::function<void(std::int64_t)> fn,
         std::int64_t phase_ns = -1)
      : period_ns_(static_cast<std::int64_t>(1e9 / rate_hz)), fn_(std::move(fn)) {
    thread_ = std::thread([this, fifo_priority, phase_ns] {
      fifo_ = set_thread_fifo(fifo_priority);
      const std::int64_t start = monotonic_ns();
      std::int64_t slot = phase_ns < 0
                              ? start + period_ns_
                              : (start / period_ns_ + 1) * period_ns_ + phase_ns % period_ns_;
      while (!stop_.load(std::memory_order_relaxed) && !g_stop_requested.load()) {
        sleep_until_ns(slot);
        fn_(slot);
        ticks_.fetch_add(1, std::memory_order_relaxed);
        slot += period_ns_;
        const std::int64_t now = monotonic_ns();
        if (now > slot) {
          late_.fetch_add(1, std::memory_order_relaxed);
          while (slot <= now) {
            slot += period_ns_;
            skipped_.fetch_add(1, std::memory_order_relaxed);
          }
        }
      }
    });
  }
  ~Ticker() { stop(); }
  Ticker(const Ticker&) = delete;
  Ticker& operator=(const Ticker&) = delete;

  void stop() {
    stop_.store(true);
    if (thread_.joinable()) {
      thread_.join();
    }
  }
  [[nodiscard]] std::uint64_t ticks() const noexcept { return ticks_.load(); }
  [[nodiscard]] std::uint64_t late_ticks() const noexcept { return late_.load(); }
  [[nodiscard]] std::uint64_t skipped_slots() const noexcept { return skipped_.load(); }
  [[nodiscard]] bool fifo() const noexcept { return fifo_.load(); }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::function<void(std::int64_t)> fn_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> fifo_{false};
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> late_{0};
  std::atomic<std::uint64_t> skipped_{0};
  std::thread thread_;
};

}  // namespace fuzzynav::bench
