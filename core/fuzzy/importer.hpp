#pragma once
// Rule-base files through fuzzylite's own importers (FllImporter, FisImporter, FclImporter,
// chosen by extension). fuzzylite's exceptions become LoadError "FILE:LINE: message", the line
// found by searching the file for the token the message names.
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace fl {
class Engine;
}

namespace fuzzynav::core::fuzzy {

struct ImportedEngine {
  std::unique_ptr<fl::Engine> engine;
  std::string text;  // the file as read, for locating later errors
};

// Throws LoadError.
ImportedEngine import_file(const std::string& path);

// 1-based line of the first whole-word occurrence of `token` (on the same line as `context`
// when that is given and found); 0 when not found.
std::size_t find_line(std::string_view text, std::string_view token, std::string_view context = {});

}  // namespace fuzzynav::core::fuzzy
