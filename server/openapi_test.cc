// SPDX-License-Identifier: Apache-2.0
// The HTTP mapping has one source, the google.api.http annotations in evasion.proto: the
// three views of it must agree. (1) the annotations, read from the compiled descriptor;
// (2) the embedded OpenAPI document that protoc-gen-swagger generated from them; (3) the
// server's route table (HttpService::Routes()). A /v1 route added without an annotation,
// an annotation without a route, or a schema whose property names differ from the JSON
// names the server prints fails here.
#include "server/openapi.h"

#include <atomic>
#include <cctype>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "evasion/v1/evasion.pb.h"
#include "google/api/annotations.pb.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "server/http_service.h"
#include "server/options.h"

namespace evasion::server {
namespace {

using Route = std::pair<std::string, std::string>;  // (method, path)

const google::protobuf::ServiceDescriptor* Service() {
  const auto* s = v1::Point::descriptor()->file()->FindServiceByName("EvasionService");
  EXPECT_NE(s, nullptr);
  return s;
}

google::protobuf::Struct Document() {
  google::protobuf::Struct doc;
  const std::string_view text = OpenApiJson();
  const auto s = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(text.data(), text.size()), &doc);
  EXPECT_TRUE(s.ok()) << s.message();
  return doc;
}

const google::protobuf::Struct& Field(const google::protobuf::Struct& s, const std::string& k) {
  static const google::protobuf::Struct kEmpty;
  const auto it = s.fields().find(k);
  if (it == s.fields().end() || !it->second.has_struct_value()) {
    ADD_FAILURE() << "no object \"" << k << "\"";
    return kEmpty;
  }
  return it->second.struct_value();
}

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The /v1 routes of the server's table except the description itself, with the API
// method each one calls ("" for none).
std::map<Route, std::string> ServerV1Routes() {
  ServerOptions options;
  std::atomic<bool> abort{false}, ready{true};
  HttpService http(options, /*dispatcher=*/nullptr, &abort, &ready);  // never started
  std::map<Route, std::string> out;
  for (const HttpRoute& r : http.Routes()) {
    if (r.path.rfind("/v1/", 0) != 0 || r.path == kOpenApiPath) continue;
    EXPECT_TRUE(out.emplace(Route(r.method, r.path), std::string(r.api_method)).second)
        << "route listed twice: " << r.method << " " << r.path;
  }
  return out;
}

// The annotation of every rpc of EvasionService, as (method, path) -> rpc name.
std::map<Route, std::string> AnnotatedRoutes() {
  const google::protobuf::ServiceDescriptor* service = Service();
  std::map<Route, std::string> out;
  for (int i = 0; i < service->method_count(); ++i) {
    const google::protobuf::MethodDescriptor* m = service->method(i);
    EXPECT_TRUE(m->options().HasExtension(google::api::http))
        << m->name() << " has no google.api.http annotation";
    const google::api::HttpRule& rule = m->options().GetExtension(google::api::http);
    EXPECT_EQ(rule.pattern_case(), google::api::HttpRule::kPost)
        << m->name() << ": every rpc is a POST with a JSON body";
    EXPECT_EQ(rule.body(), "*") << m->name();
    EXPECT_EQ(rule.additional_bindings_size(), 0) << m->name();
    out.emplace(Route("POST", rule.post()), m->name());
  }
  return out;
}

TEST(OpenApiTest, EveryRpcIsAnnotatedAndTheRouteTableHasExactlyThoseV1Routes) {
  const std::map<Route, std::string> annotated = AnnotatedRoutes();
  const std::map<Route, std::string> served = ServerV1Routes();
  EXPECT_EQ(annotated.size(), 6u);
  EXPECT_EQ(served, annotated) << "the server's /v1 routes (server/http_service.cc Routes()) "
                                  "and the google.api.http annotations in evasion.proto differ";
}

TEST(OpenApiTest, TheDocumentDescribesExactlyTheRouteTable) {
  const google::protobuf::Struct doc = Document();
  EXPECT_EQ(doc.fields().at("swagger").string_value(), "2.0");
  EXPECT_EQ(Field(doc, "info").fields().at("version").string_value(), "v1");
  std::map<Route, std::string> described;
  for (const auto& [path, item] : Field(doc, "paths").fields()) {
    for (const auto& [method, op] : item.struct_value().fields()) {
      described.emplace(Route(Upper(method), path),
                        op.struct_value().fields().at("operationId").string_value());
      // The statuses a call can answer (docs/service.md, "Errors"), each with its body.
      std::map<std::string, std::string> responses;
      for (const auto& [code, r] : Field(op.struct_value(), "responses").fields()) {
        responses[code] = Field(r.struct_value(), "schema").fields().at("$ref").string_value();
      }
      for (const char* code : {"400", "401", "413", "500", "503", "504"}) {
        EXPECT_EQ(responses[code], "#/definitions/v1Error") << path << " " << code;
      }
      EXPECT_NE(responses["200"], "") << path;
    }
  }
  EXPECT_EQ(described, ServerV1Routes());
}

TEST(OpenApiTest, EveryRequestAndResponseHasADefinitionWithTheServersJsonNames) {
  // The server prints the original proto field names (api::ToJson,
  // preserve_proto_field_names) and accepts them: the schema must use the same names.
  const google::protobuf::Struct doc = Document();
  const google::protobuf::Struct& definitions = Field(doc, "definitions");
  const google::protobuf::ServiceDescriptor* service = Service();
  std::set<const google::protobuf::Descriptor*> todo;
  for (int i = 0; i < service->method_count(); ++i) {
    todo.insert(service->method(i)->input_type());
    todo.insert(service->method(i)->output_type());
  }
  todo.insert(v1::Error::descriptor());  // every error response's body
  std::set<const google::protobuf::Descriptor*> done;
  while (!todo.empty()) {
    const google::protobuf::Descriptor* d = *todo.begin();
    todo.erase(todo.begin());
    if (!done.insert(d).second) continue;
    const std::string name = "v1" + d->name();
    SCOPED_TRACE(name);
    const google::protobuf::Struct& def = Field(definitions, name);
    std::set<std::string> properties, fields;
    for (const auto& [k, v] : Field(def, "properties").fields()) properties.insert(k);
    for (int f = 0; f < d->field_count(); ++f) {
      fields.insert(d->field(f)->name());
      if (const auto* sub = d->field(f)->message_type();
          sub != nullptr && sub->file() == d->file()) {
        todo.insert(sub);
      }
    }
    EXPECT_EQ(properties, fields);
  }
  EXPECT_GE(done.size(), 12u);  // 10 requests and responses, Error and Point at least
}

}  // namespace
}  // namespace evasion::server
