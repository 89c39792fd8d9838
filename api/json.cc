#include "api/json.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/util/json_util.h"

namespace evasion::api {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// protobuf 3.21's JSON parser is lenient: it accepts trailing commas and a bare value
// where a repeated field needs an array. This strict RFC 8259 pass runs first, and
// also checks duplicate keys, nesting depth and the array shape of repeated fields.
class StrictJson {
 public:
  explicit StrictJson(absl::string_view text) : text_(text) {}

  absl::Status Check(const google::protobuf::Descriptor* type) {
    SkipSpace();
    if (absl::Status s = Value(type, /*repeated=*/false, 0); !s.ok()) return s;
    SkipSpace();
    if (pos_ != text_.size()) return Error("unexpected text after the JSON value");
    return absl::OkStatus();
  }

 private:
  static constexpr int kMaxDepth = 64;

  absl::Status Error(absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(what, " at offset ", pos_));
  }
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  void SkipSpace() {
    while (!AtEnd() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' ||
                        text_[pos_] == '\r')) {
      ++pos_;
    }
  }
  bool Literal(absl::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  // `type` is the message expected here (null when unknown or not a message); `repeated`
  // means this value is a repeated field, which must be an array or null.
  absl::Status Value(const google::protobuf::Descriptor* type, bool repeated, int depth) {
    if (depth > kMaxDepth) return Error(absl::StrCat("nesting deeper than ", kMaxDepth));
    const char c = Peek();
    if (repeated && c != '[' && c != 'n') return Error("a repeated field needs a JSON array");
    if (c == '{') return Object(type, depth);
    if (c == '[') return Array(type, depth);
    if (c == '"') return String(nullptr);
    if (c == '-' || (c >= '0' && c <= '9')) return Number();
    if (Literal("true") || Literal("false") || Literal("null")) return absl::OkStatus();
    return Error(AtEnd() ? "unexpected end of input" : "unexpected character");
  }

  absl::Status Object(const google::protobuf::Descriptor* type, int depth) {
    ++pos_;  // '{'
    std::vector<std::string> keys;
    SkipSpace();
    if (Peek() == '}') {
      ++pos_;
      return absl::OkStatus();
    }
    while (true) {
      SkipSpace();
      if (Peek() != '"') return Error("expected a quoted key");
      std::string key;
      if (absl::Status s = String(&key); !s.ok()) return s;
      const google::protobuf::FieldDescriptor* field = nullptr;
      if (type != nullptr) {
        field = type->FindFieldByName(key);
        for (int i = 0; field == nullptr && i < type->field_count(); ++i) {
          if (type->field(i)->json_name() == key) field = type->field(i);
        }
      }
      const std::string canonical = field != nullptr ? field->name() : key;
      if (std::find(keys.begin(), keys.end(), canonical) != keys.end()) {
        return Error(absl::StrCat("duplicate key '", key, "'"));
      }
      keys.push_back(canonical);
      SkipSpace();
      if (Peek() != ':') return Error("expected ':'");
      ++pos_;
      SkipSpace();
      const bool repeated = field != nullptr && field->is_repeated() && !field->is_map();
      const google::protobuf::Descriptor* sub =
          field != nullptr && !field->is_map() &&
                  field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE
              ? field->message_type()
              : nullptr;
      if (absl::Status s = Value(sub, repeated, depth + 1); !s.ok()) return s;
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        SkipSpace();
        if (Peek() == '}') return Error("trailing comma");
        continue;
      }
      if (Peek() == '}') {
        ++pos_;
        return absl::OkStatus();
      }
      return Error("expected ',' or '}'");
    }
  }

  absl::Status Array(const google::protobuf::Descriptor* element, int depth) {
    ++pos_;  // '['
    SkipSpace();
    if (Peek() == ']') {
      ++pos_;
      return absl::OkStatus();
    }
    while (true) {
      SkipSpace();
      if (absl::Status s = Value(element, false, depth + 1); !s.ok()) return s;
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        SkipSpace();
        if (Peek() == ']') return Error("trailing comma");
        continue;
      }
      if (Peek() == ']') {
        ++pos_;
        return absl::OkStatus();
      }
      return Error("expected ',' or ']'");
    }
  }

  // Validates a string; keeps the raw (unescaped for plain keys) text in `out`.
  absl::Status String(std::string* out) {
    ++pos_;  // '"'
    while (true) {
      if (AtEnd()) return Error("unterminated string");
      const unsigned char c = static_cast<unsigned char>(text_[pos_]);
      if (c == '"') {
        ++pos_;
        return absl::OkStatus();
      }
      if (c < 0x20) return Error("control character in a string");
      if (c == '\\') {
        ++pos_;
        if (AtEnd()) return Error("unterminated string");
        const char e = text_[pos_];
        if (e == 'u') {
          for (int i = 1; i <= 4; ++i) {
            if (pos_ + i >= text_.size() || !std::isxdigit(static_cast<unsigned char>(text_[pos_ + i]))) {
              return Error("bad \\u escape");
            }
          }
          pos_ += 4;
        } else if (std::string_view("\"\\/bfnrt").find(e) == std::string_view::npos) {
          return Error("bad escape");
        }
        if (out != nullptr) out->push_back('\\');  // escaped keys never match a field
      }
      if (out != nullptr) out->push_back(text_[pos_]);
      ++pos_;
    }
  }

  absl::Status Number() {
    if (Peek() == '-') ++pos_;
    if (Peek() == '0') {
      ++pos_;
    } else if (Peek() >= '1' && Peek() <= '9') {
      while (Peek() >= '0' && Peek() <= '9') ++pos_;
    } else {
      return Error("bad number");
    }
    if (Peek() == '.') {
      ++pos_;
      if (!(Peek() >= '0' && Peek() <= '9')) return Error("bad number");
      while (Peek() >= '0' && Peek() <= '9') ++pos_;
    }
    if (Peek() == 'e' || Peek() == 'E') {
      ++pos_;
      if (Peek() == '+' || Peek() == '-') ++pos_;
      if (!(Peek() >= '0' && Peek() <= '9')) return Error("bad number");
      while (Peek() >= '0' && Peek() <= '9') ++pos_;
    }
    return absl::OkStatus();
  }

  absl::string_view text_;
  std::size_t pos_ = 0;
};

// protobuf indents by one space; the documented output uses two.
std::string DoubleIndent(const std::string& json) {
  std::string out;
  out.reserve(json.size() * 5 / 4);
  bool line_start = true;
  for (char c : json) {
    if (line_start && c == ' ') {
      out += "  ";
      continue;
    }
    line_start = c == '\n';
    out += c;
  }
  return out;
}

}  // namespace

absl::Status ParseJson(std::string_view json, google::protobuf::Message* message) {
  message->Clear();
  if (absl::Status s = StrictJson(absl::string_view(json.data(), json.size()))
                           .Check(message->GetDescriptor());
      !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("request body is not valid JSON for ",
                                                   message->GetDescriptor()->full_name(),
                                                   ": ", s.message()));
  }
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  options.case_insensitive_enum_parsing = false;
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), message, options);
  if (!status.ok()) {
    message->Clear();
    std::string detail(status.message().data(), status.message().size());
    if (detail.empty()) detail = "parse error";
    return absl::InvalidArgumentError(absl::StrCat("request body is not valid JSON for ",
                                                   message->GetDescriptor()->full_name(),
                                                   ": ", detail));
  }
  return absl::OkStatus();
}

namespace {

// Printing of responses in protobuf's own JSON format without protobuf's printer.
// protobuf 3.21 prints with always_print_primitive_fields by first building a tree of the
// whole message (DefaultValueObjectWriter) after a round trip through the binary form:
// about 60 times the encoded size in memory, seconds for a 4 MiB response (which would
// let serialisation outlive a deadline), and most of an HTTP call's CPU for small ones.
// This printer walks the message by reflection and writes the same text: every field in
// declaration order; scalars without presence always; unset message fields and unset
// fields with presence left out; doubles as SimpleDtoa (%.15g, or %.17g when that does
// not round-trip); 32-bit integers and bools bare, 64-bit integers quoted; enums by name
// (by number when unknown); strings of plain characters as they are. Anything else (a
// float, a map, a well-known type, a non-finite double, a string needing escapes) makes
// it return false and protobuf prints the whole message. json_test compares the two on
// seeded random messages of every response type.
bool AppendDouble(std::string* out, double v) {
  if (!std::isfinite(v)) return false;
  // std::to_chars with a precision prints exactly what printf's %.Ng prints (C++17
  // [charconv.to.chars]) through Ryu, not glibc's multi-precision printf_fp, and
  // from_chars reads it back without strtod: the same text, and the printing of an
  // InterceptTime n = 10 answer fell from 418 k to 125 k instructions (callgrind,
  // docs/benchmarks.md).
  char buf[40];
  auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 15);
  double back = 0.0;
  std::from_chars(buf, end, back);
  if (ec != std::errc() || back != v) {
    end = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 17).ptr;
  }
  out->append(buf, end);
  return true;
}

// Characters protobuf's JSON escaping leaves as they are (a conservative subset).
bool IsPlainChar(char c) {
  if (std::isalnum(static_cast<unsigned char>(c))) return true;
  static constexpr std::string_view kPlain = " .,:;-_()[]{}/+*!?#%^|~@$";
  return kPlain.find(c) != std::string_view::npos;
}

bool AppendPlainString(std::string* out, const std::string& s) {
  for (char c : s) {
    if (!IsPlainChar(c)) return false;
  }
  out->push_back('"');
  out->append(s);
  out->push_back('"');
  return true;
}

bool AppendMessage(std::string* out, const Message& m, int depth);

// Element `index` of repeated `f`, or singular `f` when index < 0.
bool AppendValue(std::string* out, const Message& m, const FieldDescriptor* f, int index,
                 int depth) {
  const Reflection* r = m.GetReflection();
  const bool rep = index >= 0;
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return AppendDouble(out, rep ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f));
    case FieldDescriptor::CPPTYPE_UINT32:
      absl::StrAppend(out, rep ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f));
      return true;
    case FieldDescriptor::CPPTYPE_INT32:
      absl::StrAppend(out, rep ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f));
      return true;
    case FieldDescriptor::CPPTYPE_UINT64:
      absl::StrAppend(out, "\"", rep ? r->GetRepeatedUInt64(m, f, index) : r->GetUInt64(m, f),
                      "\"");
      return true;
    case FieldDescriptor::CPPTYPE_INT64:
      absl::StrAppend(out, "\"", rep ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f),
                      "\"");
      return true;
    case FieldDescriptor::CPPTYPE_BOOL:
      out->append((rep ? r->GetRepeatedBool(m, f, index) : r->GetBool(m, f)) ? "true" : "false");
      return true;
    case FieldDescriptor::CPPTYPE_ENUM: {
      const int v = rep ? r->GetRepeatedEnumValue(m, f, index) : r->GetEnumValue(m, f);
      const google::protobuf::EnumValueDescriptor* e = f->enum_type()->FindValueByNumber(v);
      if (e == nullptr) {
        absl::StrAppend(out, v);
        return true;
      }
      return AppendPlainString(out, e->name());
    }
    case FieldDescriptor::CPPTYPE_STRING: {
      if (f->type() == FieldDescriptor::TYPE_BYTES) return false;
      std::string scratch;
      const std::string& v = rep ? r->GetRepeatedStringReference(m, f, index, &scratch)
                                 : r->GetStringReference(m, f, &scratch);
      return AppendPlainString(out, v);
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      return AppendMessage(out, rep ? r->GetRepeatedMessage(m, f, index) : r->GetMessage(m, f),
                           depth + 1);
    default:  // float
      return false;
  }
}

bool AppendField(std::string* out, const Message& m, const FieldDescriptor* f, bool* first,
                 int depth) {
  if (f->is_map()) return false;
  if (!*first) out->push_back(',');
  *first = false;
  absl::StrAppend(out, "\"", f->name(), "\":");
  if (!f->is_repeated()) return AppendValue(out, m, f, -1, depth);
  out->push_back('[');
  const int n = m.GetReflection()->FieldSize(m, f);
  for (int k = 0; k < n; ++k) {
    if (k > 0) out->push_back(',');
    if (!AppendValue(out, m, f, k, depth)) return false;
  }
  out->push_back(']');
  return true;
}

bool AppendMessage(std::string* out, const Message& m, int depth) {
  const google::protobuf::Descriptor* d = m.GetDescriptor();
  if (depth > 16 || d->well_known_type() != google::protobuf::Descriptor::WELLKNOWNTYPE_UNSPECIFIED) {
    return false;
  }
  const Reflection* r = m.GetReflection();
  out->push_back('{');
  bool first = true;
  // protobuf's order: the fields outside any oneof in declaration order (an unset message
  // field left out), then the members of oneofs (proto3 `optional` included) that are
  // set, by field number.
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->containing_oneof() != nullptr) continue;
    if (f->message_type() != nullptr && !f->is_repeated() && !r->HasField(m, f)) continue;
    if (!AppendField(out, m, f, &first, depth)) return false;
  }
  std::vector<const FieldDescriptor*> set;
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->containing_oneof() != nullptr && r->HasField(m, f)) set.push_back(f);
  }
  std::sort(set.begin(), set.end(), [](const FieldDescriptor* a, const FieldDescriptor* b) {
    return a->number() < b->number();
  });
  for (const FieldDescriptor* f : set) {
    if (!AppendField(out, m, f, &first, depth)) return false;
  }
  out->push_back('}');
  return true;
}

}  // namespace

std::string ToJsonWithProtobuf(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return out;
}

bool ToJsonWithoutProtobuf(const google::protobuf::Message& message, std::string* out) {
  out->clear();
  return AppendMessage(out, message, 0);
}

std::string ToJson(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  options.always_print_enums_as_ints = false;
  std::string out;
  if (!pretty && ToJsonWithoutProtobuf(message, &out)) return out;
  out.clear();
  // Printing a valid in-memory message cannot fail in the proto3 JSON mapping.
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return pretty ? DoubleIndent(out) : out;
}

std::string JsonQuote(std::string_view s) {
  std::string out = "\"";
  out.reserve(s.size() + 8);
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += absl::StrFormat("\\u%04x", static_cast<unsigned char>(c));
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

void JsonObject::Key(std::string_view key) {
  if (!first_) out_ += style_ == Style::kSpaced ? ", " : ",";
  if (style_ == Style::kPretty) out_ += "\n  ";
  first_ = false;
  out_ += JsonQuote(key);
  out_ += style_ == Style::kCompact ? ":" : ": ";
}

JsonObject& JsonObject::Add(std::string_view key, std::string_view value) {
  Key(key);
  out_ += JsonQuote(value);
  return *this;
}

JsonObject& JsonObject::Add(std::string_view key, int64_t value) {
  Key(key);
  absl::StrAppend(&out_, value);
  return *this;
}

JsonObject& JsonObject::AddFixed(std::string_view key, double value, int decimals) {
  Key(key);
  if (std::isfinite(value)) {
    absl::StrAppendFormat(&out_, "%.*f", decimals, value);
  } else {
    out_ += "null";
  }
  return *this;
}

std::string JsonObject::Finish() {
  if (style_ == Style::kPretty && !first_) out_ += "\n";
  out_ += "}";
  return std::move(out_);
}

}  // namespace evasion::api
