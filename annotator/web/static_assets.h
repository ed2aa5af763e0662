#pragma once
// The browser UI's page (annotator/web/static/: index.html, app.js, style.css), embedded into the
// binary at build time (annotator/web/embed_static.cmake), so `handforge annotate serve` works from
// any folder and offline: no file is read from disk and nothing comes from a CDN.
#include <map>
#include <string>
#include <string_view>

namespace handforge::annotator::web {

struct StaticAsset {
  std::string_view bytes;
  std::string content_type;  // e.g. "text/javascript; charset=utf-8"
};

// URL path ("/", "/app.js", ...) -> asset.
const std::map<std::string, StaticAsset>& static_assets();

}  // namespace handforge::annotator::web
