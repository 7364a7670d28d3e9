#pragma once
// A private folder under the system's temporary directory (mkdtemp), removed with everything
// in it when the object goes (fuzzynav-replay's recorded rule texts, tests' recordings).
#include <stdlib.h>  // mkdtemp (POSIX)

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace fuzzynav::util {

class TempFolder {
 public:
  // Throws std::runtime_error when the folder cannot be made.
  explicit TempFolder(const std::string& prefix = "fuzzynav") {
    const std::filesystem::path base = std::filesystem::temp_directory_path();
    std::string pattern = (base / (prefix + "-XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary folder in " + base.string());
    }
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace fuzzynav::util
