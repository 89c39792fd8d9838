// SPDX-License-Identifier: Apache-2.0
// Errors that name the request field they are about as structure, not only as text: the
// field path ("u_max", "evaders[3].y") travels as an absl::Status payload, so the service
// boundary builds google.rpc.BadRequest and the HTTP body's "field" without parsing
// messages. Pure functions; thread-safe. Implements no lemma: plumbing for Validate().
#ifndef EVASION_FIELD_ERROR_H_
#define EVASION_FIELD_ERROR_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace evasion {

// A status with `code` and `message` (kept verbatim; by convention it starts with the
// field, "u_max must be < 1 (got 1.2)") that carries `field` as a payload.
// REQUIRES: code != kOk.
absl::Status FieldError(absl::StatusCode code, absl::string_view field, absl::string_view message);
// FieldError(kInvalidArgument, field, message): the common case.
absl::Status InvalidFieldError(absl::string_view field, absl::string_view message);

// The field path carried by `status`, or empty when it names none (or is OK).
std::string ErrorField(const absl::Status& status);

}  // namespace evasion

#endif  // EVASION_FIELD_ERROR_H_
