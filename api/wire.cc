// SPDX-License-Identifier: Apache-2.0
#include "api/wire.h"

#include <bit>
#include <cstring>

namespace evasion::api {
namespace {

// Wire types of the encoding (protobuf's encoding guide): VARINT, I64 and LEN.
enum WireType : uint32_t { kVarint = 0, kFixed64 = 1, kLengthDelimited = 2 };

constexpr uint8_t Tag(int field_number, WireType type) {
  return static_cast<uint8_t>((static_cast<uint32_t>(field_number) << 3) | type);
}
// Every field number here is below 16, so every tag is one byte.
static_assert(v1::InterceptTimeResponse::kComputeSecondsFieldNumber < 16);
static_assert(v1::Intercept::kAboveFieldNumber < 16);

constexpr uint8_t kTotalTime = Tag(v1::InterceptTimeResponse::kTotalTimeFieldNumber, kFixed64);
constexpr uint8_t kIntercepts =
    Tag(v1::InterceptTimeResponse::kInterceptsFieldNumber, kLengthDelimited);
constexpr uint8_t kPursuit = Tag(v1::InterceptTimeResponse::kPursuitFieldNumber, kVarint);
constexpr uint8_t kComputeSeconds =
    Tag(v1::InterceptTimeResponse::kComputeSecondsFieldNumber, kFixed64);
constexpr uint8_t kTime = Tag(v1::Intercept::kTimeFieldNumber, kFixed64);
constexpr uint8_t kStageTime = Tag(v1::Intercept::kStageTimeFieldNumber, kFixed64);
constexpr uint8_t kPoint = Tag(v1::Intercept::kPointFieldNumber, kLengthDelimited);
constexpr uint8_t kSpeed = Tag(v1::Intercept::kSpeedFieldNumber, kFixed64);
constexpr uint8_t kEvaderIndex = Tag(v1::Intercept::kEvaderIndexFieldNumber, kVarint);
constexpr uint8_t kAbove = Tag(v1::Intercept::kAboveFieldNumber, kVarint);
constexpr uint8_t kX = Tag(v1::Point::kXFieldNumber, kFixed64);
constexpr uint8_t kY = Tag(v1::Point::kYFieldNumber, kFixed64);

uint64_t Bits(double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

std::size_t VarintSize(uint64_t value) {
  std::size_t size = 1;
  while (value >= 0x80) {
    value >>= 7;
    ++size;
  }
  return size;
}

// An enum is an int32 on the wire: a negative value takes ten bytes (sign-extended).
uint64_t EnumBits(int value) { return static_cast<uint64_t>(static_cast<int64_t>(value)); }

// Tag and 8 bytes when the value's bits are not all zero (so -0.0 is written, 0.0 not).
std::size_t DoubleSize(double value) { return Bits(value) != 0 ? 1 + 8 : 0; }

uint8_t* WriteVarint(uint64_t value, uint8_t* out) {
  while (value >= 0x80) {
    *out++ = static_cast<uint8_t>(value | 0x80);
    value >>= 7;
  }
  *out++ = static_cast<uint8_t>(value);
  return out;
}

// Fixed64 is little-endian on the wire. One 8-byte copy: a store per byte through
// uint8_t* (which may alias anything) made the compiler reload the source after each.
uint8_t* WriteDouble(uint8_t tag, double value, uint8_t* out) {
  uint64_t bits = Bits(value);
  if (bits == 0) return out;
  if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap64(bits);
  *out = tag;
  std::memcpy(out + 1, &bits, sizeof bits);
  return out + 1 + sizeof bits;
}

std::size_t PointSize(const Point& p) { return DoubleSize(p.x) + DoubleSize(p.y); }

// ToProto(Intercept) always sets the point, so it is written even when empty.
std::size_t InterceptSize(const Intercept& i) {
  const std::size_t point = PointSize(i.point);
  const uint32_t index = static_cast<uint32_t>(i.evader);
  return DoubleSize(i.time) + DoubleSize(i.stage_time) + 1 + VarintSize(point) + point +
         DoubleSize(i.speed) + (index != 0 ? 1 + VarintSize(index) : 0) + (i.above ? 2 : 0);
}

}  // namespace

std::size_t WireSize(const InterceptTimeResult& result) {
  std::size_t size = DoubleSize(result.schedule.total_time);
  for (const Intercept& i : result.schedule.intercepts) {
    const std::size_t one = InterceptSize(i);
    size += 1 + VarintSize(one) + one;
  }
  if (result.pursuit != 0) size += 1 + VarintSize(EnumBits(result.pursuit));
  return size + DoubleSize(result.compute_seconds);
}

uint8_t* WriteWire(const InterceptTimeResult& result, uint8_t* out) {
  out = WriteDouble(kTotalTime, result.schedule.total_time, out);
  for (const Intercept& stored : result.schedule.intercepts) {
    // A local copy: the stores through `out` cannot alias it, so it stays in registers.
    const Intercept i = stored;
    *out++ = kIntercepts;
    out = WriteVarint(InterceptSize(i), out);
    out = WriteDouble(kTime, i.time, out);
    out = WriteDouble(kStageTime, i.stage_time, out);
    *out++ = kPoint;
    out = WriteVarint(PointSize(i.point), out);
    out = WriteDouble(kX, i.point.x, out);
    out = WriteDouble(kY, i.point.y, out);
    out = WriteDouble(kSpeed, i.speed, out);
    // evader_index is a uint32 (ToProto casts the same way).
    if (const uint32_t index = static_cast<uint32_t>(i.evader); index != 0) {
      *out++ = kEvaderIndex;
      out = WriteVarint(index, out);
    }
    if (i.above) {
      *out++ = kAbove;
      *out++ = 1;
    }
  }
  if (result.pursuit != 0) {
    *out++ = kPursuit;
    out = WriteVarint(EnumBits(result.pursuit), out);
  }
  return WriteDouble(kComputeSeconds, result.compute_seconds, out);
}

}  // namespace evasion::api
