// SPDX-License-Identifier: Apache-2.0
#include "api/json/printer.h"

#include <charconv>
#include <cstdint>
#include <string>

#include "api/json/double_format.h"
#include "google/protobuf/descriptor.h"

namespace evasion::api::json_internal {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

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
// message. printer_test compares the two on seeded random messages of every response type.

// ToJson reserves at most this much ahead (larger answers grow as they are written).
constexpr std::size_t kMaxSizeHint = 64 * 1024;

bool AppendPlainString(std::string* out, const std::string& s) {
  for (char c : s) {
    if (!IsPlainChar(c)) return false;
  }
  out->push_back('"');
  out->append(s);
  out->push_back('"');
  return true;
}

bool AppendMessage(std::string* out, const Message& m, const MessageTable& table, int depth);

template <class Int>
bool AppendInteger(std::string* out, Int v, bool quoted) {
  char buf[24];
  char* p = buf;
  if (quoted) *p++ = '"';
  p = std::to_chars(p, buf + sizeof(buf), v).ptr;
  if (quoted) *p++ = '"';
  out->append(buf, p);
  return true;
}

// Element `index` of repeated `f.field` in `m` (whose reflection is `r`), or singular
// `f.field` when index < 0.
bool AppendValue(std::string* out, const Message& m, const Reflection* r, const FieldTable& f,
                 int index, int depth) {
  const FieldDescriptor* d = f.field;
  const bool rep = index >= 0;
  switch (f.kind) {
    case Kind::kDouble:
      return AppendDouble(out, rep ? r->GetRepeatedDouble(m, d, index) : r->GetDouble(m, d));
    case Kind::kUInt32:
      return AppendInteger(out, rep ? r->GetRepeatedUInt32(m, d, index) : r->GetUInt32(m, d),
                           false);
    case Kind::kInt32:
      return AppendInteger(out, rep ? r->GetRepeatedInt32(m, d, index) : r->GetInt32(m, d), false);
    case Kind::kUInt64:
      return AppendInteger(out, rep ? r->GetRepeatedUInt64(m, d, index) : r->GetUInt64(m, d), true);
    case Kind::kInt64:
      return AppendInteger(out, rep ? r->GetRepeatedInt64(m, d, index) : r->GetInt64(m, d), true);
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

bool AppendField(std::string* out, const Message& m, const Reflection* r, const FieldTable& f,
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

// `m`, of the type `table` describes.
bool AppendMessage(std::string* out, const Message& m, const MessageTable& table, int depth) {
  if (depth > 16 || table.well_known) return false;
  const Reflection* r = m.GetReflection();
  out->push_back('{');
  bool first = true;
  // protobuf's order (DefaultValueObjectWriter's tree): the fields in declaration order
  // (an unset message field left out), except the scalar members of oneofs (proto3
  // `optional` included), which follow when set, by field number.
  for (std::size_t i = 0; i < table.first_oneof; ++i) {
    const FieldTable& f = *table.print_order[i];
    if (f.kind == Kind::kMessage && !f.repeated && !r->HasField(m, f.field)) continue;
    if (!AppendField(out, m, r, f, &first, depth)) return false;
  }
  for (std::size_t i = table.first_oneof; i < table.print_order.size(); ++i) {
    const FieldTable& f = *table.print_order[i];
    if (!r->HasField(m, f.field)) continue;
    if (!AppendField(out, m, r, f, &first, depth)) return false;
  }
  out->push_back('}');
  return true;
}

}  // namespace

bool PrintJson(const google::protobuf::Message& message, const MessageTable& table,
               std::string* out) {
  out->clear();
  // One allocation for the usual answer: the longest text of this type so far.
  out->reserve(table.size_hint.load(std::memory_order_relaxed));
  if (!AppendMessage(out, message, table, 0)) return false;
  if (out->size() > table.size_hint.load(std::memory_order_relaxed) &&
      out->size() <= kMaxSizeHint) {
    table.size_hint.store(out->size(), std::memory_order_relaxed);
  }
  return true;
}

}  // namespace evasion::api::json_internal
