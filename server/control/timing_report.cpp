#include "server/control/timing_report.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace fuzzynav::server::control {

namespace {

void append_number(std::string& out, const char* key, long long value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "\"%s\":%lld", key, value);
  out += buf;
}

}  // namespace

std::string histogram_json(const TimingHistogram& h) {
  std::string out = "{";
  append_number(out, "count", static_cast<long long>(h.count()));
  out += ',';
  append_number(out, "max_ns", h.max_ns());
  out += ',';
  append_number(out, "p50_ns", h.percentile_ns(0.5));
  out += ',';
  append_number(out, "p99_ns", h.percentile_ns(0.99));
  out += ',';
  append_number(out, "p999_ns", h.percentile_ns(0.999));
  out += ",\"buckets\":[";
  bool first = true;
  for (std::size_t b = 0; b < TimingHistogram::kBucketCount; ++b) {
    if (h.bucket(b) == 0) {
      continue;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s[%lld,%llu]", first ? "" : ",",
                  static_cast<long long>(TimingHistogram::upper_edge(b)),
                  static_cast<unsigned long long>(h.bucket(b)));
    out += buf;
    first = false;
  }
  out += "]}";
  return out;
}

std::string timing_report_json(const ControlLoop& loop) {
  const LoopStats s = loop.stats();
  std::string out = "{";
  append_number(out, "cycles", static_cast<long long>(s.cycles));
  out += ',';
  append_number(out, "event_cycles", static_cast<long long>(s.event_cycles));
  out += ',';
  append_number(out, "overruns", static_cast<long long>(s.overruns));
  out += ',';
  append_number(out, "skipped_slots", static_cast<long long>(s.skipped_slots));
  out += ",\"lateness\":" + histogram_json(loop.lateness_histogram());
  out += ",\"compute\":" + histogram_json(loop.compute_histogram());
  out += ",\"slack\":" + histogram_json(loop.slack_histogram());
  out += ",\"reaction\":" + histogram_json(loop.reaction_histogram());
  if (loop.marks_taken() > 0) {
    const TimingWindow& w = loop.window();
    out += ",\"window\":{";
    append_number(out, "marks", static_cast<long long>(loop.marks_taken()));
    out += std::string(",\"open\":") + (w.open ? "true" : "false") + ',';
    append_number(out, "cycles", static_cast<long long>(w.cycles));
    out += ',';
    append_number(out, "overruns", static_cast<long long>(w.overruns));
    out += ",\"lateness\":" + histogram_json(w.lateness);
    out += ",\"compute\":" + histogram_json(w.compute);
    out += ",\"reaction\":" + histogram_json(w.reaction) + "}";
  }
  out += "}\n";
  return out;
}

void write_timing_report(const std::string& path, const ControlLoop& loop) {
  const std::string text = timing_report_json(loop);
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) {
    throw std::runtime_error(path + ": cannot write the timing report: " + std::strerror(errno));
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    (void)std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write the timing report: " + why);
  }
}

}  // namespace fuzzynav::server::control
