// SPDX-License-Identifier: Apache-2.0
// api/wire.h against protobuf itself: the encoder's bytes equal ToProto(result) serialized
// by protobuf, and protobuf's parser reads them back to the same message, over seeded
// random results with every kind of double (zeros of both signs, subnormals, infinities,
// NaN) and integer width, and over real handler results. A guard fails when a field is
// added to the three messages the encoder writes.
#include "api/wire.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "api/handlers.h"
#include "api/test_util.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

std::string Encode(const InterceptTimeResult& result) {
  std::string bytes(WireSize(result), '\0');
  uint8_t* begin = reinterpret_cast<uint8_t*>(bytes.data());
  const uint8_t* end = WriteWire(result, begin);
  EXPECT_EQ(static_cast<std::size_t>(end - begin), bytes.size())
      << "WriteWire and WireSize disagree";
  return bytes;
}

// Draws doubles of every class, with the edge cases far more often than chance would.
double AnyDouble(std::mt19937_64& rng) {
  switch (rng() % 10) {
    case 0:
      return 0.0;
    case 1:
      return -0.0;
    case 2:
      return std::numeric_limits<double>::denorm_min() * static_cast<double>(rng() % 1000 + 1);
    case 3:
      return (rng() % 2 ? 1 : -1) * std::numeric_limits<double>::infinity();
    case 4:
      return std::numeric_limits<double>::quiet_NaN();
    case 5: {
      uint64_t bits = rng();  // any bit pattern
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
    default:
      return std::uniform_real_distribution<double>(-1e3, 1e3)(rng);
  }
}

InterceptTimeResult RandomResult(std::mt19937_64& rng) {
  InterceptTimeResult r;
  const int n = static_cast<int>(rng() % 40);
  for (int k = 0; k < n; ++k) {
    Intercept i;
    i.time = AnyDouble(rng);
    i.stage_time = AnyDouble(rng);
    i.point = {AnyDouble(rng), AnyDouble(rng)};
    i.speed = AnyDouble(rng);
    // 0, one byte, several bytes, 2^32 - 1, and past it (ToProto keeps the low 32 bits).
    const uint64_t widths[] = {0, rng() % 128, rng() % 100000, 0xFFFFFFFFu, rng()};
    i.evader = static_cast<std::size_t>(widths[rng() % 5]);
    i.above = rng() % 2 == 0;
    r.schedule.intercepts.push_back(i);
  }
  r.schedule.total_time = AnyDouble(rng);
  // Open proto3 enum: also values outside the declared ones, negative ones included.
  const int pursuits[] = {0, 1, 2, 300, -1, std::numeric_limits<int>::min()};
  r.pursuit = static_cast<v1::Pursuit>(pursuits[rng() % 6]);
  r.compute_seconds = AnyDouble(rng);
  return r;
}

void ExpectSameAsProtobuf(const InterceptTimeResult& result, const std::string& what) {
  v1::InterceptTimeResponse message;
  ToProto(result, &message);
  const std::string bytes = Encode(result);
  ASSERT_EQ(bytes, message.SerializeAsString()) << what;
  EXPECT_EQ(bytes.size(), message.ByteSizeLong()) << what;
  v1::InterceptTimeResponse parsed;
  ASSERT_TRUE(parsed.ParseFromString(bytes)) << what;
  // NaN != NaN: compare the re-serialized bytes, which hold each double's bits.
  EXPECT_EQ(parsed.SerializeAsString(), bytes) << what;
  EXPECT_EQ(parsed.intercepts_size(), message.intercepts_size()) << what;
}

TEST(Wire, EmptyResultIsEmpty) {
  EXPECT_EQ(WireSize(InterceptTimeResult{}), 0u);
  ExpectSameAsProtobuf(InterceptTimeResult{}, "empty");
}

TEST(Wire, RandomResultsEncodeAsProtobufDoes) {
  std::mt19937_64 rng(20261214);
  for (int trial = 0; trial < 20000; ++trial) {
    ExpectSameAsProtobuf(RandomResult(rng), "trial " + std::to_string(trial));
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(Wire, HandlerResultsEncodeAsTheirResponses) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 150);
    v1::InterceptTimeRequest request;
    std::uniform_real_distribution<double> speed(0.05, 0.95);
    testing::FillRandomPositions(rng, n, &request, [&](int) { request.add_speeds(speed(rng)); });
    request.set_pursuit(static_cast<v1::Pursuit>(rng() % 3));
    if (rng() % 4 == 0) request.set_include_intercepts(false);
    InterceptTimeResult result;
    ASSERT_TRUE(InterceptTime(request, Limits{}, nullptr, &result).ok());
    ExpectSameAsProtobuf(result, "handler trial " + std::to_string(trial));
    // The message form of the handler gives the same fields (compute time aside).
    v1::InterceptTimeResponse direct;
    ASSERT_TRUE(InterceptTime(request, Limits{}, nullptr, &direct).ok());
    direct.set_compute_seconds(result.compute_seconds);
    EXPECT_EQ(Encode(result), direct.SerializeAsString()) << "handler trial " << trial;
  }
}

// The encoder knows these fields and no others: a new one must be added to api/wire.cc
// (and to RandomResult above) before this passes again.
TEST(Wire, TheEncoderCoversEveryFieldOfItsMessages) {
  const auto names = [](const google::protobuf::Descriptor* d) {
    std::vector<std::string> out;
    for (int i = 0; i < d->field_count(); ++i) {
      out.push_back(d->field(i)->name() + "=" + std::to_string(d->field(i)->number()));
    }
    return out;
  };
  EXPECT_EQ(
      names(v1::InterceptTimeResponse::descriptor()),
      (std::vector<std::string>{"total_time=1", "intercepts=2", "pursuit=3", "compute_seconds=4"}))
      << "InterceptTimeResponse changed: api/wire.cc must encode the change";
  EXPECT_EQ(names(v1::Intercept::descriptor()),
            (std::vector<std::string>{"time=1", "stage_time=2", "point=3", "speed=4",
                                      "evader_index=5", "above=6"}))
      << "Intercept changed: api/wire.cc must encode the change";
  EXPECT_EQ(names(v1::Point::descriptor()), (std::vector<std::string>{"x=1", "y=2"}))
      << "Point changed: api/wire.cc must encode the change";
}

}  // namespace
}  // namespace evasion::api
