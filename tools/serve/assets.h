// The page's files, embedded in the binary at build time (tools/serve/embed_assets.cmake turns
// tools/serve/page/ into assets.cc): the server serves these and nothing from the file system.
#pragma once

#include <string_view>

namespace voxstore::tools::serve {

struct Asset {
  std::string_view name;  // "index.html"
  std::string_view content_type;
  std::string_view bytes;
};

// The file `name` of the page, or null.
const Asset* FindAsset(std::string_view name);

}  // namespace voxstore::tools::serve
