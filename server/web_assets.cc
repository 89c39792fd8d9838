// SPDX-License-Identifier: Apache-2.0
#include "server/web_assets.h"

#include <string>
#include <vector>

namespace evasion::server {
namespace {

constexpr WebHeader kHeaders[] = {
    {"Content-Security-Policy",
     "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; "
     "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"},
    {"X-Content-Type-Options", "nosniff"},
    {"X-Frame-Options", "DENY"},
    {"Referrer-Policy", "no-referrer"},
    {"Cache-Control", "no-cache"},
};

std::string_view ContentType(std::string_view name) {
  auto ends = [&](std::string_view ext) {
    return name.size() >= ext.size() && name.substr(name.size() - ext.size()) == ext;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  if (ends(".json")) return "application/json";
  return "application/octet-stream";
}

struct Table {
  std::vector<std::string> paths;  // owns the "/name" strings the assets point into
  std::vector<WebAsset> assets;
};

const Table& Assets() {
  static const Table* table = [] {
    auto* t = new Table;
    std::vector<const web_internal::EmbeddedFile*> files;
    for (std::size_t i = 0; i < web_internal::kEmbeddedFileCount; ++i) {
      const web_internal::EmbeddedFile& f = web_internal::kEmbeddedFiles[i];
      if (std::string_view(f.name) == "index.html") {
        t->paths.push_back("/");
        files.push_back(&f);
      }
    }
    for (std::size_t i = 0; i < web_internal::kEmbeddedFileCount; ++i) {
      const web_internal::EmbeddedFile& f = web_internal::kEmbeddedFiles[i];
      t->paths.push_back(std::string("/") + f.name);
      files.push_back(&f);
    }
    // The paths are complete, so the views below into them stay valid.
    for (std::size_t i = 0; i < files.size(); ++i) {
      t->assets.push_back(
          {t->paths[i], ContentType(files[i]->name),
           std::string_view(reinterpret_cast<const char*>(files[i]->data), files[i]->size),
           kHeaders});
    }
    return t;
  }();
  return *table;
}

}  // namespace

std::span<const WebAsset> AllWebAssets() { return Assets().assets; }

}  // namespace evasion::server
