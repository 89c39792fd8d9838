// SPDX-License-Identifier: Apache-2.0
// The web playground's static files (web/), compiled into the binary: the HTTP front
// registers one GET route per asset of AllWebAssets() at start. Immutable data
// built at compile time; thread-safe. No mathematics: the page calls the /v1 JSON API.
#ifndef EVASION_SERVER_WEB_ASSETS_H_
#define EVASION_SERVER_WEB_ASSETS_H_

#include <cstddef>
#include <span>
#include <string_view>
#include <utility>

namespace evasion::server {

using WebHeader = std::pair<std::string_view, std::string_view>;

struct WebAsset {
  std::string_view path;          // request path, "/" for index.html
  std::string_view content_type;  // "text/html; charset=utf-8", ...
  std::string_view body;          // the file's bytes
  // Headers to send with it: a Content-Security-Policy allowing only same-origin
  // scripts, styles, images and connections (no inline script or style), nosniff,
  // no framing, and Cache-Control: no-cache (a new binary serves a new page).
  std::span<const WebHeader> headers;
};

// Every served asset, "/" first ("/", "/index.html", "/playground.js", ...); the HTTP
// front routes each path exactly (no directories, no "..").
std::span<const WebAsset> AllWebAssets();

namespace web_internal {
// Written by web/embed.cmake into the generated web_assets_data.cc.
struct EmbeddedFile {
  const char* name;  // file name under web/
  const unsigned char* data;
  std::size_t size;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;
}  // namespace web_internal

}  // namespace evasion::server

#endif  // EVASION_SERVER_WEB_ASSETS_H_
