#include "tests/bench/latency/cyclictest.hpp"

#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace fuzzynav::bench {

std::string find_cyclictest() {
  for (const char* p :
       {"/usr/bin/cyclictest", "/usr/sbin/cyclictest", "/usr/local/bin/cyclictest"}) {
    if (std::filesystem::exists(p)) {
      return p;
    }
  }
  return {};
}

CyclictestResult parse_cyclictest(const std::string& text) {
  CyclictestResult r;
  std::istringstream in(text);
  std::string line;
  bool have_max = false;
  while (std::getline(in, line)) {
    if (line.empty()) {
      continue;
    }
    if (line[0] >= '0' && line[0] <= '9') {
      std::istringstream row(line);
      std::int64_t bucket_us = 0;
      std::uint64_t count = 0;
      if (row >> bucket_us >> count) {
        r.latency.add(bucket_us * 1000, count);
      }
    } else if (line.rfind("# Max Latencies:", 0) == 0) {
      std::istringstream(line.substr(16)) >> r.max_us;
      have_max = true;
    } else if (line.rfind("# Histogram Overflows:", 0) == 0) {
      std::istringstream(line.substr(22)) >> r.overflows;
    }
  }
  if (r.latency.empty() && r.overflows == 0) {
    r.error = "no histogram in cyclictest output";
  } else if (!have_max) {
    r.error = "no '# Max Latencies' line in cyclictest output";
  }
  // Samples beyond the histogram: at the exact maximum (percentiles there are then upper bounds).
  r.latency.add(r.max_us * 1000, r.overflows);
  return r;
}

Cyclictest::Cyclictest(int priority, std::int64_t period_us, int seconds, std::int64_t hist_max_us,
                       const std::string& log_prefix) {
  const std::string exe = find_cyclictest();
  if (exe.empty()) {
    throw std::runtime_error("cyclictest not found (apt-get install rt-tests)");
  }
  process_ = std::make_unique<testing::ChildProcess>(
      std::vector<std::string>{exe, "-m", "-p", std::to_string(priority), "-i",
                               std::to_string(period_us), "-D", std::to_string(seconds), "-q", "-h",
                               std::to_string(hist_max_us), "-t1"},
      testing::logs_at(log_prefix));
}

CyclictestResult Cyclictest::finish(double timeout_s) {
  const auto code =
      process_->wait_exit(std::chrono::milliseconds(static_cast<std::int64_t>(timeout_s * 1e3)));
  if (!code) {
    process_->kill_group();
  }
  CyclictestResult r = parse_cyclictest(process_->out());
  if (!code) {
    r.error = "cyclictest did not finish in time";
  } else if (*code != 0) {
    r.error =
        "cyclictest exited with " + std::to_string(*code) + ": " + process_->err().substr(0, 300);
  }
  return r;
}

}  // namespace fuzzynav::bench
