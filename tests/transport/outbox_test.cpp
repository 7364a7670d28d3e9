// The outbox (outbox.hpp) with the inbox that feeds it, no DDS: the reply on receive (when a
// sonar delivery wakes a parked event-triggered control thread, the delivering listener thread
// writes that cycle's command itself; a control thread that never parks, a periodic loop,
// leaves every write to the publisher thread). Every command is written exactly once either
// way, nothing is written after stop, and publishing never allocates.
#include "server/transport/outbox.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <thread>

#include "server/transport/inbox.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::transport {
namespace {

using namespace std::chrono_literals;

constexpr int kScans = 50;

// Records which thread wrote each command.
class ThreadRecorder final : public OutboxWriter {
 public:
  bool write(const SonarSample& /*s*/) override { return true; }
  bool write(const PoseSample& /*s*/) override { return true; }
  bool write(const GoalSample& /*s*/) override { return true; }
  bool write(const StatusSample& /*s*/) override { return true; }
  bool write(const DebugSample& /*s*/) override {
    debug_written.fetch_add(1);
    return true;
  }
  bool write(const CommandSample& s) override {
    (std::this_thread::get_id() == listener_id ? by_listener : by_other).fetch_add(1);
    if (s.sonar_seq <= last_seq.exchange(s.sonar_seq)) {
      duplicates.fetch_add(1);
    }
    return true;
  }

  std::atomic<int> by_listener{0};
  std::atomic<int> by_other{0};
  std::atomic<std::uint64_t> last_seq{0};
  std::atomic<int> duplicates{0};
  std::atomic<int> debug_written{0};
  std::thread::id listener_id;
};

// The service's two ports wired as a Transport wires them, with the real publisher thread.
struct Ports {
  explicit Ports(bool reply_on_receive = true)
      : inbox(Role::kService, 4, counters), outbox(options(reply_on_receive), counters) {
    inbox.reply_through(&outbox);
  }
  ~Ports() { outbox.stop(1'000'000'000); }
  Ports(const Ports&) = delete;
  Ports& operator=(const Ports&) = delete;

  void start() { outbox.start(writer); }
  // As a DDS listener delivers a scan.
  void send_scan(std::uint64_t seq) {
    (void)inbox.deliver<SonarSample>("r1", [seq](SonarSample& s) {
      s.seq = seq;
      return true;
    });
  }

  realtime::Counters<EventCounters> counters;
  Inbox inbox;
  Outbox outbox;
  ThreadRecorder writer;

 private:
  static OutboxOptions options(bool reply_on_receive) {
    OutboxOptions o;
    o.role = Role::kService;
    o.max_robots = 4;
    o.reply_on_receive = reply_on_receive;
    // Who writes is the question here, not how fast: a listener waits long enough for a
    // control thread that a loaded machine (or TSan) schedules late.
    o.reply_wait_ns = 200'000'000;
    return o;
  }
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The control thread of an event-triggered loop: park, answer the newest scan, park again.
// `park` false: a periodic loop, which polls and never parks on the doorbell.
void control_thread(Ports& t, const std::atomic<bool>& stop, bool park, std::atomic<int>& handoffs,
                    std::atomic<std::uint64_t>& allocations) {
  realtime::Doorbell& bell = t.inbox.sonar_doorbell();
  std::uint32_t served = bell.rings();
  std::uint64_t answered = 0;
  while (!stop.load()) {
    if (park) {
      (void)bell.wait(served, now_ns() + 5'000'000);
    } else {
      std::this_thread::sleep_for(100us);
    }
    served = bell.rings();
    (void)bell.take(0);
    const SonarSample* s = t.inbox.latest_sonar(0);
    if (s == nullptr || s->seq == answered) {
      continue;
    }
    answered = s->seq;
    CommandSample c;
    c.robot_id.assign("r1");
    c.sonar_seq = s->seq;
    fuzzynav::testing::AllocationScope scope;  // the control thread's hand-off never allocates
    if (t.outbox.publish(c)) {
      handoffs.fetch_add(1);
    }
    allocations.fetch_add(scope.allocations());
  }
}

struct RunResult {
  int by_listener = 0;
  int by_other = 0;
  int handoffs = 0;
  int duplicates = 0;
  std::uint64_t allocations = 0;
};

RunResult run_scans(bool park, bool reply_on_receive = true) {
  Ports t(reply_on_receive);
  t.writer.listener_id = std::this_thread::get_id();  // this test thread plays the DDS listener
  t.start();
  std::atomic<bool> stop{false};
  std::atomic<int> handoffs{0};
  std::atomic<std::uint64_t> allocations{0};
  std::thread control([&] { control_thread(t, stop, park, handoffs, allocations); });
  for (int k = 1; k <= kScans; ++k) {
    // The previous answer is out and the control thread is idle again.
    for (int i = 0; i < 2000 && t.writer.last_seq.load() != static_cast<std::uint64_t>(k - 1);
         ++i) {
      std::this_thread::sleep_for(100us);
    }
    std::this_thread::sleep_for(500us);
    t.send_scan(static_cast<std::uint64_t>(k));
  }
  for (int i = 0; i < 2000 && t.writer.last_seq.load() != kScans; ++i) {
    std::this_thread::sleep_for(100us);
  }
  stop.store(true);
  control.join();
  t.outbox.stop(1'000'000'000);
  return {t.writer.by_listener.load(), t.writer.by_other.load(), handoffs.load(),
          t.writer.duplicates.load(), allocations.load()};
}

TEST(ReplyOnReceive, ParkedControlThreadsCommandIsWrittenByTheWakingListener) {
  const RunResult r = run_scans(true);
  EXPECT_EQ(r.handoffs, kScans);
  EXPECT_EQ(r.by_listener + r.by_other, kScans);  // each exactly once
  EXPECT_EQ(r.duplicates, 0);
  EXPECT_EQ(r.allocations, 0U);
  // The listener waits up to 200 ms for the cycle (reply_wait_ns above); only a control
  // thread descheduled that long leaves a write to the publisher thread.
  EXPECT_GE(r.by_listener, kScans / 2) << "publisher thread wrote " << r.by_other;
}

TEST(ReplyOnReceive, PeriodicLoopNeverParksSoThePublisherThreadWritesEverything) {
  const RunResult r = run_scans(false);
  EXPECT_EQ(r.handoffs, kScans);
  EXPECT_EQ(r.by_other, kScans);
  EXPECT_EQ(r.by_listener, 0);
  EXPECT_EQ(r.duplicates, 0);
}

TEST(ReplyOnReceive, SwitchedOffByTheOptionEveryWriteIsThePublisherThreads) {
  const RunResult r = run_scans(true, false);
  EXPECT_EQ(r.by_other, kScans);
  EXPECT_EQ(r.by_listener, 0);
}

TEST(ReplyOnReceive, NothingIsWrittenAfterStop) {
  Ports t;
  t.writer.listener_id = std::this_thread::get_id();
  t.start();
  std::atomic<bool> parked_forever{false};
  realtime::Doorbell& bell = t.inbox.sonar_doorbell();
  std::thread control([&] {
    const std::uint32_t seen = bell.rings();
    parked_forever.store(true);
    (void)bell.wait(seen, now_ns() + 200'000'000);
  });
  while (!parked_forever.load()) {
    std::this_thread::sleep_for(100us);
  }
  std::this_thread::sleep_for(2ms);
  t.outbox.stop(1'000'000'000);
  CommandSample c;
  c.robot_id.assign("r1");
  c.sonar_seq = 1;
  (void)t.outbox.publish(c);  // queued, but the writer side is gone
  t.send_scan(1);             // wakes the parked thread; the listener must not write after stop
  control.join();
  EXPECT_EQ(t.writer.by_listener.load() + t.writer.by_other.load(), 0);
}

TEST(Outbox, PublishNeverAllocatesRefusesTopicsTheRoleDoesNotPublishAndCountsDrops) {
  realtime::Counters<EventCounters> counters;
  OutboxOptions o;
  o.role = Role::kService;
  o.max_robots = 1;  // 18 commands fit
  Outbox outbox(o, counters);
  CommandSample c;
  c.robot_id.assign("r1");
  int accepted = 0;
  {
    const fuzzynav::testing::AllocationScope scope;
    for (int i = 0; i < 100; ++i) {
      accepted += outbox.publish(c) ? 1 : 0;
    }
    EXPECT_FALSE(outbox.publish(SonarSample{}));  // the service does not publish sonar
    EXPECT_EQ(scope.allocations(), 0U);
  }
  EXPECT_EQ(accepted, 18);
  const EventCounters n = counters.snapshot();
  EXPECT_EQ(n.outbox_dropped[index(Topic::kCommand)], 82U);
  EXPECT_EQ(n.outbox_dropped[index(Topic::kSonar)], 1U);
  ThreadRecorder writer;
  EXPECT_TRUE(outbox.drain(writer));
  EXPECT_TRUE(outbox.empty());
  EXPECT_EQ(counters.snapshot().published[index(Topic::kCommand)], 18U);
}

// planner_debug has a small queue of its own (17 kB samples; the daemon bounds how many it
// publishes per cycle): a burst beyond it is dropped and counted, never blocks, and the commands
// keep their room. Only the service publishes debug samples; a viewer publishes nothing.
TEST(Outbox, DebugSamplesHaveASmallQueueOfTheirOwn) {
  realtime::Counters<EventCounters> counters;
  OutboxOptions o;
  o.role = Role::kService;
  o.max_robots = 64;
  Outbox outbox(o, counters);
  const auto debug = std::make_unique<DebugSample>();
  debug->robot_id.assign("r1");
  CommandSample c;
  c.robot_id.assign("r1");
  int accepted = 0;
  {
    const fuzzynav::testing::AllocationScope scope;
    for (int i = 0; i < 20; ++i) {
      accepted += outbox.publish(*debug) ? 1 : 0;
    }
    EXPECT_TRUE(outbox.publish(c));
    EXPECT_EQ(scope.allocations(), 0U);
  }
  EXPECT_EQ(accepted, 16);
  EXPECT_EQ(counters.snapshot().outbox_dropped[index(Topic::kDebug)], 4U);
  ThreadRecorder writer;
  EXPECT_TRUE(outbox.drain(writer));
  EXPECT_TRUE(outbox.empty());
  EXPECT_EQ(writer.debug_written.load(), 16);
  EXPECT_EQ(counters.snapshot().published[index(Topic::kDebug)], 16U);

  realtime::Counters<EventCounters> viewer_counters;
  o.role = Role::kViewer;
  Outbox viewer(o, viewer_counters);
  EXPECT_FALSE(viewer.publish(*debug));
  EXPECT_FALSE(viewer.publish(c));
  EXPECT_FALSE(viewer.publish(GoalSample{}));
  const EventCounters v = viewer_counters.snapshot();
  EXPECT_EQ(v.outbox_dropped[index(Topic::kDebug)], 1U);
  EXPECT_EQ(v.outbox_dropped[index(Topic::kCommand)], 1U);
  EXPECT_EQ(v.outbox_dropped[index(Topic::kGoal)], 1U);
}

}  // namespace
}  // namespace fuzzynav::server::transport
