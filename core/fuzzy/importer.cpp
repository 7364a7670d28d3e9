#include "core/fuzzy/importer.hpp"

#include <fl/Headers.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/fuzzy/compiled_engine.hpp"

namespace fuzzynav::core::fuzzy {

namespace {

bool is_word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.';
}

bool contains_word(std::string_view line, std::string_view word) {
  if (word.empty()) return false;
  for (std::size_t at = line.find(word); at != std::string_view::npos;
       at = line.find(word, at + 1)) {
    const bool left_ok = at == 0 || !is_word_char(line[at - 1]) || !is_word_char(word.front());
    const std::size_t end = at + word.size();
    const bool right_ok =
        end == line.size() || !is_word_char(line[end]) || !is_word_char(word.back());
    if (left_ok && right_ok) return true;
  }
  return false;
}

// fuzzylite's what() carries a "{at file::function() [line:N]}" trace of its own sources.
std::string clean_message(std::string what) {
  const std::size_t trace = what.find("\n{at");
  if (trace != std::string::npos) what.resize(trace);
  std::replace(what.begin(), what.end(), '\n', ' ');
  while (!what.empty() && std::isspace(static_cast<unsigned char>(what.back()))) what.pop_back();
  return what;
}

// The first <token> of a fuzzylite message; FLL key-value errors quote "<key:value>", of which
// the key is the searchable part.
std::string token_of(const std::string& message) {
  const std::size_t open = message.find('<');
  const std::size_t close = message.find('>', open == std::string::npos ? 0 : open);
  if (open == std::string::npos || close == std::string::npos) {
    const std::size_t colon = message.find(": ");  // "expected a colon here: LINE"
    return colon == std::string::npos ? std::string{} : message.substr(colon + 2);
  }
  return message.substr(open + 1, close - open - 1);
}

std::string extension_of(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

std::size_t find_line(std::string_view text, std::string_view token, std::string_view context) {
  if (token.empty()) return 0;
  std::vector<std::string_view> lines;
  for (std::size_t begin = 0; begin <= text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  if (!context.empty()) {
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (contains_word(lines[i], token) && contains_word(lines[i], context)) return i + 1;
    }
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (contains_word(lines[i], token)) return i + 1;
  }
  // Multi-word tokens (rule texts) may be spaced differently in the file.
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find(token) != std::string_view::npos) return i + 1;
  }
  return 0;
}

ImportedEngine import_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw LoadError(path, 0, "cannot open file");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  ImportedEngine result;
  result.text = buffer.str();

  const std::string ext = extension_of(path);
  std::unique_ptr<fl::Importer> importer;
  if (ext == "fll") {
    importer = std::make_unique<fl::FllImporter>();
  } else if (ext == "fis") {
    importer = std::make_unique<fl::FisImporter>();
  } else if (ext == "fcl") {
    importer = std::make_unique<fl::FclImporter>();
  } else {
    throw LoadError(path, 0,
                    "unknown rule base format <." + ext + "> (expected .fll, .fis or .fcl)");
  }
  // The importers print rules they cannot parse to stdout; we report them as errors instead.
  fl::fuzzylite::setLogging(false);
  try {
    result.engine.reset(importer->fromString(result.text));
  } catch (const std::exception& ex) {
    const std::string message = clean_message(ex.what());
    std::string token = token_of(message);
    if (const std::size_t colon = token.find(':'); colon != std::string::npos) token.resize(colon);
    throw LoadError(path, find_line(result.text, token), message, token);
  }
  return result;
}

CompiledEngine CompiledEngine::load_file(const std::string& path, CompileOptions options) {
  ImportedEngine imported = import_file(path);
  try {
    return compile(*imported.engine, options);
  } catch (const LoadError& e) {
    throw LoadError(path, find_line(imported.text, e.token(), e.context()), e.message(), e.token(),
                    e.context());
  }
}

}  // namespace fuzzynav::core::fuzzy
