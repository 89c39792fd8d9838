// SPDX-License-Identifier: Apache-2.0
#include "api/json/field_tables.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace evasion::api::json_internal {

using google::protobuf::FieldDescriptor;

namespace {

// The Kind of each FieldDescriptor::CppType, by its number (strings, enums and messages
// are refined in Fill).
static_assert(FieldDescriptor::CPPTYPE_INT32 == 1 && FieldDescriptor::CPPTYPE_UINT64 == 4 &&
              FieldDescriptor::CPPTYPE_DOUBLE == 5 && FieldDescriptor::CPPTYPE_BOOL == 7 &&
              FieldDescriptor::CPPTYPE_MESSAGE == 10 && FieldDescriptor::MAX_CPPTYPE == 10);
constexpr Kind kKindOfCppType[] = {
    Kind::kDouble,  // (no CppType 0)
    Kind::kInt32,  Kind::kInt64, Kind::kUInt32, Kind::kUInt64, Kind::kDouble,
    Kind::kFloat,  Kind::kBool,  Kind::kEnum,   Kind::kString, Kind::kMessage,
};

}  // namespace

const MessageTable* TableSet::Build(const google::protobuf::Descriptor* d) {
  auto it = tables_.find(d);
  if (it != tables_.end()) return it->second.get();
  // Registered before its fields, so a type that contains itself finds its own table.
  MessageTable* p = (tables_[d] = std::make_unique<MessageTable>()).get();
  p->descriptor = d;
  p->well_known = d->well_known_type() != google::protobuf::Descriptor::WELLKNOWNTYPE_UNSPECIFIED;
  p->fields.resize(static_cast<std::size_t>(d->field_count()));
  for (int i = 0; i < d->field_count(); ++i) {
    Fill(d->field(i), &p->fields[static_cast<std::size_t>(i)]);
  }
  for (const FieldTable& f : p->fields) {
    if (!f.appended) p->print_order.push_back(&f);
  }
  p->first_oneof = p->print_order.size();
  for (const FieldTable& f : p->fields) {
    if (f.appended) p->print_order.push_back(&f);
  }
  std::stable_sort(p->print_order.begin() + static_cast<std::ptrdiff_t>(p->first_oneof),
                   p->print_order.end(), [](const FieldTable* a, const FieldTable* b) {
                     return a->field->number() < b->field->number();
                   });
  for (const FieldTable& f : p->fields) {
    p->by_name.emplace_back(f.field->name(), &f);
    p->by_json_name.emplace_back(f.field->json_name(), &f);
  }
  for (auto* table : {&p->by_name, &p->by_json_name}) {
    std::stable_sort(table->begin(), table->end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  return p;
}

void TableSet::Fill(const FieldDescriptor* f, FieldTable* out) {
  out->field = f;
  out->repeated = f->is_repeated();
  out->appended =
      f->containing_oneof() != nullptr && f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE;
  out->real_oneof = f->real_containing_oneof();
  out->key = absl::StrCat("\"", f->name(), "\":");
  out->kind = kKindOfCppType[f->cpp_type()];
  switch (f->cpp_type()) {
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
    default:  // numbers and bools: kKindOfCppType's
      break;
  }
}

TableCache& TableCache::Instance() {
  static TableCache* const cache = new TableCache;  // never destroyed: used until exit
  return *cache;
}

const MessageTable* TableCache::Get(const google::protobuf::Descriptor* d) {
  const std::size_t h = Hash(d);
  for (std::size_t i = 0; i < kSlots; ++i) {
    const MessageTable* p = slots_[(h + i) % kSlots].load(std::memory_order_acquire);
    if (p == nullptr) break;
    if (p->descriptor == d) return p;
  }
  std::lock_guard<std::mutex> lock(mu_);
  const MessageTable* p = set_.Build(d);
  // The table stays at most half full; past that, the types left out take the mutex.
  if (published_ < kSlots / 2) {
    std::size_t i = h;
    while (true) {
      const MessageTable* q = slots_[i % kSlots].load(std::memory_order_relaxed);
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

}  // namespace evasion::api::json_internal
