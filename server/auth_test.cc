// SPDX-License-Identifier: Apache-2.0
// TokenSet (server/auth.h): the token file format, the Bearer check, reloads that keep
// the old set on error, and messages that never hold a token.
#include "server/auth.h"

#include <cstdio>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string WriteFile(const std::string& name, const std::string& contents) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

TEST(TokenFile, SkipsBlankLinesAndCommentsAndTrims) {
  auto tokens = ParseTokenFile("# ops\n\n  alpha \r\nbeta\n\t# old\n", "f");
  ASSERT_TRUE(tokens.ok()) << tokens.status();
  EXPECT_THAT(*tokens, ::testing::ElementsAre("alpha", "beta"));
}

TEST(TokenFile, RefusesSpacesInsideATokenAndAnEmptyFileNamingTheLineNotTheToken) {
  auto bad = ParseTokenFile("good\nsecret part\n", "/etc/t");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("/etc/t: line 2"));
  EXPECT_THAT(std::string(bad.status().message()), Not(HasSubstr("secret")));
  auto empty = ParseTokenFile("# none\n\n", "/etc/t");
  EXPECT_THAT(std::string(empty.status().message()), HasSubstr("holds no token"));
  auto long_one = ParseTokenFile(std::string(5000, 'a'), "/etc/t");
  EXPECT_THAT(std::string(long_one.status().message()), HasSubstr("longer than 4096"));
}

TEST(TokenSet, AcceptsEveryTokenOfTheFileAndNothingElse) {
  TokenSet set;
  EXPECT_FALSE(set.enabled());
  EXPECT_TRUE(set.Check("").ok());  // off until loaded
  auto n = set.Load(WriteFile("tokens1", "alpha\nbeta-2\n"));
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 2u);
  EXPECT_TRUE(set.enabled());
  EXPECT_TRUE(set.Check("Bearer alpha").ok());
  EXPECT_TRUE(set.Check("bearer beta-2").ok());  // the scheme is case-insensitive
  for (const char* wrong : {"Bearer alph", "Bearer alphaa", "Bearer ", "Bearer", "alpha",
                            "Basic alpha", "Bearer beta-2 ", "Bearer  alpha"}) {
    const absl::Status s = set.Check(wrong);
    EXPECT_EQ(s.code(), absl::StatusCode::kUnauthenticated) << wrong;
    EXPECT_THAT(std::string(s.message()), Not(HasSubstr("alpha"))) << wrong;
  }
  EXPECT_THAT(std::string(set.Check("").message()), HasSubstr("missing authorization"));
}

TEST(TokenSet, AReloadReplacesTheSetAndAFailedOneKeepsIt) {
  TokenSet set;
  const std::string path = WriteFile("tokens2", "old\n");
  ASSERT_TRUE(set.Load(path).ok());
  WriteFile("tokens2", "new\n");
  ASSERT_TRUE(set.Load(path).ok());
  EXPECT_TRUE(set.Check("Bearer new").ok());
  EXPECT_FALSE(set.Check("Bearer old").ok());
  WriteFile("tokens2", "\n");
  EXPECT_FALSE(set.Load(path).ok());
  EXPECT_TRUE(set.Check("Bearer new").ok());
  EXPECT_EQ(set.Load(path + ".missing").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(set.Check("Bearer new").ok());
}

}  // namespace
}  // namespace evasion::server
