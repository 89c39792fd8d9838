#include "api/json.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/str_cat.h"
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

absl::Status NotFinite(const std::string& path, double value) {
  return absl::OutOfRangeError(absl::StrCat(path, " is not finite (", value,
                                            "): the result exceeds the range of double"));
}

absl::Status CheckFiniteRec(const Message& message, const std::string& prefix) {
  const Reflection* reflection = message.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const FieldDescriptor* field : fields) {
    const std::string name = prefix.empty() ? field->name() : absl::StrCat(prefix, ".", field->name());
    if (field->is_repeated()) {
      const int size = reflection->FieldSize(message, field);
      for (int i = 0; i < size; ++i) {
        const std::string item = absl::StrCat(name, "[", i, "]");
        switch (field->cpp_type()) {
          case FieldDescriptor::CPPTYPE_DOUBLE: {
            const double v = reflection->GetRepeatedDouble(message, field, i);
            if (!std::isfinite(v)) return NotFinite(item, v);
            break;
          }
          case FieldDescriptor::CPPTYPE_FLOAT: {
            const float v = reflection->GetRepeatedFloat(message, field, i);
            if (!std::isfinite(v)) return NotFinite(item, v);
            break;
          }
          case FieldDescriptor::CPPTYPE_MESSAGE:
            if (absl::Status s =
                    CheckFiniteRec(reflection->GetRepeatedMessage(message, field, i), item);
                !s.ok()) {
              return s;
            }
            break;
          default:
            break;
        }
      }
      continue;
    }
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE: {
        const double v = reflection->GetDouble(message, field);
        if (!std::isfinite(v)) return NotFinite(name, v);
        break;
      }
      case FieldDescriptor::CPPTYPE_FLOAT: {
        const float v = reflection->GetFloat(message, field);
        if (!std::isfinite(v)) return NotFinite(name, v);
        break;
      }
      case FieldDescriptor::CPPTYPE_MESSAGE:
        if (absl::Status s = CheckFiniteRec(reflection->GetMessage(message, field), name);
            !s.ok()) {
          return s;
        }
        break;
      default:
        break;
    }
  }
  return absl::OkStatus();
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

// Bounded-cost printing of the bulky repeated fields of responses (intercepts, curve rows,
// speeds, order). protobuf 3.21 prints with always_print_primitive_fields by first
// building a tree of the whole message (DefaultValueObjectWriter): about 60 times the
// encoded size in memory and seconds for a 4 MiB response, which would let serialisation
// outlive a deadline. Fields whose elements are numbers, bools or messages of those are
// printed here in protobuf's own format (doubles as SimpleDtoa: %.15g, or %.17g when that
// does not round-trip; uint32 and bool bare; every field, in declaration order) and
// spliced into protobuf's output of the rest. json_test checks both give the same text.
bool IsFlatScalar(const FieldDescriptor* f) {
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_UINT32:
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_BOOL:
      return true;
    default:
      return false;
  }
}

// A message type every field of which is a singular flat scalar or such a message.
bool IsFlatMessage(const google::protobuf::Descriptor* d, int depth = 0) {
  if (depth > 4) return false;
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->is_repeated() || f->has_presence() != (f->message_type() != nullptr)) return false;
    if (f->message_type() != nullptr) {
      if (!IsFlatMessage(f->message_type(), depth + 1)) return false;
    } else if (!IsFlatScalar(f)) {
      return false;
    }
  }
  return true;
}

bool IsBulk(const FieldDescriptor* f) {
  if (!f->is_repeated() || f->is_map()) return false;
  return f->message_type() != nullptr ? IsFlatMessage(f->message_type()) : IsFlatScalar(f);
}

bool AppendDouble(std::string* out, double v) {
  if (!std::isfinite(v)) return false;
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof(buf), "%.17g", v);
  out->append(buf);
  return true;
}

bool AppendFlatMessage(std::string* out, const Message& m);

// Element `index` of repeated `f`, or singular `f` when index < 0.
bool AppendFlatValue(std::string* out, const Message& m, const FieldDescriptor* f, int index) {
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
    case FieldDescriptor::CPPTYPE_BOOL:
      out->append((rep ? r->GetRepeatedBool(m, f, index) : r->GetBool(m, f)) ? "true" : "false");
      return true;
    case FieldDescriptor::CPPTYPE_MESSAGE:
      return AppendFlatMessage(out, rep ? r->GetRepeatedMessage(m, f, index) : r->GetMessage(m, f));
    default:
      return false;
  }
}

bool AppendFlatMessage(std::string* out, const Message& m) {
  const google::protobuf::Descriptor* d = m.GetDescriptor();
  const Reflection* r = m.GetReflection();
  out->push_back('{');
  bool first = true;
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    // protobuf prints every scalar but leaves out a message field that is not set.
    if (f->message_type() != nullptr && !r->HasField(m, f)) continue;
    if (!first) out->push_back(',');
    first = false;
    absl::StrAppend(out, "\"", f->name(), "\":");
    if (!AppendFlatValue(out, m, f, -1)) return false;
  }
  out->push_back('}');
  return true;
}

// Compact JSON of `message` with its bulky repeated fields printed here; false when an
// element is outside what this printer handles (then protobuf prints all of it).
bool ToJsonSpliced(const Message& message, const google::protobuf::util::JsonPrintOptions& options,
                   std::string* out) {
  const google::protobuf::Descriptor* d = message.GetDescriptor();
  const Reflection* r = message.GetReflection();
  std::vector<const FieldDescriptor*> bulk;
  for (int i = 0; i < d->field_count(); ++i) {
    if (IsBulk(d->field(i)) && r->FieldSize(message, d->field(i)) > 0) bulk.push_back(d->field(i));
  }
  if (bulk.empty()) return false;
  std::unique_ptr<Message> rest(message.New());
  rest->CopyFrom(message);
  for (const FieldDescriptor* f : bulk) rest->GetReflection()->ClearField(rest.get(), f);
  std::string head;
  if (!google::protobuf::util::MessageToJsonString(*rest, &head, options).ok()) return false;
  out->clear();
  std::size_t from = 0;
  for (const FieldDescriptor* f : bulk) {
    const std::string empty = absl::StrCat("\"", f->name(), "\":[]");
    const std::size_t at = head.find(empty, from);
    if (at == std::string::npos) return false;
    out->append(head, from, at + empty.size() - 1 - from);  // up to and with '['
    const int n = r->FieldSize(message, f);
    for (int k = 0; k < n; ++k) {
      if (k > 0) out->push_back(',');
      if (!AppendFlatValue(out, message, f, k)) return false;
    }
    out->push_back(']');
    from = at + empty.size();
  }
  out->append(head, from, std::string::npos);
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

std::string ToJson(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  options.always_print_enums_as_ints = false;
  std::string out;
  if (!pretty && ToJsonSpliced(message, options, &out)) return out;
  out.clear();
  // Printing a valid in-memory message cannot fail in the proto3 JSON mapping.
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return pretty ? DoubleIndent(out) : out;
}

absl::Status CheckAllFinite(const google::protobuf::Message& message) {
  return CheckFiniteRec(message, "");
}

}  // namespace evasion::api
