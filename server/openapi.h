// SPDX-License-Identifier: Apache-2.0
// The OpenAPI (swagger 2.0) description of the HTTP/JSON API: generated at build time from
// the google.api.http annotations in proto/evasion/v1/evasion.proto by protoc-gen-swagger
// (proto/CMakeLists.txt) and compiled into the binary; served at GET /v1/openapi.json.
// Immutable data; thread-safe. Implements no lemma: transport description only.
#ifndef EVASION_SERVER_OPENAPI_H_
#define EVASION_SERVER_OPENAPI_H_

#include <string_view>

namespace evasion::server {

// Where the HTTP front serves the description (GET, no token needed: docs/security.md).
inline constexpr std::string_view kOpenApiPath = "/v1/openapi.json";

// The generated document's bytes (JSON), exactly as protoc-gen-swagger wrote them.
std::string_view OpenApiJson();

}  // namespace evasion::server

#endif  // EVASION_SERVER_OPENAPI_H_
