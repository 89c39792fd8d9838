// SPDX-License-Identifier: Apache-2.0
// The two response shapes the HTTP front's connections and routes share: an error as the
// JSON {code, message, field} body with its HTTP status (status_mapping.h, mapped once),
// and a 200 JSON body. Pure functions; thread-safe.
#ifndef EVASION_SERVER_HTTP_RESPONSES_H_
#define EVASION_SERVER_HTTP_RESPONSES_H_

#include <string>
#include <utility>

#include "absl/status/status.h"
#include "server/http_service.h"
#include "server/status_mapping.h"

namespace evasion::server {

// The error body of `status` with its HTTP status; UNAVAILABLE (overload, shutdown) also
// tells clients (and gRPC-style retry policies) when to come back: Retry-After: 1.
inline HttpResponse ErrorResponse(const absl::Status& status) {
  HttpResponse r;
  r.status = ToHttpStatus(status);
  r.body = ErrorBody(status);
  if (status.code() == absl::StatusCode::kUnavailable) r.headers.emplace_back("Retry-After", "1");
  return r;
}

// 200 with `body` as application/json.
inline HttpResponse JsonResponse(std::string body) {
  HttpResponse r;
  r.body = std::move(body);
  return r;
}

}  // namespace evasion::server

#endif  // EVASION_SERVER_HTTP_RESPONSES_H_
