#pragma once
// The one error type of loading a rule base: what() is "FILE:LINE: message" when the line is
// known, "FILE: message" when only the file is, and "message" for an in-memory engine.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace fuzzynav::core::fuzzy {

class LoadError : public std::runtime_error {
 public:
  // `token` names what the message is about (a term, a norm, a rule text), so a caller that
  // has the file can find the line it is on.
  // `context` is a second word expected on the same line (e.g. the term's class).
  LoadError(std::string file, std::size_t line, std::string message, std::string token = {},
            std::string context = {});

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }  // 1-based; 0 when unknown
  const std::string& message() const noexcept { return message_; }
  const std::string& token() const noexcept { return token_; }
  const std::string& context() const noexcept { return context_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string message_;
  std::string token_;
  std::string context_;
};

}  // namespace fuzzynav::core::fuzzy
