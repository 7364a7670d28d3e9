#pragma once
// XML text escaping for the SVG pictures the tools write (fuzzynav-fis surface, the simulator's
// episode and bench reports, fuzzynav-bench's histograms): names there come from file names and
// rule bases, so a '<' or '&' must not break the document.

#include <string>
#include <string_view>

namespace fuzzynav::core::util {

// Escapes the five XML special characters, so the result is safe both as element text and inside
// a double- or single-quoted attribute.
inline std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace fuzzynav::core::util
