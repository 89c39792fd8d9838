// SPDX-License-Identifier: Apache-2.0
// Test-only helpers of the api/json tests: seeded random messages of any type, filled by
// reflection with awkward values, and the normalisations the comparisons with protobuf
// need. Header-only; thread-safe (the caller owns the generator).
#ifndef EVASION_API_JSON_TEST_UTIL_H_
#define EVASION_API_JSON_TEST_UTIL_H_

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"

namespace evasion::api::testing {

// Doubles that print in every way: zeros of both signs, short decimals, powers of 2 from
// 2^-1000 to 2^999, subnormals, near 1e15, any finite bit pattern.
inline double AwkwardDouble(std::mt19937_64& rng) {
  switch (rng() % 8) {
    case 0:
      return 0.0;
    case 1:
      return -0.0;
    case 2:
      return 0.1 * static_cast<double>(rng() % 100);
    case 3:
      return std::ldexp(1.0, static_cast<int>(rng() % 2000) - 1000);
    case 4:
      return std::numeric_limits<double>::denorm_min() * static_cast<double>(rng() % 5 + 1);
    case 5:
      return 1e15 + static_cast<double>(rng() % 100);
    case 6: {
      uint64_t bits = rng();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return std::isfinite(d) ? d : 1.5;
    }
    default:
      return static_cast<double>(rng() >> 11) * 0x1.0p-53 * 100.0;
  }
}

// Fills every field of `m` (and of its sub-messages, to depth 3) by reflection with
// awkward values: doubles of every magnitude, 64-bit integers, enum names and unknown
// enum numbers, plain strings and, with `escapes`, strings protobuf must escape; fields
// with presence and sub-messages sometimes unset, repeated fields of 0 to 4 elements.
inline void FillRandomly(google::protobuf::Message* m, std::mt19937_64& rng, bool escapes,
                         int depth = 0) {
  const google::protobuf::Descriptor* d = m->GetDescriptor();
  const google::protobuf::Reflection* r = m->GetReflection();
  using F = google::protobuf::FieldDescriptor;
  using R = google::protobuf::Reflection;
  auto string_value = [&] {
    static const char* kPlain[] = {"", "EXACT", "proven optimal (n = 12)", "a-b_c.d/e",
                                   "x, y: [1, 2]"};
    static const char* kEscaped[] = {"quote \" inside", "back\\slash", "tag <b>", "a & b",
                                     "line\nbreak",     "caf\xc3\xa9", "it's"};
    return escapes && rng() % 2 ? std::string(kEscaped[rng() % 7]) : std::string(kPlain[rng() % 5]);
  };
  for (int i = 0; i < d->field_count(); ++i) {
    const F* f = d->field(i);
    const int count = f->is_repeated() ? static_cast<int>(rng() % 5) : 1;
    if (!f->is_repeated() && (f->has_presence() || f->message_type()) && rng() % 3 == 0) continue;
    // Appends `v` to the field, or sets it, by the Reflection method for its type.
    auto put = [&](auto v, auto add, auto set) {
      f->is_repeated() ? (r->*add)(m, f, v) : (r->*set)(m, f, v);
    };
    for (int k = 0; k < count; ++k) {
      switch (f->cpp_type()) {
        case F::CPPTYPE_DOUBLE:
          put(AwkwardDouble(rng), &R::AddDouble, &R::SetDouble);
          break;
        case F::CPPTYPE_UINT32:
          put(static_cast<uint32_t>(rng() >> (rng() % 32)), &R::AddUInt32, &R::SetUInt32);
          break;
        case F::CPPTYPE_INT32:
          put(static_cast<int32_t>(rng()), &R::AddInt32, &R::SetInt32);
          break;
        case F::CPPTYPE_UINT64:
          put(uint64_t{rng() >> (rng() % 64)}, &R::AddUInt64, &R::SetUInt64);
          break;
        case F::CPPTYPE_INT64:
          put(static_cast<int64_t>(rng()), &R::AddInt64, &R::SetInt64);
          break;
        case F::CPPTYPE_BOOL:
          put(rng() % 2 == 0, &R::AddBool, &R::SetBool);
          break;
        case F::CPPTYPE_ENUM: {
          const google::protobuf::EnumDescriptor* e = f->enum_type();
          const int v = rng() % 5 == 0
                            ? 1000 + static_cast<int>(rng() % 7)
                            : e->value(static_cast<int>(rng() % e->value_count()))->number();
          f->is_repeated() ? r->AddEnumValue(m, f, v) : r->SetEnumValue(m, f, v);
          break;
        }
        case F::CPPTYPE_STRING: {
          const std::string v = string_value();
          f->is_repeated() ? r->AddString(m, f, v) : r->SetString(m, f, v);
          break;
        }
        case F::CPPTYPE_MESSAGE:
          // google.protobuf.* (google.rpc.Status's `repeated Any details`, in a batch
          // item's error): printed by protobuf, refused by ParseJson (no request holds
          // one), so left empty here; the details are tested in server/batch_test.cc.
          if (depth < 3 && !absl::StartsWith(f->message_type()->full_name(), "google.protobuf.")) {
            FillRandomly(f->is_repeated() ? r->AddMessage(m, f) : r->MutableMessage(m, f), rng,
                         escapes, depth + 1);
          }
          break;
        default:
          break;
      }
    }
  }
}

// Every -0.0 in `m` made +0.0 (protobuf reads "-0" as +0; this reader keeps the sign).
inline void PositiveZeros(google::protobuf::Message* m) {
  const google::protobuf::Reflection* r = m->GetReflection();
  for (int i = 0; i < m->GetDescriptor()->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* f = m->GetDescriptor()->field(i);
    if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*m, f); ++k) {
          if (r->GetRepeatedDouble(*m, f, k) == 0.0) r->SetRepeatedDouble(m, f, k, 0.0);
        }
      } else if (r->GetDouble(*m, f) == 0.0) {
        r->SetDouble(m, f, 0.0);
      }
    } else if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*m, f); ++k)
          PositiveZeros(r->MutableRepeatedMessage(m, f, k));
      } else if (r->HasField(*m, f)) {
        PositiveZeros(r->MutableMessage(m, f));
      }
    }
  }
}

// Doubles of every kind the printer treats differently: random bit patterns (mostly 16-
// and 17-digit shortest forms), short decimals (<= 15 digits), integers, powers of 2 and
// 10, subnormals, and the neighbours of %g's switch points 1e-5 and 1e15..1e17.
inline std::vector<double> DoublesOfEveryKind(int count, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> out;
  std::uniform_int_distribution<int> digits(1, 17), exp10(-30, 30), kind(0, 5);
  for (int i = 0; i < count; ++i) {
    double v = 0.0;
    switch (kind(rng)) {
      case 0: {  // any finite double
        do {
          const uint64_t bits = rng();
          std::memcpy(&v, &bits, sizeof(v));
        } while (!std::isfinite(v));
        break;
      }
      case 1: {  // a decimal of 1..17 digits at a scale 10^-30..10^30
        const int d = digits(rng);
        const auto mantissa = static_cast<double>(rng() % static_cast<uint64_t>(std::pow(10.0, d)));
        v = mantissa * std::pow(10.0, exp10(rng) - d);
        break;
      }
      case 2:  // integers, with 1..22 digits
        v = static_cast<double>(rng() >> (rng() % 60)) * (rng() % 2 == 0 ? 1.0 : 1e6);
        break;
      case 3:  // powers of 2 (subnormal to huge) and of 10
        v = rng() % 2 == 0 ? std::ldexp(1.0, static_cast<int>(rng() % 2098) - 1074)
                           : std::pow(10.0, static_cast<int>(rng() % 600) - 300);
        break;
      case 4: {  // the neighbours of %g's switch points
        static constexpr double kEdges[] = {1e-5, 1e-4, 1e14, 1e15, 1e16, 1e17, 0.1, 1.0};
        v = kEdges[rng() % 8];
        for (int steps = static_cast<int>(rng() % 5); steps > 0; --steps) {
          v = std::nextafter(v, rng() % 2 == 0 ? 0.0 : 1e300);
        }
        break;
      }
      default:  // subnormals
        v = std::ldexp(static_cast<double>(rng() % (uint64_t{1} << 52)), -1074);
        break;
    }
    out.push_back(rng() % 2 == 0 ? v : -v);
  }
  out.push_back(0.0);
  out.push_back(-0.0);
  out.push_back(std::numeric_limits<double>::max());
  out.push_back(std::numeric_limits<double>::min());
  out.push_back(std::numeric_limits<double>::denorm_min());
  return out;
}

}  // namespace evasion::api::testing

#endif  // EVASION_API_JSON_TEST_UTIL_H_
