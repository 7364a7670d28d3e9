#include "server/record/recorder.hpp"

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <optional>
#include <system_error>
#include <utility>

#include "server/record/planner_cycle.hpp"

namespace fuzzynav::record {
namespace fs = std::filesystem;

namespace {

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// PREFIX-YYYYmmddTHHMMSS.mmmZ-NNNN.mcap
std::string file_name(const std::string& prefix, std::uint32_t index) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  ::gmtime_r(&t, &utc);
  std::array<char, 64> stamp{};
  std::strftime(stamp.data(), stamp.size(), "%Y%m%dT%H%M%S", &utc);
  std::array<char, 32> tail{};
  std::snprintf(tail.data(), tail.size(), ".%03dZ-%04u.mcap", static_cast<int>(ms), index);
  return prefix + "-" + stamp.data() + tail.data();
}

bool is_recording(const fs::path& p, const std::string& prefix) {
  const std::string name = p.filename().string();
  return name.size() > prefix.size() + 6 && name.compare(0, prefix.size() + 1, prefix + "-") == 0 &&
         p.extension() == ".mcap";
}

}  // namespace

struct Recorder::File {
  PlannerCycleWriter writer;
  std::uint32_t generation = 0;
  std::int64_t opened_ns = 0;
  std::int64_t flushed_ns = 0;
};

Recorder::Recorder(RecorderOptions options, ConfigMetadata initial_config)
    : options_(std::move(options)), ring_(options_.queue_bytes) {
  std::error_code ec;
  fs::create_directories(options_.directory, ec);
  if (ec || !fs::is_directory(options_.directory)) {
    throw std::runtime_error(options_.directory + ": cannot create the recording folder" +
                             (ec ? ": " + ec.message() : std::string()));
  }
  const fs::path probe = fs::path(options_.directory) / ".fuzzynav-write-test";
  if (std::FILE* f = std::fopen(probe.c_str(), "wb"); f != nullptr) {
    std::fclose(f);
    fs::remove(probe, ec);
  } else {
    throw std::runtime_error(options_.directory + ": the recording folder is not writable");
  }
  configs_.emplace(0, std::move(initial_config));
  writer_ = std::thread([this] { run(); });
}

Recorder::~Recorder() {
  stop();
}

bool Recorder::records(std::string_view id) const noexcept {
  if (options_.robots.empty()) {
    return true;
  }
  return std::any_of(options_.robots.begin(), options_.robots.end(),
                     [id](const std::string& r) { return r == id; });
}

void Recorder::set_config(std::uint32_t generation, ConfigMetadata config) {
  const std::lock_guard<std::mutex> lock(mutex_);
  configs_[generation] = std::move(config);
}

void Recorder::stop() {
  if (!stop_.exchange(true)) {
    wake_.notify_all();
  }
  if (writer_.joinable()) {
    writer_.join();
  }
}

RecorderStats Recorder::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void Recorder::run() noexcept {
  // Recording is not real-time: the writer never competes with the control thread or the DDS
  // threads, whatever scheduling the process started with (SCHED_FIFO is inherited).
  (void)pthread_setname_np(pthread_self(), "fuzzynav-rec");
  const sched_param normal{};
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  // The control thread never signals (that would be a system call on its path): the writer
  // polls the ring every kPoll, which bounds the queue's fill at rate x kPoll.
  constexpr auto kPoll = std::chrono::milliseconds(5);
  while (true) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    std::size_t taken = 0;
    for (std::span<const std::uint8_t> f = ring_.peek(); !f.empty() && taken < 4096;
         f = ring_.peek()) {
      try {
        write_frame(f);
      } catch (const std::exception& e) {  // bad_alloc, or a frame that is not one
        fail(std::string("recording: ") + e.what());
      }
      ring_.release();
      ++taken;
    }
    const std::int64_t now = steady_ns();
    if (file_ && now - file_->flushed_ns >= options_.flush_period_ns) {
      try {
        file_->writer.flush();
        file_->flushed_ns = now;
        const std::lock_guard<std::mutex> lock(mutex_);
        stats_.bytes_written = bytes_closed_ + file_->writer.statistics().bytes_on_disk;
      } catch (const std::exception& e) {
        fail(e.what());
        close_file();
      }
    }
    if (file_ && now - file_->opened_ns >= options_.max_file_age_ns) {
      close_file();  // the next frame opens the next file
    }
    if (taken > 0 && !stopping) {
      continue;
    }
    if (stopping && ring_.peek().empty()) {
      break;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, kPoll, [this] { return stop_.load(std::memory_order_acquire); });
  }
  close_file();
}

void Recorder::write_frame(std::span<const std::uint8_t> frame) {
  std::uint32_t generation = 0;
  PlannerCycle c = PlannerCycle::from_frame(frame, 0, &generation);
  const std::int64_t now = steady_ns();
  if (file_ && (file_->generation != generation ||
                file_->writer.statistics().bytes_on_disk >= options_.max_file_bytes)) {
    close_file();
  }
  if (!file_ && now >= retry_after_ns_) {
    open_file(generation, now);
  }
  if (!file_) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.cycles_lost;
    return;
  }
  try {
    file_->writer.write(c);
  } catch (const std::exception& e) {
    fail(e.what());
    close_file();
    retry_after_ns_ = now + 1'000'000'000;  // a full disk: not a file per frame
    const std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.cycles_lost;
    return;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.cycles_written;
}

void Recorder::open_file(std::uint32_t generation, std::int64_t now_ns) {
  ConfigMetadata config;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = configs_.find(generation);
    if (it != configs_.end()) {
      config = it->second;
    }
  }
  enforce_cap();
  const std::string path =
      (fs::path(options_.directory) / file_name(options_.file_prefix, file_index_)).string();
  McapOptions mo;
  mo.compression = options_.compression;
  mo.chunk_size = options_.chunk_bytes;
  const std::map<std::string, McapWriter::Metadata> extra{
      {std::string(kRecordingMetadataName),
       {{"file_index", std::to_string(file_index_)},
        {"previous_file", previous_file_},
        {"config_generation", std::to_string(generation)},
        {"config_known", config.empty() ? "false" : "true"}}}};
  try {
    file_ = std::make_unique<File>(
        File{PlannerCycleWriter(path, config, mo, extra), generation, now_ns, now_ns});
  } catch (const std::exception& e) {
    fail(e.what());
    retry_after_ns_ = now_ns + 1'000'000'000;
    return;
  }
  ++file_index_;
  previous_file_ = fs::path(path).filename().string();
  spdlog::info("recording to {}", path);
  const std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.files_opened;
  stats_.current_file = path;
  // Configurations older than this one are not needed again.
  configs_.erase(configs_.begin(), configs_.lower_bound(generation));
}

void Recorder::close_file() noexcept {
  if (!file_) {
    return;
  }
  std::uint64_t bytes = 0;
  try {
    file_->writer.close();
  } catch (const std::exception& e) {
    fail(e.what());
  }
  try {
    bytes = file_->writer.statistics().bytes_on_disk;
  } catch (...) {  // NOLINT(bugprone-empty-catch): statistics of a failed writer stay 0
  }
  file_.reset();  // a failed writer's destructor closes without throwing
  bytes_closed_ += bytes;
  const std::lock_guard<std::mutex> lock(mutex_);
  stats_.bytes_written = bytes_closed_;
  stats_.current_file.clear();
}

void Recorder::enforce_cap() {
  std::vector<std::pair<std::string, std::uint64_t>> files;
  std::uint64_t total = 0;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(options_.directory, ec)) {
    if (e.is_regular_file(ec) && is_recording(e.path(), options_.file_prefix)) {
      const std::uint64_t size = e.file_size(ec);
      files.emplace_back(e.path().string(), ec ? 0 : size);
      total += ec ? 0 : size;
    }
  }
  std::sort(files.begin(), files.end());  // the name order is the time order
  // Room for the new file at its largest (a chunk over max_file_bytes at most).
  const std::uint64_t room = options_.max_file_bytes + options_.chunk_bytes;
  std::uint64_t deleted = 0;
  for (const auto& [path, size] : files) {
    if (total + room <= options_.max_total_bytes) {
      break;
    }
    if (fs::remove(path, ec)) {
      spdlog::info("recording: deleted {} ({} bytes): record.max_total_mb", path, size);
      total -= size;
      ++deleted;
    } else {
      fail(path + ": cannot delete: " + ec.message());
      break;
    }
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  stats_.files_deleted += deleted;
}

void Recorder::fail(const std::string& what) {
  spdlog::error("recording: {}", what);
  const std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.write_errors;
  stats_.last_error = what;
}

}  // namespace fuzzynav::record
