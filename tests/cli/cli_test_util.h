// SPDX-License-Identifier: Apache-2.0
// Test-only helpers of the CLI end-to-end tests: a temporary directory, running the real
// `evasion` binary (EVASION_CLI_BIN, defined by the test target) through the shell, and
// the one-line error check of docs/cli.md. Header-only; not thread-safe (popen per call).
#ifndef EVASION_TESTS_CLI_CLI_TEST_UTIL_H_
#define EVASION_TESTS_CLI_CLI_TEST_UTIL_H_

#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::cli_test {

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh directory under /tmp, removed with everything in it at the end of the scope.
class TempDir {
 public:
  explicit TempDir(std::string prefix = "evasion_cli_test") {
    std::string tmpl = "/tmp/" + prefix + "_XXXXXX";
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }
  std::string Write(const std::string& name, const std::string& contents) const {
    std::ofstream(path_ / name, std::ios::binary) << contents;
    return Path(name);
  }

 private:
  std::filesystem::path path_;
};

// Runs `evasion <args>` through the shell (args are trusted test strings).
inline Result RunCli(const TempDir& dir, const std::string& args,
                     const std::string& stdin_file = "") {
  const std::string err = dir.Path("stderr.txt");
  std::string cmd = std::string(EVASION_CLI_BIN) + " " + args + " 2>" + err;
  if (!stdin_file.empty()) cmd += " <" + stdin_file;
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  std::size_t got;
  while ((got = fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, got);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = Slurp(err);
  return r;
}

inline int Lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

// Exit `code`, exactly one line "evasion: ..." containing `substr`, nothing on stdout.
inline void ExpectOneLineError(const Result& r, int code, const std::string& substr) {
  EXPECT_EQ(r.code, code) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, ::testing::StartsWith("evasion: "));
  EXPECT_THAT(r.err, ::testing::HasSubstr(substr));
}

}  // namespace evasion::cli_test

#endif  // EVASION_TESTS_CLI_CLI_TEST_UTIL_H_
