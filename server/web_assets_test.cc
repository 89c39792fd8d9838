// SPDX-License-Identifier: Apache-2.0
// The playground's files as evasion-server embeds them: the same bytes as web/, the right
// content types, the security headers, and no path outside the explicit list.
#include "server/web_assets.h"

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::NotNull;

std::string ReadSource(const std::string& name) {
  std::ifstream in(std::string(EVASION_WEB_DIR) + "/" + name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string_view Header(const WebAsset& a, std::string_view name) {
  for (const auto& [k, v] : a.headers) {
    if (k == name) return v;
  }
  return {};
}

// The asset at `path` among those the server routes, or nullptr (exact match).
const WebAsset* FindWebAsset(std::string_view path) {
  for (const WebAsset& a : AllWebAssets()) {
    if (a.path == path) return &a;
  }
  return nullptr;
}

TEST(WebAssets, RootServesIndexHtmlByteForByte) {
  const WebAsset* root = FindWebAsset("/");
  ASSERT_THAT(root, NotNull());
  EXPECT_EQ(root->content_type, "text/html; charset=utf-8");
  EXPECT_EQ(root->body, ReadSource("index.html"));
  const WebAsset* index = FindWebAsset("/index.html");
  ASSERT_THAT(index, NotNull());
  EXPECT_EQ(index->body, root->body);
}

TEST(WebAssets, EveryListedFileIsServedWithItsContentType) {
  const std::pair<std::string, std::string> files[] = {
      {"playground.js", "text/javascript; charset=utf-8"},
      {"playground.css", "text/css; charset=utf-8"},
      {"favicon.svg", "image/svg+xml"},
  };
  for (const auto& [name, type] : files) {
    const WebAsset* a = FindWebAsset("/" + name);
    ASSERT_THAT(a, NotNull()) << name;
    EXPECT_EQ(a->content_type, type) << name;
    EXPECT_EQ(a->body, ReadSource(name)) << name;
    EXPECT_GT(a->body.size(), 100u) << name;
  }
  EXPECT_EQ(AllWebAssets().size(), 5u);  // "/" and the four files of web/assets.cmake
  EXPECT_EQ(AllWebAssets().front().path, "/");
}

TEST(WebAssets, UnknownOrTraversingPathsAreNotFound) {
  for (std::string_view p : {"", "/nope", "/index.htm", "/INDEX.HTML", "//index.html",
                             "/index.html/", "/../CMakeLists.txt", "/web/index.html", "index.html",
                             "/assets.cmake", "/embed.cmake", "/v1/strategy"}) {
    EXPECT_EQ(FindWebAsset(p), nullptr) << p;
  }
}

TEST(WebAssets, HeadersAllowOnlySameOriginCodeAndForbidSniffing) {
  for (const WebAsset& a : AllWebAssets()) {
    const std::string_view csp = Header(a, "Content-Security-Policy");
    EXPECT_THAT(std::string(csp), HasSubstr("default-src 'none'")) << a.path;
    EXPECT_THAT(std::string(csp), HasSubstr("script-src 'self'")) << a.path;
    EXPECT_THAT(std::string(csp), HasSubstr("style-src 'self'")) << a.path;
    EXPECT_THAT(std::string(csp), HasSubstr("connect-src 'self'")) << a.path;
    EXPECT_THAT(std::string(csp), Not(HasSubstr("unsafe"))) << a.path;
    EXPECT_THAT(std::string(csp), Not(HasSubstr("http"))) << a.path;
    EXPECT_EQ(Header(a, "X-Content-Type-Options"), "nosniff") << a.path;
  }
}

// The page must load nothing the server does not embed, and nothing from elsewhere: every
// src/href of index.html is an embedded asset, and no file has an inline script or style.
TEST(WebAssets, IndexReferencesOnlyEmbeddedFilesAndNoInlineCode) {
  const std::string html(FindWebAsset("/")->body);
  const std::regex ref(R"re((src|href)="([^"]*)")re");
  std::set<std::string> refs;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator();
       ++it) {
    refs.insert((*it)[2].str());
  }
  EXPECT_EQ(refs, (std::set<std::string>{"favicon.svg", "playground.css", "playground.js"}));
  for (const std::string& r : refs) EXPECT_THAT(FindWebAsset("/" + r), NotNull()) << r;
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<script(?![^>]*\bsrc=))")))
      << "inline <script> would be blocked by the CSP";
  EXPECT_THAT(html, Not(HasSubstr("<style")));
  EXPECT_THAT(html, Not(HasSubstr(" style=")));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(\son[a-z]+\s*=)")))
      << "inline event handlers (onclick=...) would be blocked by the CSP";
}

}  // namespace
}  // namespace evasion::server
