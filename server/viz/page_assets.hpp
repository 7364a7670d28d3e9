#pragma once
// The files of server/viz/page/, embedded at build time (embed_assets.cmake writes the
// definitions into the build tree): the page is served without any file lookup at run time.
#include <cstddef>
#include <string_view>

namespace fuzzynav::server::viz {

struct PageAsset {
  std::string_view path;  // "/index.html", "/app.js", ...
  std::string_view content_type;
  const unsigned char* data;
  std::size_t size;
};

// nullptr when `path` is not one of the page's files.
const PageAsset* find_page_asset(std::string_view path) noexcept;

}  // namespace fuzzynav::server::viz
