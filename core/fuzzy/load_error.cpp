// LoadError's what(): "FILE:LINE: message", "FILE: message" or "message".
#include "core/fuzzy/load_error.hpp"

#include <string>
#include <utility>

namespace fuzzynav::core::fuzzy {

namespace {
std::string compose_what(const std::string& file, std::size_t line, const std::string& message) {
  if (file.empty()) return message;
  if (line == 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ": " + message;
}
}  // namespace

LoadError::LoadError(std::string file, std::size_t line, std::string message, std::string token,
                     std::string context)
    : std::runtime_error(compose_what(file, line, message)),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)),
      token_(std::move(token)),
      context_(std::move(context)) {}

}  // namespace fuzzynav::core::fuzzy
