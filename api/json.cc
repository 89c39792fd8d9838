// SPDX-License-Identifier: Apache-2.0
#include "api/json.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "absl/container/inlined_vector.h"
#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/shorten.h"
#include "evasion/field_error.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/util/json_util.h"

namespace evasion::api {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// What the reader and the printer need of a message type, resolved once per Descriptor
// instead of once per field per call: each field's kind, presence and oneof, its key
// quoted for printing, the plan of its message type, enum names by number, and the
// field names sorted for lookup. Built under a mutex; found without one (PlanCache).
enum class Kind : uint8_t {
  kDouble,
  kFloat,
  kInt32,
  kInt64,
  kUInt32,
  kUInt64,
  kBool,
  kEnum,
  kString,
  kBytes,
  kMessage,
  kMap,
};

struct MessagePlan;

struct FieldPlan {
  const FieldDescriptor* field = nullptr;
  Kind kind = Kind::kDouble;
  bool repeated = false;
  // A scalar in a oneof (proto3 `optional` included): protobuf prints it after the other
  // fields, by number, when set. (A message in a oneof keeps its place.)
  bool appended = false;
  const google::protobuf::OneofDescriptor* real_oneof = nullptr;
  std::string key;                       // "name": as printed
  const MessagePlan* message = nullptr;  // kMessage: the plan of its type
  // kMessage of a google.protobuf.* type: that type's full name (the reader rejects it).
  std::string well_known_name;
  // kEnum: for numbers enum_min .. enum_min + size - 1, the value's name quoted ("" when
  // no value has that number or its name is not plain: the printer then asks the enum).
  int enum_min = 0;
  std::vector<std::string> enum_names;
};

struct MessagePlan {
  const google::protobuf::Descriptor* descriptor = nullptr;
  bool well_known = false;        // a google.protobuf well-known type: left to protobuf
  std::vector<FieldPlan> fields;  // declaration order
  // protobuf's printing order: the fields in declaration order except the `appended`
  // ones, then (from first_oneof on) those by field number, printed when set.
  std::vector<const FieldPlan*> print_order;
  std::size_t first_oneof = 0;
  // (name, field) and (json_name, field), sorted by name, declaration order among equals.
  std::vector<std::pair<std::string_view, const FieldPlan*>> by_name;
  std::vector<std::pair<std::string_view, const FieldPlan*>> by_json_name;
  // The longest compact text printed for this type so far (capped): ToJson reserves it.
  mutable std::atomic<std::size_t> size_hint{0};

  // The field named `key` (its proto name first, else its JSON name), or nullptr.
  const FieldPlan* Find(std::string_view key) const {
    if (by_name.size() <= 8) {  // a few fields: a scan, each compared by length first
      for (const auto* table : {&by_name, &by_json_name}) {
        for (const auto& [name, field] : *table) {
          if (name.size() == key.size() && name == key) return field;
        }
      }
      return nullptr;
    }
    for (const auto* table : {&by_name, &by_json_name}) {
      auto it = std::lower_bound(table->begin(), table->end(), key,
                                 [](const auto& e, std::string_view k) { return e.first < k; });
      if (it != table->end() && it->first == key) return it->second;
    }
    return nullptr;
  }
};

bool IsPlainChar(char c);

// Owns plans; builds the plan of a type and of every type it reaches. Not thread-safe.
class PlanSet {
 public:
  const MessagePlan* Build(const google::protobuf::Descriptor* d) {
    auto it = plans_.find(d);
    if (it != plans_.end()) return it->second.get();
    // Registered before its fields, so a type that contains itself finds its own plan.
    MessagePlan* p = (plans_[d] = std::make_unique<MessagePlan>()).get();
    p->descriptor = d;
    p->well_known = d->well_known_type() != google::protobuf::Descriptor::WELLKNOWNTYPE_UNSPECIFIED;
    p->fields.resize(static_cast<std::size_t>(d->field_count()));
    for (int i = 0; i < d->field_count(); ++i) {
      Fill(d->field(i), &p->fields[static_cast<std::size_t>(i)]);
    }
    for (const FieldPlan& f : p->fields) {
      if (!f.appended) p->print_order.push_back(&f);
    }
    p->first_oneof = p->print_order.size();
    for (const FieldPlan& f : p->fields) {
      if (f.appended) p->print_order.push_back(&f);
    }
    std::stable_sort(p->print_order.begin() + static_cast<std::ptrdiff_t>(p->first_oneof),
                     p->print_order.end(), [](const FieldPlan* a, const FieldPlan* b) {
                       return a->field->number() < b->field->number();
                     });
    for (const FieldPlan& f : p->fields) {
      p->by_name.emplace_back(f.field->name(), &f);
      p->by_json_name.emplace_back(f.field->json_name(), &f);
    }
    for (auto* table : {&p->by_name, &p->by_json_name}) {
      std::stable_sort(table->begin(), table->end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    return p;
  }

 private:
  void Fill(const FieldDescriptor* f, FieldPlan* out) {
    out->field = f;
    out->repeated = f->is_repeated();
    out->appended =
        f->containing_oneof() != nullptr && f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE;
    out->real_oneof = f->real_containing_oneof();
    out->key = absl::StrCat("\"", f->name(), "\":");
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
        out->kind = Kind::kDouble;
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        out->kind = Kind::kFloat;
        break;
      case FieldDescriptor::CPPTYPE_INT32:
        out->kind = Kind::kInt32;
        break;
      case FieldDescriptor::CPPTYPE_INT64:
        out->kind = Kind::kInt64;
        break;
      case FieldDescriptor::CPPTYPE_UINT32:
        out->kind = Kind::kUInt32;
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        out->kind = Kind::kUInt64;
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        out->kind = Kind::kBool;
        break;
      case FieldDescriptor::CPPTYPE_STRING:
        out->kind = f->type() == FieldDescriptor::TYPE_BYTES ? Kind::kBytes : Kind::kString;
        break;
      case FieldDescriptor::CPPTYPE_ENUM: {
        out->kind = Kind::kEnum;
        const google::protobuf::EnumDescriptor* e = f->enum_type();
        int lo = 0, hi = -1;
        for (int i = 0; i < e->value_count(); ++i) {
          const int n = e->value(i)->number();
          lo = i == 0 ? n : std::min(lo, n);
          hi = i == 0 ? n : std::max(hi, n);
        }
        if (hi >= lo && static_cast<int64_t>(hi) - lo < 1024) {
          out->enum_min = lo;
          for (int n = lo; n <= hi; ++n) {
            const google::protobuf::EnumValueDescriptor* v = e->FindValueByNumber(n);
            const bool plain = v != nullptr && std::all_of(v->name().begin(), v->name().end(),
                                                           [](char c) { return IsPlainChar(c); });
            out->enum_names.push_back(plain ? absl::StrCat("\"", v->name(), "\"") : "");
          }
        }
        break;
      }
      case FieldDescriptor::CPPTYPE_MESSAGE:
        if (f->is_map()) {
          out->kind = Kind::kMap;
          break;
        }
        out->kind = Kind::kMessage;
        if (absl::StartsWith(f->message_type()->full_name(), "google.protobuf.")) {
          out->well_known_name = f->message_type()->full_name();
        }
        out->message = Build(f->message_type());
        break;
    }
  }

  std::map<const google::protobuf::Descriptor*, std::unique_ptr<MessagePlan>> plans_;
};

// ToJson reserves at most this much ahead (larger answers grow as they are written).
constexpr std::size_t kMaxSizeHint = 64 * 1024;

// The plans of the generated pool's types, shared by all threads. Lookups read a fixed
// open-addressing table of atomic pointers (no lock); a miss builds the plan under the
// mutex and publishes it there. Types of other pools are never cached (their descriptors
// may be freed and their addresses reused): WithPlan builds those for the one call.
class PlanCache {
 public:
  static PlanCache& Instance() {
    static PlanCache* const cache = new PlanCache;  // never destroyed: used until exit
    return *cache;
  }

  const MessagePlan* Get(const google::protobuf::Descriptor* d) {
    const std::size_t h = Hash(d);
    for (std::size_t i = 0; i < kSlots; ++i) {
      const MessagePlan* p = slots_[(h + i) % kSlots].load(std::memory_order_acquire);
      if (p == nullptr) break;
      if (p->descriptor == d) return p;
    }
    std::lock_guard<std::mutex> lock(mu_);
    const MessagePlan* p = set_.Build(d);
    // The table stays at most half full; past that, the types left out take the mutex.
    if (published_ < kSlots / 2) {
      std::size_t i = h;
      while (true) {
        const MessagePlan* q = slots_[i % kSlots].load(std::memory_order_relaxed);
        if (q == p) break;  // published meanwhile by another thread
        if (q == nullptr) {
          slots_[i % kSlots].store(p, std::memory_order_release);
          ++published_;
          break;
        }
        ++i;
      }
    }
    return p;
  }

 private:
  static constexpr std::size_t kSlots = 256;
  static std::size_t Hash(const google::protobuf::Descriptor* d) {
    return static_cast<std::size_t>(
        (reinterpret_cast<std::uintptr_t>(d) >> 4) * 0x9E3779B97F4A7C15ull >> 56);
  }

  std::atomic<const MessagePlan*> slots_[kSlots] = {};
  std::mutex mu_;
  PlanSet set_;                // guarded by mu_
  std::size_t published_ = 0;  // guarded by mu_
};

// Calls fn(plan of d) and returns its result.
template <class Fn>
auto WithPlan(const google::protobuf::Descriptor* d, Fn fn) {
  if (d->file()->pool() == google::protobuf::DescriptorPool::generated_pool()) {
    return fn(*PlanCache::Instance().Get(d));
  }
  PlanSet local;
  return fn(*local.Build(d));
}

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

  absl::Status Read(Message* message, const MessagePlan& plan) {
    SkipSpace();
    if (Peek() != '{') {
      return Error(AtEnd() ? "unexpected end of input" : "expected a JSON object");
    }
    if (absl::Status s = Object(message, plan, 0); !s.ok()) return s;
    SkipSpace();
    if (!AtEnd()) return Error("unexpected text after the JSON value");
    return absl::OkStatus();
  }

 private:
  static constexpr int kMaxDepth = 64;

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
  bool Literal(absl::string_view word) {
    if (Peek() != word[0] || text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  // At '{': the members of `message` (of type `plan`), each bound to its field as it is
  // read.
  absl::Status Object(Message* message, const MessagePlan& plan, int depth) {
    if (depth > kMaxDepth) return Error(absl::StrCat("nesting deeper than ", kMaxDepth));
    ++pos_;  // '{'
    const Reflection* r = message->GetReflection();
    absl::InlinedVector<int, 16> seen;  // field numbers read in this object
    SkipSpace();
    if (Peek() == '}') {
      ++pos_;
      return absl::OkStatus();
    }
    while (true) {
      SkipSpace();
      if (Peek() != '"') return Error("expected a quoted key");
      absl::string_view key;
      if (absl::Status s = String(&key); !s.ok()) return s;
      const FieldPlan* field = plan.Find(std::string_view(key.data(), key.size()));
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
      if (absl::Status s = Member(message, r, *field, depth); !s.ok()) return s;
      path_.pop_back();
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

  // The value of `plan.field` in `message` (whose reflection is `r`), at its first
  // character.
  absl::Status Member(Message* message, const Reflection* r, const FieldPlan& plan, int depth) {
    if (plan.kind == Kind::kMap) {
      return AtField("map fields are not supported");
    }
    if (!plan.well_known_name.empty()) {
      return AtField(absl::StrCat("well-known type ", plan.well_known_name, " is not supported"));
    }
    if (Literal("null")) return absl::OkStatus();  // not set; for a repeated field, empty
    if (const google::protobuf::OneofDescriptor* oneof = plan.real_oneof;
        oneof != nullptr && r->HasOneof(*message, oneof)) {
      return AtField(absl::StrCat("oneof ", oneof->name(), " already has a value"));
    }
    if (!plan.repeated) return Single(message, r, plan, depth);
    if (Peek() != '[') return Error("a repeated field needs a JSON array");
    ++pos_;
    SkipSpace();
    if (Peek() == ']') {
      ++pos_;
      return absl::OkStatus();
    }
    for (int index = 0;; ++index) {
      SkipSpace();
      if (!Literal("null")) {  // protobuf skips null elements
        path_.back().index = index;
        if (absl::Status s = Single(message, r, plan, depth); !s.ok()) return s;
        path_.back().index = -1;
      }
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

  // One value (singular, or appended to a repeated field), not null.
  absl::Status Single(Message* message, const Reflection* r, const FieldPlan& plan, int depth) {
    const FieldDescriptor* field = plan.field;
    const bool rep = plan.repeated;
    const char c = Peek();
    if (plan.kind == Kind::kMessage) {
      if (c != '{') {
        if (c != '[' && c != '"' && c != '-' && !(c >= '0' && c <= '9') && c != 't' && c != 'f') {
          return Error(AtEnd() ? "unexpected end of input" : "unexpected character");
        }
        return BadValue(Shown(),
                        absl::StrCat("type.googleapis.com/", field->message_type()->full_name()));
      }
      return Object(rep ? r->AddMessage(message, field) : r->MutableMessage(message, field),
                    *plan.message, depth + 1);
    }
    // A scalar: a number, a string or a literal.
    absl::string_view text;  // the number's text, or the string's content
    bool quoted = false;
    const std::size_t begin = pos_;
    if (c == '"') {
      if (absl::Status s = String(&text); !s.ok()) return s;
      quoted = true;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      if (absl::Status s = Number(); !s.ok()) return s;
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
      switch (e) {
        case '"':
          buf.push_back('"');
          break;
        case '\\':
          buf.push_back('\\');
          break;
        case '/':
          buf.push_back('/');
          break;
        case 'b':
          buf.push_back('\b');
          break;
        case 'f':
          buf.push_back('\f');
          break;
        case 'n':
          buf.push_back('\n');
          break;
        case 'r':
          buf.push_back('\r');
          break;
        case 't':
          buf.push_back('\t');
          break;
        case 'u': {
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
          break;
        }
        default:
          --pos_;
          return Error("bad escape");
      }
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
  const absl::Status s = WithPlan(message->GetDescriptor(), [&](const MessagePlan& plan) {
    return Reader(absl::string_view(json.data(), json.size())).Read(message, plan);
  });
  if (!s.ok()) {
    message->Clear();
    // Keeps the field an error names (AtField), for the body's "field" and BadRequest.
    return InvalidFieldError(
        ErrorField(s), absl::StrCat("request body is not valid JSON for ",
                                    message->GetDescriptor()->full_name(), ": ", s.message()));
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
// declaration order (set scalars of oneofs last, by number); scalars without presence
// always; unset message fields and unset fields with presence left out; doubles as
// SimpleDtoa (%.15g, or %.17g when that does not round-trip); 32-bit integers and bools
// bare, 64-bit integers quoted; enums by name (by number when unknown); strings of plain
// characters as they are. Anything else (a float, a map, a well-known type, a non-finite
// double, a string needing escapes) makes it return false and protobuf prints the whole
// message. json_test compares the two on
// seeded random messages of every response type.
// Appends `digits` (d1 d2 ... dk, no trailing zeros) times 10^(exp10 - k + 1), that is
// d1.d2...dk x 10^exp10, as printf's %.Pg prints it when the value rounded to P >= k
// significant digits is those digits: fixed notation when -4 <= exp10 < P, else
// scientific with a sign and at least two exponent digits; trailing zeros never printed.
void AppendAsG(std::string* out, bool negative, std::string_view digits, int exp10, int p) {
  // Composed on the stack, appended once: at most 17 digits, "-", "0.0000" or "e-308".
  char buf[48];
  char* o = buf;
  if (negative) *o++ = '-';
  const int k = static_cast<int>(digits.size());
  const auto put = [&o](std::string_view t) {
    std::memcpy(o, t.data(), t.size());
    o += t.size();
  };
  if (exp10 < -4 || exp10 >= p) {
    *o++ = digits[0];
    if (k > 1) {
      *o++ = '.';
      put(digits.substr(1));
    }
    *o++ = 'e';
    *o++ = exp10 < 0 ? '-' : '+';
    const int e = exp10 < 0 ? -exp10 : exp10;
    if (e < 10) *o++ = '0';
    o = std::to_chars(o, buf + sizeof(buf), e).ptr;
  } else if (exp10 < 0) {
    put("0.");
    for (int i = 0; i < -exp10 - 1; ++i) *o++ = '0';
    put(digits);
  } else if (k <= exp10 + 1) {
    put(digits);
    for (int i = 0; i < exp10 + 1 - k; ++i) *o++ = '0';
  } else {
    put(digits.substr(0, static_cast<std::size_t>(exp10 + 1)));
    *o++ = '.';
    put(digits.substr(static_cast<std::size_t>(exp10 + 1)));
  }
  out->append(buf, o);
}

// SimpleDtoa by exact integer arithmetic, for normal doubles with 10^-11 <= |v| < 2^127
// (every double a response usually holds). With |v| = m 2^e (2^52 <= m < 2^53) and its
// decimal exponent E (10^E <= |v| < 10^(E+1)):
// - R15 = |v| 10^(14-E) rounded half to even is what %.15g prints (glibc rounds the exact
//   value so), and R17 likewise with 10^(16-E) for %.17g;
// - %.15g reads back as v (strtod rounds to nearest, ties to even) exactly when
//   R15 10^(E-14) lies inside v's rounding interval: between the midpoints to the
//   neighbouring doubles, (4m - 2) 2^(e-2) and (4m + 2) 2^(e-2) (the lower one
//   (4m - 1) 2^(e-2) when m = 2^52 above the smallest exponent), the midpoints included
//   when m is even.
// All of it fits 128-bit integers in that range: |v| 10^p is m 5^p 2^(e+p) with
// 5^p < 2^63 for p <= 27, or m 2^e / 10^-p with m 2^e < 2^127.
using U128 = unsigned __int128;

constexpr std::array<uint64_t, 28> kPow5 = [] {
  std::array<uint64_t, 28> t{};
  t[0] = 1;
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = t[i - 1] * 5;  // 5^27 < 2^63
  return t;
}();

constexpr std::array<U128, 31> kPow5Wide = [] {
  std::array<U128, 31> t{};
  t[0] = 1;
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = t[i - 1] * 5;  // 5^30 < 2^70
  return t;
}();

constexpr std::array<U128, 39> kPow10 = [] {
  std::array<U128, 39> t{};
  t[0] = 1;
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = t[i - 1] * 10;  // 10^38 < 2^127
  return t;
}();

// What was cut off by a floor, compared with one half.
enum class Rest { kZero, kBelowHalf, kHalf, kAboveHalf };

// floor(m 2^e 10^p) and its Rest. False when that does not fit 128 bits.
bool ScaleBy10(uint64_t m, int e, int p, U128* floor, Rest* rest) {
  if (p >= 0) {
    if (p > 30) return false;
    const U128 n = U128{m} * kPow5Wide[static_cast<std::size_t>(p)];  // < 2^123
    const int t = e + p;
    if (t >= 0) {
      if (t > 20) return false;  // n 2^t < 2^128
      *floor = n << t;
      *rest = Rest::kZero;
      return true;
    }
    const int shift = -t;
    if (shift > 120) return false;
    *floor = n >> shift;
    const U128 r = n - (*floor << shift);
    const U128 one_half = U128{1} << (shift - 1);
    *rest = r == 0          ? Rest::kZero
            : r < one_half  ? Rest::kBelowHalf
            : r == one_half ? Rest::kHalf
                            : Rest::kAboveHalf;
    return true;
  }
  if (-p > 38 || e > 74 || e < -3) return false;  // |v| >= 10^15 here, so e >= -3
  const U128 num = U128{m} << (e > 0 ? e : 0);    // < 2^127
  const U128 den = kPow10[static_cast<std::size_t>(-p)] << (e < 0 ? -e : 0);
  *floor = num / den;
  const U128 r = num - *floor * den;
  *rest = r == 0         ? Rest::kZero
          : 2 * r < den  ? Rest::kBelowHalf
          : 2 * r == den ? Rest::kHalf
                         : Rest::kAboveHalf;
  return true;
}

// floor(f / div) (div = 10 or 100) and its Rest, from f's own.
template <class Int>
void DropDigits(Int f, Rest rest, unsigned div, Int* out, Rest* out_rest) {
  *out = f / div;
  const unsigned d = static_cast<unsigned>(f - *out * div);
  const unsigned half = div / 2;
  if (d > half) {
    *out_rest = Rest::kAboveHalf;
  } else if (d < half) {
    *out_rest = d == 0 && rest == Rest::kZero ? Rest::kZero : Rest::kBelowHalf;
  } else {
    *out_rest = rest == Rest::kZero ? Rest::kHalf : Rest::kAboveHalf;
  }
}

// floor plus one when its Rest rounds up (half to even).
uint64_t RoundHalfEven(uint64_t f, Rest rest) {
  return f + ((rest == Rest::kAboveHalf || (rest == Rest::kHalf && (f & 1) != 0)) ? 1 : 0);
}

// The sign of r 10^-p - mid 2^(e-2), or false when that does not fit 128 bits.
bool CompareWithMidpoint(uint64_t r, int p, uint64_t mid, int e, int* sign) {
  U128 left = r, right = mid;  // to be scaled to a common unit
  if (p >= 0) {
    // r vs mid 5^p 2^(e-2+p)
    if (p > 27) return false;
    right *= kPow5[static_cast<std::size_t>(p)];  // < 2^118
    const int z = e - 2 + p;
    if (z > 9 || z < -70) return false;
    if (z >= 0) {
      right <<= z;
    } else {
      left <<= -z;  // r < 2^57
    }
  } else {
    // r 10^-p vs mid 2^(e-2)
    if (-p > 38 || e > 74) return false;
    left *= kPow10[static_cast<std::size_t>(-p)];  // ~ |v| < 2^127
    if (e >= 2) {
      right <<= (e - 2);
    } else {
      if (2 - e > 5) return false;
      left <<= (2 - e);
    }
  }
  *sign = left < right ? -1 : left == right ? 0 : 1;
  return true;
}

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Appends the %.Pg text of digits `r` (an integer of P digits, or 10^P after a carry)
// at decimal exponent `exp10`.
void AppendRounded(std::string* out, bool negative, uint64_t r, int exp10, int p) {
  // The digits, four at a time from the right.
  char buf[24];
  char* first = buf + sizeof(buf);
  while (r >= 10000) {
    const uint64_t q = r / 10000;
    const auto four = static_cast<unsigned>(r - q * 10000);
    first -= 4;
    std::memcpy(first, &kDigitPairs[2 * (four / 100)], 2);
    std::memcpy(first + 2, &kDigitPairs[2 * (four % 100)], 2);
    r = q;
  }
  do {
    *--first = static_cast<char>('0' + r % 10);
    r /= 10;
  } while (r != 0);
  int k = static_cast<int>(buf + sizeof(buf) - first);
  if (k > p) ++exp10;  // 10^P: "1" one decade up
  while (k > 1 && first[k - 1] == '0') --k;
  AppendAsG(out, negative, std::string_view(first, static_cast<std::size_t>(k)), exp10, p);
}

// SimpleDtoa's text of `v` by the integer method above; false (nothing appended) outside
// its range.
bool AppendDoubleExactly(std::string* out, double v) {
  uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof(bits));
  const int biased = static_cast<int>((bits >> 52) & 0x7FF);
  if (biased == 0 || biased == 0x7FF) return false;
  const uint64_t m = (bits & ((uint64_t{1} << 52) - 1)) | (uint64_t{1} << 52);
  const int e = biased - 1075;
  if (e > 74) return false;
  // E: floor(log2 |v|) log10(2) less one is E - 3 .. E, so floor(|v| 10^(16-E)) is found
  // by dropping at most three digits of floor(|v| 10^(16-that)) (below 10^20).
  int exp10 = static_cast<int>((static_cast<int64_t>(biased - 1023) * 1262611) >> 22) - 1;
  U128 wide = 0;
  Rest rest17 = Rest::kZero;
  if (!ScaleBy10(m, e, 16 - exp10, &wide, &rest17) || wide < kPow10[16]) return false;
  while (wide >= (U128{1} << 64)) {
    DropDigits<U128>(wide, rest17, 10, &wide, &rest17);
    ++exp10;
  }
  auto f17 = static_cast<uint64_t>(wide);
  while (f17 >= 100'000'000'000'000'000u) {
    DropDigits<uint64_t>(f17, rest17, 10, &f17, &rest17);
    ++exp10;
  }
  if (exp10 < -11) return false;  // the range stated above
  uint64_t f15 = 0;
  Rest rest15 = Rest::kZero;
  DropDigits<uint64_t>(f17, rest17, 100, &f15, &rest15);
  const uint64_t r15 = RoundHalfEven(f15, rest15);
  // Does R15 10^(E-14) read back as v? In units of 10^(E-16) it is r15 * 100, v is f17 plus
  // a fraction, and the midpoints lie less than 10^17 / 2^53 < 11.2 units from v.
  const uint64_t scaled = r15 * 100;
  const uint64_t distance = scaled > f17 ? scaled - f17 : f17 - scaled;
  bool round_trips = false;
  if (distance == 0 && rest17 == Rest::kZero) {
    round_trips = true;  // v is that decimal
  } else if (distance < 14) {
    const bool asymmetric = m == (uint64_t{1} << 52) && biased > 1;
    int below = 0, above = 0;
    if (!CompareWithMidpoint(r15, 14 - exp10, asymmetric ? 4 * m - 1 : 4 * m - 2, e, &below) ||
        !CompareWithMidpoint(r15, 14 - exp10, 4 * m + 2, e, &above)) {
      return false;
    }
    const bool even = (m & 1) == 0;
    round_trips = (below > 0 || (below == 0 && even)) && (above < 0 || (above == 0 && even));
  }
  const bool negative = (bits >> 63) != 0;
  if (round_trips) {
    AppendRounded(out, negative, r15, exp10, 15);
  } else {
    AppendRounded(out, negative, RoundHalfEven(f17, rest17), exp10, 17);
  }
  return true;
}

// protobuf's SimpleDtoa (%.15g when that reads back as `v`, else %.17g), the same text.
// In AppendDoubleExactly's range, by it; elsewhere from the shortest round-trip digits
// (std::to_chars, Ryu):
// - k <= 15 shortest digits: the value rounded to 15 digits is those digits (a 15-digit
//   step is wider than a double's ulp, so the nearest 15-digit number is the one within
//   half an ulp), and %.15g reads back;
// - k = 17: %.15g cannot read back (else k <= 15), and the nearest 17-digit number lies
//   within the rounding interval (a 17-digit half step is below a quarter ulp), so the
//   shortest 17 digits, the correctly rounded ones Ryu picks, are %.17g's;
// - k = 16: %.17g is not derivable from them; std::to_chars with precision 17 prints it
//   (Ryu printf: exact, several times slower);
// - subnormals (an ulp wider than a 15-digit step): SimpleDtoa's own two steps.
// json_test checks this against printf on 700 000 doubles of every kind (and their
// negatives), and against protobuf's own printer on random messages.
bool AppendDouble(std::string* out, double v) {
  if (!std::isfinite(v)) return false;
  if (v == 0.0) {
    out->append(std::signbit(v) ? "-0" : "0");
    return true;
  }
  if (AppendDoubleExactly(out, v)) return true;
  char buf[40];
  if (std::fabs(v) < std::numeric_limits<double>::min()) {
    // Subnormal: fewer than 15 significant digits of precision, so the argument above
    // fails (5e-324 is shortest, %.15g prints 4.94065645841247e-324): SimpleDtoa itself.
    auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 15);
    double back = 0.0;
    std::from_chars(buf, end, back);
    if (ec != std::errc() || back != v) {
      end = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 17).ptr;
    }
    out->append(buf, end);
    return true;
  }
  const char* end = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::scientific).ptr;
  // buf: [-]d[.ddd]e(+|-)XX
  const char* p = buf;
  const bool negative = *p == '-';
  if (negative) ++p;
  char digits[20];
  int k = 0;
  for (; p < end && *p != 'e'; ++p) {
    if (*p != '.') digits[k++] = *p;
  }
  ++p;  // 'e'
  const bool exp_negative = *p == '-';
  int exp10 = 0;
  for (++p; p < end; ++p) exp10 = exp10 * 10 + (*p - '0');
  if (exp_negative) exp10 = -exp10;
  if (k == 16) {
    out->append(buf, std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 17).ptr);
    return true;
  }
  AppendAsG(out, negative, std::string_view(digits, static_cast<std::size_t>(k)), exp10,
            k <= 15 ? 15 : 17);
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

bool AppendMessage(std::string* out, const Message& m, const MessagePlan& plan, int depth);

template <class Int>
void AppendInteger(std::string* out, Int v, bool quoted) {
  char buf[24];
  char* p = buf;
  if (quoted) *p++ = '"';
  p = std::to_chars(p, buf + sizeof(buf), v).ptr;
  if (quoted) *p++ = '"';
  out->append(buf, p);
}

// Element `index` of repeated `f.field` in `m` (whose reflection is `r`), or singular
// `f.field` when index < 0.
bool AppendValue(std::string* out, const Message& m, const Reflection* r, const FieldPlan& f,
                 int index, int depth) {
  const FieldDescriptor* d = f.field;
  const bool rep = index >= 0;
  switch (f.kind) {
    case Kind::kDouble:
      return AppendDouble(out, rep ? r->GetRepeatedDouble(m, d, index) : r->GetDouble(m, d));
    case Kind::kUInt32:
      AppendInteger(out, rep ? r->GetRepeatedUInt32(m, d, index) : r->GetUInt32(m, d), false);
      return true;
    case Kind::kInt32:
      AppendInteger(out, rep ? r->GetRepeatedInt32(m, d, index) : r->GetInt32(m, d), false);
      return true;
    case Kind::kUInt64:
      AppendInteger(out, rep ? r->GetRepeatedUInt64(m, d, index) : r->GetUInt64(m, d), true);
      return true;
    case Kind::kInt64:
      AppendInteger(out, rep ? r->GetRepeatedInt64(m, d, index) : r->GetInt64(m, d), true);
      return true;
    case Kind::kBool:
      out->append((rep ? r->GetRepeatedBool(m, d, index) : r->GetBool(m, d)) ? "true" : "false");
      return true;
    case Kind::kEnum: {
      const int v = rep ? r->GetRepeatedEnumValue(m, d, index) : r->GetEnumValue(m, d);
      const int64_t slot = static_cast<int64_t>(v) - f.enum_min;
      if (slot >= 0 && slot < static_cast<int64_t>(f.enum_names.size()) &&
          !f.enum_names[static_cast<std::size_t>(slot)].empty()) {
        out->append(f.enum_names[static_cast<std::size_t>(slot)]);
        return true;
      }
      const google::protobuf::EnumValueDescriptor* e = d->enum_type()->FindValueByNumber(v);
      if (e == nullptr) {
        AppendInteger(out, v, false);
        return true;
      }
      return AppendPlainString(out, e->name());
    }
    case Kind::kString: {
      std::string scratch;
      const std::string& v = rep ? r->GetRepeatedStringReference(m, d, index, &scratch)
                                 : r->GetStringReference(m, d, &scratch);
      return AppendPlainString(out, v);
    }
    case Kind::kMessage:
      return AppendMessage(out, rep ? r->GetRepeatedMessage(m, d, index) : r->GetMessage(m, d),
                           *f.message, depth + 1);
    case Kind::kFloat:
    case Kind::kBytes:
    case Kind::kMap:
      break;
  }
  return false;
}

bool AppendField(std::string* out, const Message& m, const Reflection* r, const FieldPlan& f,
                 bool* first, int depth) {
  if (f.kind == Kind::kMap) return false;
  if (!*first) out->push_back(',');
  *first = false;
  out->append(f.key);
  if (!f.repeated) return AppendValue(out, m, r, f, -1, depth);
  out->push_back('[');
  const int n = r->FieldSize(m, f.field);
  for (int k = 0; k < n; ++k) {
    if (k > 0) out->push_back(',');
    if (!AppendValue(out, m, r, f, k, depth)) return false;
  }
  out->push_back(']');
  return true;
}

// `m`, of the type `plan` describes.
bool AppendMessage(std::string* out, const Message& m, const MessagePlan& plan, int depth) {
  if (depth > 16 || plan.well_known) return false;
  const Reflection* r = m.GetReflection();
  out->push_back('{');
  bool first = true;
  // protobuf's order (DefaultValueObjectWriter's tree): the fields in declaration order
  // (an unset message field left out), except the scalar members of oneofs (proto3
  // `optional` included), which follow when set, by field number.
  for (std::size_t i = 0; i < plan.first_oneof; ++i) {
    const FieldPlan& f = *plan.print_order[i];
    if (f.kind == Kind::kMessage && !f.repeated && !r->HasField(m, f.field)) continue;
    if (!AppendField(out, m, r, f, &first, depth)) return false;
  }
  for (std::size_t i = plan.first_oneof; i < plan.print_order.size(); ++i) {
    const FieldPlan& f = *plan.print_order[i];
    if (!r->HasField(m, f.field)) continue;
    if (!AppendField(out, m, r, f, &first, depth)) return false;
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
  return WithPlan(message.GetDescriptor(), [&](const MessagePlan& plan) {
    // One allocation for the usual answer: the longest text of this type so far.
    out->reserve(plan.size_hint.load(std::memory_order_relaxed));
    if (!AppendMessage(out, message, plan, 0)) return false;
    if (out->size() > plan.size_hint.load(std::memory_order_relaxed) &&
        out->size() <= kMaxSizeHint) {
      plan.size_hint.store(out->size(), std::memory_order_relaxed);
    }
    return true;
  });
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

JsonObject& JsonObject::Add(std::string_view key, bool value) {
  Key(key);
  out_ += value ? "true" : "false";
  return *this;
}

JsonObject& JsonObject::AddDouble(std::string_view key, double value, int digits) {
  Key(key);
  if (std::isfinite(value)) {
    absl::StrAppendFormat(&out_, "%.*g", digits, value);
  } else {
    out_ += "null";
  }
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
