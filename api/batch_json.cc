// SPDX-License-Identifier: Apache-2.0
#include "api/batch_json.h"

#include <cstddef>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace evasion::api {
namespace {

// This abseil's string_view is its own type, not std::string_view.
absl::string_view Absl(std::string_view s) { return absl::string_view(s.data(), s.size()); }

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

absl::Status TooMany(int64_t max_items, std::string_view limit_flag) {
  return absl::ResourceExhaustedError(absl::StrCat("a batch carries at most ", max_items,
                                                   " items (", Absl(limit_flag),
                                                   "); split it into several calls"));
}

// Scans the body once, keeping the line count of the position.
class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return text_[pos_]; }
  std::size_t pos() const { return pos_; }
  int64_t line() const { return line_; }
  void Advance() {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  void SkipSpace() {
    while (!AtEnd() && IsSpace(Peek())) Advance();
  }
  absl::Status Error(std::string_view what) const {
    return absl::InvalidArgumentError(
        absl::StrCat("batch body is not a JSON array of requests: ", Absl(what), " at byte ", pos_,
                     " (line ", line_, ")"));
  }
  // Skips one JSON value: a string, an object or array (nested up to 64 deep), or a bare
  // token (number, true, false, null) up to the next delimiter.
  absl::Status SkipValue() {
    if (AtEnd()) return Error("expected a value");
    const char first = Peek();
    if (first == '"') return SkipString();
    if (first == '}' || first == ']')
      return Error(absl::StrCat("unexpected '", absl::string_view(&first, 1), "'"));
    if (first != '{' && first != '[') {
      while (!AtEnd() && !IsSpace(Peek()) &&
             std::string_view(",]}[{\"").find(Peek()) == std::string_view::npos) {
        Advance();
      }
      return absl::OkStatus();
    }
    int depth = 0;
    while (true) {
      if (AtEnd()) return Error("the text ends inside a value");
      const char c = Peek();
      if (c == '"') {
        if (absl::Status s = SkipString(); !s.ok()) return s;
        continue;
      }
      if (c == '{' || c == '[') {
        if (depth == 64) return Error("values nested deeper than 64");
        stack_[depth++] = c == '{' ? '}' : ']';
      } else if (c == '}' || c == ']') {
        if (stack_[depth - 1] != c)
          return Error(absl::StrCat("unexpected '", absl::string_view(&c, 1), "'"));
        --depth;
      }
      Advance();
      if (depth == 0) return absl::OkStatus();
    }
  }

 private:
  absl::Status SkipString() {
    Advance();  // the opening quote
    while (!AtEnd()) {
      const char c = Peek();
      if (c == '\\') {
        Advance();
        if (AtEnd()) break;
      } else if (c == '"') {
        Advance();
        return absl::OkStatus();
      } else if (c == '\n') {
        return Error("a line break inside a string");
      }
      Advance();
    }
    return Error("an unterminated string");
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int64_t line_ = 1;
  char stack_[64] = {};
};

}  // namespace

absl::StatusOr<std::vector<BatchItemText>> SplitJsonArray(std::string_view body, int64_t max_items,
                                                          std::string_view limit_flag) {
  Scanner s(body);
  s.SkipSpace();
  if (s.AtEnd() || s.Peek() != '[') return s.Error("expected '['");
  s.Advance();
  std::vector<BatchItemText> items;
  s.SkipSpace();
  if (!s.AtEnd() && s.Peek() == ']') {
    s.Advance();
  } else {
    while (true) {
      s.SkipSpace();
      if (static_cast<int64_t>(items.size()) >= max_items) return TooMany(max_items, limit_flag);
      const std::size_t start = s.pos();
      const int64_t line = s.line();
      if (s.AtEnd() || s.Peek() == ',' || s.Peek() == ']') return s.Error("expected a value");
      if (absl::Status st = s.SkipValue(); !st.ok()) return st;
      items.push_back({body.substr(start, s.pos() - start), line});
      s.SkipSpace();
      if (s.AtEnd()) return s.Error("the text ends before ']'");
      if (s.Peek() == ']') {
        s.Advance();
        break;
      }
      if (s.Peek() != ',') return s.Error("expected ',' or ']'");
      s.Advance();
    }
  }
  s.SkipSpace();
  if (!s.AtEnd()) return s.Error("text after the array");
  return items;
}

absl::StatusOr<std::vector<BatchItemText>> SplitJsonLines(std::string_view body, int64_t max_items,
                                                          std::string_view limit_flag) {
  std::vector<BatchItemText> items;
  int64_t line = 0;
  while (!body.empty()) {
    ++line;
    const std::size_t end = body.find('\n');
    std::string_view text = body.substr(0, end);
    body.remove_prefix(end == std::string_view::npos ? body.size() : end + 1);
    while (!text.empty() && IsSpace(text.front())) text.remove_prefix(1);
    while (!text.empty() && IsSpace(text.back())) text.remove_suffix(1);
    if (text.empty()) continue;
    if (static_cast<int64_t>(items.size()) >= max_items) return TooMany(max_items, limit_flag);
    items.push_back({text, line});
  }
  return items;
}

}  // namespace evasion::api
