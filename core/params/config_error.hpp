#pragma once
// The one error type of configuration loading: what() reads "FILE:LINE: key: what", the form
// editors and CI logs jump to. Thrown at load time only, never on the real-time path.
#include <stdexcept>
#include <string>

namespace fuzzynav::core::params {

class ConfigError : public std::runtime_error {
 public:
  // line is 1-based; 0 when unknown (then "FILE: key: what"). key may be empty.
  ConfigError(std::string file, int line, std::string key, std::string reason);

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  const std::string& key() const noexcept { return key_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string reason_;
};

}  // namespace fuzzynav::core::params
