// SPDX-License-Identifier: Apache-2.0
// The field tables: types outside the generated pool (tables built for the call, every
// kind of field, both field names, oneofs) and the shared cache under concurrent first use,
// checked through the reader and the printer against protobuf.

#include <atomic>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "api/json.h"
#include "api/json/json_test_util.h"
#include "api/test_util.h"
#include "evasion/v1/evasion.pb.h"
#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/descriptor.pb.h"
#include "google/protobuf/dynamic_message.h"
#include "google/protobuf/message.h"
#include "google/protobuf/text_format.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::api::testing::FillRandomly;
using ::evasion::api::testing::PositiveZeros;
using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

// A schema outside the generated pool with every kind of field the printer and the reader
// know (and the kinds they leave to protobuf): the tables of such types are built for the
// call, not cached, and must print exactly as protobuf does.
constexpr char kEveryKindProto[] = R"pb(
  name: "every_kind.proto"
  package: "jt"
  syntax: "proto3"
  dependency: "google/protobuf/timestamp.proto"
  enum_type {
    name: "Color"
    value { name: "COLOR_UNSPECIFIED" number: 0 }
    value { name: "COLOR_RED" number: 1 }
    value { name: "COLOR_BLUE" number: 7 }
  }
  message_type {
    name: "Node"
    field { name: "d" number: 1 label: LABEL_OPTIONAL type: TYPE_DOUBLE }
    field { name: "i32" number: 2 label: LABEL_OPTIONAL type: TYPE_INT32 }
    field { name: "i64" number: 3 label: LABEL_OPTIONAL type: TYPE_INT64 }
    field { name: "u32" number: 4 label: LABEL_OPTIONAL type: TYPE_UINT32 }
    field { name: "u64" number: 5 label: LABEL_OPTIONAL type: TYPE_UINT64 }
    field { name: "s32" number: 6 label: LABEL_OPTIONAL type: TYPE_SINT32 }
    field { name: "s64" number: 7 label: LABEL_OPTIONAL type: TYPE_SINT64 }
    field { name: "f32" number: 8 label: LABEL_OPTIONAL type: TYPE_FIXED32 }
    field { name: "f64" number: 9 label: LABEL_OPTIONAL type: TYPE_FIXED64 }
    field { name: "sf32" number: 10 label: LABEL_OPTIONAL type: TYPE_SFIXED32 }
    field { name: "sf64" number: 11 label: LABEL_OPTIONAL type: TYPE_SFIXED64 }
    field { name: "flag" number: 12 label: LABEL_OPTIONAL type: TYPE_BOOL }
    field { name: "text" number: 13 label: LABEL_OPTIONAL type: TYPE_STRING }
    field { name: "color" number: 14 label: LABEL_OPTIONAL type: TYPE_ENUM type_name: ".jt.Color" }
    field {
      name: "child"
      number: 15
      label: LABEL_OPTIONAL
      type: TYPE_MESSAGE
      type_name: ".jt.Node"
    }
    field { name: "kids" number: 16 label: LABEL_REPEATED type: TYPE_MESSAGE type_name: ".jt.Node" }
    field { name: "ds" number: 17 label: LABEL_REPEATED type: TYPE_DOUBLE }
    field { name: "i64s" number: 18 label: LABEL_REPEATED type: TYPE_INT64 }
    field { name: "u32s" number: 19 label: LABEL_REPEATED type: TYPE_UINT32 }
    field { name: "colors" number: 20 label: LABEL_REPEATED type: TYPE_ENUM type_name: ".jt.Color" }
    field { name: "texts" number: 21 label: LABEL_REPEATED type: TYPE_STRING }
    field { name: "flags" number: 22 label: LABEL_REPEATED type: TYPE_BOOL }
    field { name: "o_str" number: 31 label: LABEL_OPTIONAL type: TYPE_STRING oneof_index: 0 }
    field { name: "o_int" number: 30 label: LABEL_OPTIONAL type: TYPE_INT32 oneof_index: 0 }
    field {
      name: "o_node"
      number: 32
      label: LABEL_OPTIONAL
      type: TYPE_MESSAGE
      type_name: ".jt.Node"
      oneof_index: 0
    }
    field {
      name: "opt"
      number: 23
      label: LABEL_OPTIONAL
      type: TYPE_UINT64
      oneof_index: 1
      proto3_optional: true
    }
    field { name: "camel_case_name" number: 24 label: LABEL_OPTIONAL type: TYPE_INT32 }
    oneof_decl { name: "pick" }
    oneof_decl { name: "_opt" }
  }
  message_type {
    name: "Other"
    field { name: "f" number: 1 label: LABEL_OPTIONAL type: TYPE_FLOAT }
    field { name: "fs" number: 2 label: LABEL_REPEATED type: TYPE_FLOAT }
    field { name: "raw" number: 3 label: LABEL_OPTIONAL type: TYPE_BYTES }
    field { name: "raws" number: 4 label: LABEL_REPEATED type: TYPE_BYTES }
    field {
      name: "when"
      number: 5
      label: LABEL_OPTIONAL
      type: TYPE_MESSAGE
      type_name: ".google.protobuf.Timestamp"
    }
    field { name: "kind" number: 6 label: LABEL_OPTIONAL type: TYPE_INT32 }
  }
  message_type {
    name: "WithMap"
    field {
      name: "m"
      number: 1
      label: LABEL_REPEATED
      type: TYPE_MESSAGE
      type_name: ".jt.WithMap.MEntry"
    }
    nested_type {
      name: "MEntry"
      options { map_entry: true }
      field { name: "key" number: 1 label: LABEL_OPTIONAL type: TYPE_STRING }
      field { name: "value" number: 2 label: LABEL_OPTIONAL type: TYPE_INT32 }
    }
  }
)pb";

// Every string in `m` (and its sub-messages) made "plain, text" (no character that the
// printer leaves to protobuf).
void PlainStrings(google::protobuf::Message* m) {
  const google::protobuf::Reflection* r = m->GetReflection();
  using F = google::protobuf::FieldDescriptor;
  for (int i = 0; i < m->GetDescriptor()->field_count(); ++i) {
    const F* f = m->GetDescriptor()->field(i);
    if (f->cpp_type() == F::CPPTYPE_STRING) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*m, f); ++k) r->SetRepeatedString(m, f, k, "plain, text");
      } else if (r->HasField(*m, f) || !f->has_presence()) {
        r->SetString(m, f, "plain, text");
      }
    } else if (f->cpp_type() == F::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*m, f); ++k)
          PlainStrings(r->MutableRepeatedMessage(m, f, k));
      } else if (r->HasField(*m, f)) {
        PlainStrings(r->MutableMessage(m, f));
      }
    }
  }
}

class EveryKind : public ::testing::Test {
 protected:
  void SetUp() override {
    google::protobuf::FileDescriptorProto proto;
    ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(kEveryKindProto, &proto));
    // Timestamp's file is linked into the generated pool; make it findable by name.
    google::protobuf::FileDescriptorProto timestamp;
    google::protobuf::DescriptorPool::generated_pool()
        ->FindMessageTypeByName("google.protobuf.Timestamp")
        ->file()
        ->CopyTo(&timestamp);
    ASSERT_NE(pool_.BuildFile(timestamp), nullptr);
    ASSERT_NE(pool_.BuildFile(proto), nullptr);
  }
  std::unique_ptr<google::protobuf::Message> New(const std::string& name) {
    return std::unique_ptr<google::protobuf::Message>(
        factory_.GetPrototype(pool_.FindMessageTypeByName("jt." + name))->New());
  }
  google::protobuf::DescriptorPool pool_;
  google::protobuf::DynamicMessageFactory factory_{&pool_};
};

TEST_F(EveryKind, EveryFieldKindPrintsExactlyAsProtobufDoes) {
  std::mt19937_64 rng(34);
  int fast = 0;
  for (int trial = 0; trial < 400; ++trial) {
    auto m = New("Node");
    FillRandomly(m.get(), rng, /*escapes=*/trial % 4 == 3);
    if (trial % 2 == 0) PlainStrings(m.get());  // then printed here, not by protobuf
    const std::string theirs = ToJsonWithProtobuf(*m);
    std::string mine;
    if (ToJsonWithoutProtobuf(*m, &mine)) {
      ++fast;
      std::size_t at = 0;
      while (at < mine.size() && at < theirs.size() && mine[at] == theirs[at]) ++at;
      ASSERT_EQ(mine, theirs) << "trial " << trial << " differs at " << at << ": "
                              << mine.substr(at > 80 ? at - 80 : 0, 160)
                              << " | protobuf: " << theirs.substr(at > 80 ? at - 80 : 0, 160);
    }
    ASSERT_EQ(ToJson(*m), theirs) << "trial " << trial;
    // And it reads back to the same message (when protobuf reads it too).
    auto back = New("Node");
    auto theirs_back = New("Node");
    ASSERT_TRUE(ParseJson(ToJson(*m), back.get()).ok()) << ToJson(*m);
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(ToJson(*m), theirs_back.get()).ok());
    PositiveZeros(back.get());
    PositiveZeros(theirs_back.get());
    ASSERT_EQ(back->SerializeAsString(), theirs_back->SerializeAsString()) << ToJson(*m);
  }
  EXPECT_GE(fast, 200);
}

TEST_F(EveryKind, KindsLeftToProtobufStillPrintAsProtobufDoes) {
  auto other = New("Other");
  std::string mine;
  // A singular float is always printed, so protobuf prints the message.
  EXPECT_FALSE(ToJsonWithoutProtobuf(*other, &mine));
  EXPECT_EQ(ToJson(*other), ToJsonWithProtobuf(*other));
  const google::protobuf::Reflection* r = other->GetReflection();
  const google::protobuf::Descriptor* d = other->GetDescriptor();
  r->AddFloat(other.get(), d->FindFieldByName("fs"), 0.1f);
  r->SetString(other.get(), d->FindFieldByName("raw"), std::string("\x00\xff", 2));
  r->AddString(other.get(), d->FindFieldByName("raws"), "abc");
  r->MutableMessage(other.get(), d->FindFieldByName("when"))
      ->GetReflection()
      ->SetInt64(r->MutableMessage(other.get(), d->FindFieldByName("when")),
                 d->FindFieldByName("when")->message_type()->FindFieldByName("seconds"), 86400);
  EXPECT_EQ(ToJson(*other), ToJsonWithProtobuf(*other));
  EXPECT_THAT(ToJson(*other), HasSubstr("1970-01-02T00:00:00Z"));
  // The reader names the well-known type it does not read.
  EXPECT_THAT(
      ParseJson(R"({"when":"1970-01-02T00:00:00Z"})", other.get()),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("(when): well-known type google.protobuf.Timestamp is not supported")));

  auto with_map = New("WithMap");
  EXPECT_FALSE(ToJsonWithoutProtobuf(*with_map, &mine));  // even empty
  EXPECT_EQ(ToJson(*with_map), ToJsonWithProtobuf(*with_map));
  EXPECT_THAT(
      ParseJson(R"({"m":{"a":1}})", with_map.get()),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("(m): map fields are not supported")));
}

TEST_F(EveryKind, TheReaderFindsFieldsByBothNamesAndRejectsASecondOneofMember) {
  auto m = New("Node");
  ASSERT_TRUE(
      ParseJson(R"({"camelCaseName":5,"oStr":"x","opt":"7","kids":[{"i64":"-3"}]})", m.get()).ok());
  EXPECT_EQ(ToJson(*m), ToJsonWithProtobuf(*m));
  EXPECT_THAT(ToJson(*m), HasSubstr(R"("camel_case_name":5)"));
  EXPECT_THAT(ParseJson(R"({"o_int":1,"o_str":"x"})", m.get()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("(o_str): oneof pick already has a value")));
  EXPECT_THAT(ParseJson(R"({"kids":[{},{"child":{"colour":1}}]})", m.get()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("(kids[1].child) colour: Cannot find field.")));
  EXPECT_THAT(ParseJson(R"({"kids":[{},{"child":{"colors":[1,"COLOR_GREEN"]}}]})", m.get()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("(kids[1].child.colors[1]): invalid value \"COLOR_GREEN\" for "
                                 "type type.googleapis.com/jt.Color")));
}

// Whether a message of type `d` has a google.protobuf.* field, directly or in a field's
// message (to depth 4).
bool HoldsWellKnownType(const google::protobuf::Descriptor* d, int depth = 0) {
  for (int i = 0; i < d->field_count() && depth < 4; ++i) {
    const google::protobuf::Descriptor* sub = d->field(i)->message_type();
    if (sub == nullptr) continue;
    if (absl::StartsWith(sub->full_name(), "google.protobuf.")) return true;
    if (HoldsWellKnownType(sub, depth + 1)) return true;
  }
  return false;
}

// The table cache under concurrent first use: threads start together on a cold cache (each
// test runs in its own process under ctest) and print and read every message type of the
// schema; every text must be protobuf's and read back to the same message.
TEST(ToJson, TablesAreSharedSafelyByConcurrentCallers) {
  const google::protobuf::FileDescriptor* file = v1::InterceptTimeResponse::descriptor()->file();
  struct Case {
    std::unique_ptr<google::protobuf::Message> message;
    std::string json;  // protobuf's text
  };
  std::vector<Case> cases;
  std::mt19937_64 rng(99);
  for (int round = 0; round < 3; ++round) {
    for (int t = 0; t < file->message_type_count(); ++t) {
      const google::protobuf::Message* prototype =
          google::protobuf::MessageFactory::generated_factory()->GetPrototype(
              file->message_type(t));
      Case c{std::unique_ptr<google::protobuf::Message>(prototype->New()), ""};
      FillRandomly(c.message.get(), rng, /*escapes=*/false);
      c.json = ToJsonWithProtobuf(*c.message);
      cases.push_back(std::move(c));
    }
  }
  std::atomic<int> ready{0};
  std::atomic<int> mismatches{0};
  constexpr int kThreads = 6;
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      ready.fetch_add(1);
      while (ready.load() < kThreads) {
      }
      for (int pass = 0; pass < 20; ++pass) {
        for (std::size_t k = 0; k < cases.size(); ++k) {
          const Case& c = cases[(k + static_cast<std::size_t>(i) * 7) % cases.size()];
          const std::string json = ToJson(*c.message);
          if (json != c.json) mismatches.fetch_add(1);
          std::unique_ptr<google::protobuf::Message> back(c.message->New());
          const absl::Status read = ParseJson(json, back.get());
          // A response that holds a well-known type (a batch item's google.rpc.Status,
          // whose `details` are Any, printed as []) is never read: the reader refuses
          // it naming the field, and that is the only refusal allowed.
          if (read.ok() ? ToJson(*back) != json
                        : !(HoldsWellKnownType(c.message->GetDescriptor()) &&
                            absl::StrContains(read.message(), "well-known type"))) {
            mismatches.fetch_add(1);
          }
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_GT(cases.size(), 30u);
}

}  // namespace
}  // namespace evasion::api
