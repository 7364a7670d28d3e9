#pragma once
// Shared by the fuzz targets: a failed property is a finding (abort, so libFuzzer saves the
// input), scratch files live in one private temporary folder per process.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>

namespace fuzzynav::fuzz {

[[noreturn]] inline void fail(const char* file, int line, const std::string& what) {
  std::fprintf(stderr, "%s:%d: fuzz property violated: %s\n", file, line, what.c_str());
  std::abort();
}

// NOLINTNEXTLINE(cppcoreguidelines-macro-usage): the finding must name the harness line.
#define FUZZ_CHECK(cond, what)                                       \
  do {                                                               \
    if (!(cond)) ::fuzzynav::fuzz::fail(__FILE__, __LINE__, (what)); \
  } while (false)

// A private folder under $TMPDIR (or /tmp), created on first use and kept for the process.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base != nullptr ? base : "/tmp") + "/fuzzynav-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) fail(__FILE__, __LINE__, "mkdtemp failed");
    return std::filesystem::path(pattern);
  }();
  // Registered after `dir` is constructed, so it runs before `dir` is destroyed.
  static const bool cleanup = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return true;
  }();
  (void)cleanup;
  return dir;
}

inline std::string write_scratch(std::string_view name, std::string_view text) {
  const std::filesystem::path path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) fail(__FILE__, __LINE__, "cannot write " + path.string());
  return path.string();
}

// Errors are "FILE:LINE: what" or "FILE: what": they must name the file they are about.
inline bool names_file(std::string_view what, std::string_view file) {
  return what.size() > file.size() && what.substr(0, file.size()) == file &&
         what[file.size()] == ':';
}

// The values that break arithmetic: NaN, infinities, signed zeros, extremes, a denormal.
inline constexpr double kSpecialValues[] = {std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::infinity(),
                                            -std::numeric_limits<double>::infinity(),
                                            0.0,
                                            -0.0,
                                            std::numeric_limits<double>::denorm_min(),
                                            std::numeric_limits<double>::max(),
                                            -std::numeric_limits<double>::max(),
                                            1e-300,
                                            -1.0};

inline std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace fuzzynav::fuzz
