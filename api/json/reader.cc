// SPDX-License-Identifier: Apache-2.0
#include "api/json/reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <system_error>
#include <utility>

#include "absl/container/inlined_vector.h"
#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "api/json/object_writer.h"
#include "api/shorten.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "google/protobuf/descriptor.h"

namespace evasion::api::json_internal {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// The one reader of request JSON: a strict RFC 8259 parser driven by the message's
// Descriptor, writing each value through Reflection as it is read (one pass over the
// text, no intermediate tree). protobuf 3.21's own parser is lenient (trailing commas, a
// bare value for a repeated field, duplicate keys); this one rejects those. Values follow
// the proto3 JSON mapping as protobuf 3.21 reads it: numbers or numeric strings for
// numbers ("NaN", "Infinity", "-Infinity" for doubles), integral values only for integer
// fields (1e3 is 1000; "1e3" is not an integer string), enums by name or number, bools as
// true/false or "true"/"false", bytes as base64, null meaning "not set" (and skipped in an
// array). Map fields and google.protobuf.* well-known types are not read (no request uses
// them): they are errors naming the field.
class Reader {
 public:
  explicit Reader(absl::string_view text) : text_(text) {}

  absl::Status Read(Message* message, const MessageTable& table) {
    SkipSpace();
    if (Peek() != '{') {
      return Error(AtEnd() ? "unexpected end of input" : "expected a JSON object");
    }
    EVASION_RETURN_IF_ERROR(Object(message, table, 0));
    SkipSpace();
    if (!AtEnd()) return Error("unexpected text after the JSON value");
    return absl::OkStatus();
  }

 private:
  static constexpr int kMaxDepth = 64;
  // JSON's one-letter escapes, each followed by the character it stands for.
  static constexpr std::string_view kShortEscapes = "\"\"\\\\//b\bf\fn\nr\rt\t";

  absl::Status Error(absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(what, " at offset ", pos_));
  }
  // protobuf's wording for a value of the wrong type, which callers already know.
  absl::Status BadValue(absl::string_view shown, absl::string_view type) const {
    return AtField(absl::StrCat("invalid value ", shown, " for type ", type));
  }
  // An error about the field being read: "(evaders[3].x): <what>", carrying that path
  // as its FieldError field.
  absl::Status AtField(absl::string_view what) const {
    const std::string path = Path();
    return InvalidFieldError(path, absl::StrCat("(", path, "): ", what));
  }
  // The field being read, e.g. "evaders[3].x", built only for an error message.
  std::string Path() const {
    std::string path;
    for (const Frame& f : path_) {
      if (!path.empty()) path += '.';
      path += f.field->name();
      if (f.index >= 0) absl::StrAppend(&path, "[", f.index, "]");
    }
    return path;
  }
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  void SkipSpace() {
    // ' ', '\t', '\n' and '\r' as bits of a mask.
    constexpr uint64_t kSpaces = (uint64_t{1} << ' ') | (uint64_t{1} << '\t') |
                                 (uint64_t{1} << '\n') | (uint64_t{1} << '\r');
    const char* p = text_.data() + pos_;
    const char* const end = text_.data() + text_.size();
    while (p < end && static_cast<unsigned char>(*p) <= ' ' &&
           ((kSpaces >> static_cast<unsigned char>(*p)) & 1) != 0) {
      ++p;
    }
    pos_ = static_cast<std::size_t>(p - text_.data());
  }
  // Past `c` when it is next.
  bool Consume(char c) {
    if (Peek() != c) return false;
    ++pos_;
    return true;
  }
  // After an object's member or an array's element: past ',' and the space after it
  // (`*more`: another one follows), or past `close` ('}' or ']', `*more` false).
  absl::Status AfterElement(char close, bool* more) {
    SkipSpace();
    if (Consume(',')) {
      SkipSpace();
      if (Peek() == close) return Error("trailing comma");
      *more = true;
      return absl::OkStatus();
    }
    if (Consume(close)) {
      *more = false;
      return absl::OkStatus();
    }
    return Error(close == '}' ? "expected ',' or '}'" : "expected ',' or ']'");
  }
  bool Literal(absl::string_view word) {
    if (Peek() != word[0] || text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  // At '{': the members of `message` (of type `table`), each bound to its field as it is
  // read.
  absl::Status Object(Message* message, const MessageTable& table, int depth) {
    if (depth > kMaxDepth) return Error(absl::StrCat("nesting deeper than ", kMaxDepth));
    ++pos_;  // '{'
    const Reflection* r = message->GetReflection();
    absl::InlinedVector<int, 16> seen;  // field numbers read in this object
    SkipSpace();
    if (Consume('}')) return absl::OkStatus();
    for (bool more = true; more;) {
      SkipSpace();
      if (Peek() != '"') return Error("expected a quoted key");
      absl::string_view key;
      EVASION_RETURN_IF_ERROR(String(&key));
      const FieldTable* field = table.Find(std::string_view(key.data(), key.size()));
      if (field == nullptr) {
        const std::string shown_key = Shortened(std::string_view(key.data(), key.size()));
        return absl::InvalidArgumentError(
            path_.empty() ? absl::StrCat(shown_key, ": Cannot find field.")
                          : absl::StrCat("(", Path(), ") ", shown_key, ": Cannot find field."));
      }
      const int number = field->field->number();
      if (std::find(seen.begin(), seen.end(), number) != seen.end()) {
        return Error(absl::StrCat("duplicate key '",
                                  Shortened(std::string_view(key.data(), key.size())), "'"));
      }
      seen.push_back(number);
      SkipSpace();
      if (Peek() != ':') return Error("expected ':'");
      ++pos_;
      SkipSpace();
      path_.push_back({field->field, -1});
      EVASION_RETURN_IF_ERROR(Member(message, r, *field, depth));
      path_.pop_back();
      EVASION_RETURN_IF_ERROR(AfterElement('}', &more));
    }
    return absl::OkStatus();
  }

  // The value of `table.field` in `message` (whose reflection is `r`), at its first
  // character.
  absl::Status Member(Message* message, const Reflection* r, const FieldTable& table, int depth) {
    if (table.kind == Kind::kMap) {
      return AtField("map fields are not supported");
    }
    if (!table.well_known_name.empty()) {
      return AtField(absl::StrCat("well-known type ", table.well_known_name, " is not supported"));
    }
    if (Literal("null")) return absl::OkStatus();  // not set; for a repeated field, empty
    if (const google::protobuf::OneofDescriptor* oneof = table.real_oneof;
        oneof != nullptr && r->HasOneof(*message, oneof)) {
      return AtField(absl::StrCat("oneof ", oneof->name(), " already has a value"));
    }
    if (!table.repeated) return Single(message, r, table, depth);
    if (Peek() != '[') return Error("a repeated field needs a JSON array");
    ++pos_;
    SkipSpace();
    if (Consume(']')) return absl::OkStatus();
    bool more = true;
    for (int index = 0; more; ++index) {
      SkipSpace();
      if (!Literal("null")) {  // protobuf skips null elements
        path_.back().index = index;
        EVASION_RETURN_IF_ERROR(Single(message, r, table, depth));
        path_.back().index = -1;
      }
      EVASION_RETURN_IF_ERROR(AfterElement(']', &more));
    }
    return absl::OkStatus();
  }

  // One value (singular, or appended to a repeated field), not null.
  absl::Status Single(Message* message, const Reflection* r, const FieldTable& table, int depth) {
    const FieldDescriptor* field = table.field;
    const bool rep = table.repeated;
    const char c = Peek();
    if (table.kind == Kind::kMessage) {
      if (c != '{') {
        if (c != '[' && c != '"' && c != '-' && !(c >= '0' && c <= '9') && c != 't' && c != 'f') {
          return Error(AtEnd() ? "unexpected end of input" : "unexpected character");
        }
        return BadValue(Shown(),
                        absl::StrCat("type.googleapis.com/", field->message_type()->full_name()));
      }
      return Object(rep ? r->AddMessage(message, field) : r->MutableMessage(message, field),
                    *table.message, depth + 1);
    }
    // A scalar: a number, a string or a literal.
    absl::string_view text;  // the number's text, or the string's content
    bool quoted = false;
    const std::size_t begin = pos_;
    if (c == '"') {
      EVASION_RETURN_IF_ERROR(String(&text));
      quoted = true;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      EVASION_RETURN_IF_ERROR(Number());
      text = text_.substr(begin, pos_ - begin);
    } else if (Literal("true") || Literal("false")) {
      if (field->cpp_type() != FieldDescriptor::CPPTYPE_BOOL) {
        return BadValue(text_.substr(begin, pos_ - begin), TypeName(field));
      }
      const bool v = text_[begin] == 't';
      rep ? r->AddBool(message, field, v) : r->SetBool(message, field, v);
      return absl::OkStatus();
    } else if (c == '{' || c == '[') {
      return BadValue(c == '{' ? "{...}" : "[...]", TypeName(field));
    } else {
      return Error(AtEnd() ? "unexpected end of input" : "unexpected character");
    }
    // The value as protobuf shows it in an error, built only for one.
    const auto shown = [&] {
      const std::string cut = Shortened(std::string_view(text.data(), text.size()));
      return quoted ? JsonQuote(cut) : cut;
    };
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
      case FieldDescriptor::CPPTYPE_FLOAT: {
        double v = 0.0;
        switch (ToDouble(text, quoted, &v)) {
          case Parsed::kOk:
            break;
          case Parsed::kOverflow:
            if (!quoted) return Error("Number exceeds the range of double.");
            [[fallthrough]];
          case Parsed::kBad:
            return BadValue(shown(), TypeName(field));
        }
        if (field->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
          rep ? r->AddDouble(message, field, v) : r->SetDouble(message, field, v);
        } else {
          if (std::isfinite(v) && std::fabs(v) > std::numeric_limits<float>::max()) {
            return BadValue(shown(), TypeName(field));
          }
          const float f = static_cast<float>(v);
          rep ? r->AddFloat(message, field, f) : r->SetFloat(message, field, f);
        }
        return absl::OkStatus();
      }
      case FieldDescriptor::CPPTYPE_INT32:
      case FieldDescriptor::CPPTYPE_INT64:
      case FieldDescriptor::CPPTYPE_UINT32:
      case FieldDescriptor::CPPTYPE_UINT64: {
        bool negative = false;
        uint64_t magnitude = 0;
        if (!ToInteger(text, quoted, &negative, &magnitude) ||
            !SetInteger(message, field, negative, magnitude)) {
          return BadValue(shown(), TypeName(field));
        }
        return absl::OkStatus();
      }
      case FieldDescriptor::CPPTYPE_ENUM: {
        const google::protobuf::EnumDescriptor* e = field->enum_type();
        int number = 0;
        if (quoted) {
          const google::protobuf::EnumValueDescriptor* v = nullptr;
          for (int i = 0; v == nullptr && i < e->value_count(); ++i) {
            if (e->value(i)->name() == text) v = e->value(i);
          }
          if (v == nullptr)
            return BadValue(shown(), absl::StrCat("type.googleapis.com/", e->full_name()));
          number = v->number();
        } else {
          bool negative = false;
          uint64_t magnitude = 0;
          if (!ToInteger(text, false, &negative, &magnitude) ||
              magnitude > (negative ? uint64_t{1} << 31 : (uint64_t{1} << 31) - 1) ||
              (e->file()->syntax() != google::protobuf::FileDescriptor::SYNTAX_PROTO3 &&
               e->FindValueByNumber(static_cast<int>(negative ? -static_cast<int64_t>(magnitude)
                                                              : static_cast<int64_t>(magnitude))) ==
                   nullptr)) {
            return BadValue(shown(), absl::StrCat("type.googleapis.com/", e->full_name()));
          }
          number = static_cast<int>(negative ? -static_cast<int64_t>(magnitude)
                                             : static_cast<int64_t>(magnitude));
        }
        rep ? r->AddEnumValue(message, field, number) : r->SetEnumValue(message, field, number);
        return absl::OkStatus();
      }
      case FieldDescriptor::CPPTYPE_BOOL: {
        if (!quoted || (text != "true" && text != "false"))
          return BadValue(shown(), TypeName(field));
        rep ? r->AddBool(message, field, text == "true")
            : r->SetBool(message, field, text == "true");
        return absl::OkStatus();
      }
      case FieldDescriptor::CPPTYPE_STRING: {
        if (!quoted) return BadValue(shown(), TypeName(field));
        std::string value;
        if (field->type() == FieldDescriptor::TYPE_BYTES) {
          if (!absl::Base64Unescape(text, &value) && !absl::WebSafeBase64Unescape(text, &value)) {
            return BadValue(shown(), TypeName(field));
          }
        } else {
          value.assign(text.data(), text.size());
        }
        rep ? r->AddString(message, field, std::move(value))
            : r->SetString(message, field, std::move(value));
        return absl::OkStatus();
      }
      case FieldDescriptor::CPPTYPE_MESSAGE:
        break;  // handled above
    }
    return BadValue(shown(), TypeName(field));
  }

  // The value at pos_ as protobuf shows it in a type error (a number or a literal word).
  std::string Shown() {
    const std::size_t begin = pos_;
    absl::string_view text;
    if (Peek() == '"') {
      if (String(&text).ok()) {
        return JsonQuote(Shortened(std::string_view(text.data(), text.size())));
      }
    } else if (Peek() == '[') {
      return "[...]";
    } else if (Number().ok() || Literal("true") || Literal("false")) {
      const absl::string_view shown = text_.substr(begin, pos_ - begin);
      return Shortened(std::string_view(shown.data(), shown.size()));
    }
    return "?";
  }

  static std::string TypeName(const FieldDescriptor* field) {
    return absl::StrCat("TYPE_", absl::AsciiStrToUpper(field->type_name()));
  }

  enum class Parsed { kOk, kBad, kOverflow };

  // `text` is a JSON number token, or a string's content (`quoted`).
  static Parsed ToDouble(absl::string_view text, bool quoted, double* out) {
    if (quoted) {
      if (text == "NaN") {
        *out = std::numeric_limits<double>::quiet_NaN();
        return Parsed::kOk;
      }
      if (text == "Infinity" || text == "-Infinity") {
        *out = text[0] == '-' ? -std::numeric_limits<double>::infinity()
                              : std::numeric_limits<double>::infinity();
        return Parsed::kOk;
      }
      if (!IsNumberToken(text)) return Parsed::kBad;
    }
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
    if (end != text.data() + text.size()) return Parsed::kBad;
    if (ec == std::errc::result_out_of_range) {
      // Underflow reads as the nearest double (0 or a subnormal), as strtod does;
      // overflow is an error.
      const std::string copy(text);
      *out = std::strtod(copy.c_str(), nullptr);
      return std::isfinite(*out) ? Parsed::kOk : Parsed::kOverflow;
    }
    return ec == std::errc() ? Parsed::kOk : Parsed::kBad;
  }

  // An integer: digits with an optional '-', or (bare numbers only) a number with a
  // fraction or exponent whose value is integral and below 2^64 in magnitude.
  static bool ToInteger(absl::string_view text, bool quoted, bool* negative, uint64_t* magnitude) {
    *negative = !text.empty() && text[0] == '-';
    absl::string_view digits = *negative ? text.substr(1) : text;
    if (digits.find_first_not_of("0123456789") == absl::string_view::npos) {
      if (digits.empty() || (digits.size() > 1 && digits[0] == '0' && !quoted)) return false;
      const auto [end, ec] =
          std::from_chars(digits.data(), digits.data() + digits.size(), *magnitude);
      return ec == std::errc() && end == digits.data() + digits.size();
    }
    if (quoted) return false;
    double v = 0.0;
    if (ToDouble(text, false, &v) != Parsed::kOk || v != std::floor(v) || std::fabs(v) >= 0x1p64)
      return false;
    *negative = v < 0;
    *magnitude = static_cast<uint64_t>(std::fabs(v));
    return true;
  }

  static bool SetInteger(Message* m, const FieldDescriptor* f, bool negative, uint64_t mag) {
    const Reflection* r = m->GetReflection();
    const bool rep = f->is_repeated();
    const int64_t signed_value =
        negative ? static_cast<int64_t>(0 - mag) : static_cast<int64_t>(mag);
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_INT32:
        if (mag > (negative ? uint64_t{1} << 31 : (uint64_t{1} << 31) - 1)) return false;
        rep ? r->AddInt32(m, f, static_cast<int32_t>(signed_value))
            : r->SetInt32(m, f, static_cast<int32_t>(signed_value));
        return true;
      case FieldDescriptor::CPPTYPE_INT64:
        if (mag > (negative ? uint64_t{1} << 63 : (uint64_t{1} << 63) - 1)) return false;
        rep ? r->AddInt64(m, f, signed_value) : r->SetInt64(m, f, signed_value);
        return true;
      case FieldDescriptor::CPPTYPE_UINT32:
        if ((negative && mag != 0) || mag > 0xffffffffu) return false;
        rep ? r->AddUInt32(m, f, static_cast<uint32_t>(mag))
            : r->SetUInt32(m, f, static_cast<uint32_t>(mag));
        return true;
      case FieldDescriptor::CPPTYPE_UINT64:
        if (negative && mag != 0) return false;
        rep ? r->AddUInt64(m, f, mag) : r->SetUInt64(m, f, mag);
        return true;
      default:
        return false;
    }
  }

  // RFC 8259's number grammar, the whole of `t`.
  static bool IsNumberToken(absl::string_view t) {
    Reader probe(t);
    return probe.Number().ok() && probe.AtEnd();
  }

  // At '"': the string's content. Without escapes it is a view into the text; with
  // them it is unescaped into a buffer (UTF-16 surrogate pairs joined). Either way it
  // must be valid UTF-8.
  absl::Status String(absl::string_view* out) {
    ++pos_;  // '"'
    const std::size_t begin = pos_;
    bool escaped = false;
    while (true) {
      if (AtEnd()) return Error("unterminated string");
      const unsigned char c = static_cast<unsigned char>(text_[pos_]);
      if (c == '"') break;
      if (c < 0x20) return Error("control character in a string");
      if (c == '\\') {
        escaped = true;
        pos_ += 2;
        continue;
      }
      ++pos_;
    }
    const absl::string_view raw = text_.substr(begin, pos_ - begin);
    if (!escaped) {
      if (!IsUtf8(raw)) return Error("invalid UTF-8 in a string");
      ++pos_;  // '"'
      *out = raw;
      return absl::OkStatus();
    }
    std::string& buf = scratch_[scratch_next_++ % 2];
    buf.clear();
    pos_ = begin;
    while (text_[pos_] != '"') {
      if (text_[pos_] != '\\') {
        buf.push_back(text_[pos_++]);
        continue;
      }
      ++pos_;
      const char e = text_[pos_];
      ++pos_;
      if (const std::size_t at = kShortEscapes.find(e);
          at != std::string_view::npos && at % 2 == 0) {
        buf.push_back(kShortEscapes[at + 1]);
        continue;
      }
      if (e != 'u') {
        --pos_;
        return Error("bad escape");
      }
      uint32_t cp = 0;
      if (!Hex4(&cp)) return Error("bad \\u escape");
      if (cp >= 0xD800 && cp <= 0xDBFF) {
        uint32_t low = 0;
        if (!Literal("\\u") || !Hex4(&low) || low < 0xDC00 || low > 0xDFFF) {
          return Error("bad \\u escape (unpaired surrogate)");
        }
        cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
      } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
        return Error("bad \\u escape (unpaired surrogate)");
      }
      AppendUtf8(cp, &buf);
    }
    if (!IsUtf8(buf)) return Error("invalid UTF-8 in a string");
    ++pos_;  // '"'
    *out = buf;
    return absl::OkStatus();
  }

  bool Hex4(uint32_t* out) {
    if (pos_ + 4 > text_.size()) return false;
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const char h = text_[pos_ + i];
      v <<= 4;
      if (h >= '0' && h <= '9') {
        v |= static_cast<uint32_t>(h - '0');
      } else if (h >= 'a' && h <= 'f') {
        v |= static_cast<uint32_t>(h - 'a' + 10);
      } else if (h >= 'A' && h <= 'F') {
        v |= static_cast<uint32_t>(h - 'A' + 10);
      } else {
        return false;
      }
    }
    pos_ += 4;
    *out = v;
    return true;
  }

  static void AppendUtf8(uint32_t cp, std::string* out) {
    if (cp < 0x80) {
      out->push_back(static_cast<char>(cp));
    } else if (cp < 0x800) {
      out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else if (cp < 0x10000) {
      out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else {
      out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
  }

  // Well-formed UTF-8 (no overlongs, no surrogates, at most U+10FFFF).
  static bool IsUtf8(absl::string_view s) {
    std::size_t i = 0;
    while (i < s.size()) {
      const unsigned char c = static_cast<unsigned char>(s[i]);
      if (c < 0x80) {
        ++i;
        continue;
      }
      int len = 0;
      uint32_t cp = 0;
      if (c >= 0xC2 && c <= 0xDF) {
        len = 2;
        cp = c & 0x1F;
      } else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        cp = c & 0x0F;
      } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        cp = c & 0x07;
      } else {
        return false;
      }
      if (i + static_cast<std::size_t>(len) > s.size()) return false;
      for (int k = 1; k < len; ++k) {
        const unsigned char d = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
        if ((d & 0xC0) != 0x80) return false;
        cp = (cp << 6) | (d & 0x3F);
      }
      if ((len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ||
          (len == 4 && (cp < 0x10000 || cp > 0x10FFFF))) {
        return false;
      }
      i += static_cast<std::size_t>(len);
    }
    return true;
  }

  // At '-' or a digit: skips one number of RFC 8259's grammar.
  absl::Status Number() {
    const char* const t = text_.data();
    const std::size_t n = text_.size();
    std::size_t i = pos_;
    const auto is = [&](char c) { return i < n && t[i] == c; };
    const auto digit = [&] { return i < n && static_cast<unsigned char>(t[i] - '0') < 10; };
    const auto bad = [&] {
      pos_ = i;
      return Error("bad number");
    };
    if (is('-')) ++i;
    if (is('0')) {
      ++i;
    } else if (digit()) {
      while (digit()) ++i;
    } else {
      return bad();
    }
    if (is('.')) {
      ++i;
      if (!digit()) return bad();
      while (digit()) ++i;
    }
    if (is('e') || is('E')) {
      ++i;
      if (is('+') || is('-')) ++i;
      if (!digit()) return bad();
      while (digit()) ++i;
    }
    pos_ = i;
    return absl::OkStatus();
  }

  absl::string_view text_;
  std::size_t pos_ = 0;
  struct Frame {
    const FieldDescriptor* field;
    int index;  // the element of a repeated field being read, or -1
  };
  absl::InlinedVector<Frame, 16> path_;  // the field being read (see Path())
  std::string scratch_[2];               // unescaped strings (a key and then its value)
  unsigned scratch_next_ = 0;
};

}  // namespace

absl::Status ReadJson(std::string_view text, const MessageTable& table,
                      google::protobuf::Message* message) {
  return Reader(absl::string_view(text.data(), text.size())).Read(message, table);
}

}  // namespace evasion::api::json_internal
