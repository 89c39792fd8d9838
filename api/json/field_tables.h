// SPDX-License-Identifier: Apache-2.0
// The field tables of the JSON reader and printer: what they need of a message type,
// resolved once per Descriptor instead of once per field per call (each field's kind,
// presence and oneof, its key quoted for printing, the table of its message type, enum
// names by number, the field names sorted for lookup). TableCache holds the tables of the
// generated pool's types for the process: built under a mutex, then read without a lock,
// so it is thread-safe; a TableSet alone is not. Internal to api/json; implements no lemma.
#ifndef EVASION_API_JSON_FIELD_TABLES_H_
#define EVASION_API_JSON_FIELD_TABLES_H_

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "google/protobuf/descriptor.h"

namespace evasion::api::json_internal {

// What the reader and the printer need of a message type, resolved once per Descriptor
// instead of once per field per call: each field's kind, presence and oneof, its key
// quoted for printing, the table of its message type, enum names by number, and the
// field names sorted for lookup. Built under a mutex; found without one (TableCache).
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

struct MessageTable;

struct FieldTable {
  const google::protobuf::FieldDescriptor* field = nullptr;
  Kind kind = Kind::kDouble;
  bool repeated = false;
  // A scalar in a oneof (proto3 `optional` included): protobuf prints it after the other
  // fields, by number, when set. (A message in a oneof keeps its place.)
  bool appended = false;
  const google::protobuf::OneofDescriptor* real_oneof = nullptr;
  std::string key;                        // "name": as printed
  const MessageTable* message = nullptr;  // kMessage: the table of its type
  // kMessage of a google.protobuf.* type: that type's full name (the reader rejects it).
  std::string well_known_name;
  // kEnum: for numbers enum_min .. enum_min + size - 1, the value's name quoted ("" when
  // no value has that number or its name is not plain: the printer then asks the enum).
  int enum_min = 0;
  std::vector<std::string> enum_names;
};

struct MessageTable {
  const google::protobuf::Descriptor* descriptor = nullptr;
  bool well_known = false;         // a google.protobuf well-known type: left to protobuf
  std::vector<FieldTable> fields;  // declaration order
  // protobuf's printing order: the fields in declaration order except the `appended`
  // ones, then (from first_oneof on) those by field number, printed when set.
  std::vector<const FieldTable*> print_order;
  std::size_t first_oneof = 0;
  // (name, field) and (json_name, field), sorted by name, declaration order among equals.
  std::vector<std::pair<std::string_view, const FieldTable*>> by_name;
  std::vector<std::pair<std::string_view, const FieldTable*>> by_json_name;
  // The longest compact text printed for this type so far (capped): ToJson reserves it.
  mutable std::atomic<std::size_t> size_hint{0};

  // The field named `key` (its proto name first, else its JSON name), or nullptr.
  const FieldTable* Find(std::string_view key) const {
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

// Characters protobuf's JSON escaping leaves as they are (a conservative subset): the
// printer writes strings and enum names of these characters itself.
inline bool IsPlainChar(char c) {
  if (std::isalnum(static_cast<unsigned char>(c))) return true;
  static constexpr std::string_view kPlain = " .,:;-_()[]{}/+*!?#%^|~@$";
  return kPlain.find(c) != std::string_view::npos;
}

// Owns tables; builds the table of a type and of every type it reaches. Not thread-safe.
class TableSet {
 public:
  const MessageTable* Build(const google::protobuf::Descriptor* d);

 private:
  void Fill(const google::protobuf::FieldDescriptor* f, FieldTable* out);

  std::map<const google::protobuf::Descriptor*, std::unique_ptr<MessageTable>> tables_;
};

// The tables of the generated pool's types, shared by all threads. Lookups read a fixed
// open-addressing table of atomic pointers (no lock); a miss builds the table under the
// mutex and publishes it there. Types of other pools are never cached (their descriptors
// may be freed and their addresses reused): WithTable builds those for the one call.
class TableCache {
 public:
  static TableCache& Instance();

  const MessageTable* Get(const google::protobuf::Descriptor* d);

 private:
  static constexpr std::size_t kSlots = 256;
  static std::size_t Hash(const google::protobuf::Descriptor* d) {
    return static_cast<std::size_t>(
        (reinterpret_cast<std::uintptr_t>(d) >> 4) * 0x9E3779B97F4A7C15ull >> 56);
  }

  std::atomic<const MessageTable*> slots_[kSlots] = {};
  std::mutex mu_;
  TableSet set_;               // guarded by mu_
  std::size_t published_ = 0;  // guarded by mu_
};

// Calls fn(table of d) and returns its result.
template <class Fn>
auto WithTable(const google::protobuf::Descriptor* d, Fn fn) {
  if (d->file()->pool() == google::protobuf::DescriptorPool::generated_pool()) {
    return fn(*TableCache::Instance().Get(d));
  }
  TableSet local;
  return fn(*local.Build(d));
}

}  // namespace evasion::api::json_internal

#endif  // EVASION_API_JSON_FIELD_TABLES_H_
