# SPDX-License-Identifier: Apache-2.0
"""The exceptions evasion_client raises: one class per gRPC status code, under EvasionError.

Every error carries the gRPC code (grpc.StatusCode), the server's one-line message and the
request field it is about (from the google.rpc.BadRequest detail the server attaches in
grpc-status-details-bin, server/status_mapping.cc), or "" when the error is not about one
field (deadline, overload, authentication). Thread-safe: instances are immutable values.

The subclasses, one per gRPC code and named after it (made from one table below):
  InvalidArgument      a bad field value (the field names it), also raised before sending
                       bad input; like FailedPrecondition and OutOfRange, also a ValueError
  ResourceExhausted    over a server limit (--max-evaders, message size, ...) or its load
                       budget
  Unauthenticated      a missing or unknown bearer token
  Unavailable          no server (after the retries of the service config), or it shed
                       the call
  Unimplemented        the server does not have the method (e.g. compute_many against an
                       older server)
  Internal             a fault in the server, or a malformed answer (the client checks the
                       stream's order)
  PermissionDenied, DeadlineExceeded, Cancelled, NotFound
Any other code is an EvasionError itself.
"""

from typing import Dict, Optional, Type

import grpc

from evasion_client._proto import error_details, status as rpc_status


class EvasionError(Exception):
    """A failed call (or one failed item of compute_many): code, message and field."""

    code = grpc.StatusCode.UNKNOWN

    def __init__(self, message: str, field: str = "", code: Optional[grpc.StatusCode] = None):
        super().__init__(message)
        self.message = message
        self.field = field
        if code is not None:
            self.code = code

    def __str__(self) -> str:
        name = self.code.name if isinstance(self.code, grpc.StatusCode) else str(self.code)
        where = f" (field {self.field})" if self.field else ""
        return f"{name}: {self.message}{where}"

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.message!r}, field={self.field!r})"

    def __eq__(self, other) -> bool:
        return (type(self) is type(other) and self.code == other.code
                and self.message == other.message and self.field == other.field)

    def __hash__(self) -> int:
        return hash((type(self), self.code, self.message, self.field))


def _class_name(code: grpc.StatusCode) -> str:
    return "".join(word.capitalize() for word in code.name.split("_"))  # NOT_FOUND: NotFound


# One subclass per code, named after it; the first three are also ValueErrors.
_VALUE_ERRORS = (grpc.StatusCode.INVALID_ARGUMENT, grpc.StatusCode.FAILED_PRECONDITION,
                 grpc.StatusCode.OUT_OF_RANGE)
_BY_CODE: Dict[grpc.StatusCode, Type[EvasionError]] = {}
for _code in _VALUE_ERRORS + (
        grpc.StatusCode.RESOURCE_EXHAUSTED, grpc.StatusCode.UNAUTHENTICATED,
        grpc.StatusCode.PERMISSION_DENIED, grpc.StatusCode.UNAVAILABLE,
        grpc.StatusCode.DEADLINE_EXCEEDED, grpc.StatusCode.CANCELLED,
        grpc.StatusCode.UNIMPLEMENTED, grpc.StatusCode.NOT_FOUND, grpc.StatusCode.INTERNAL):
    _name = _class_name(_code)
    _bases = (EvasionError, ValueError) if _code in _VALUE_ERRORS else (EvasionError,)
    _BY_CODE[_code] = globals()[_name] = type(_name, _bases, {
        "code": _code, "__module__": __name__, "__qualname__": _name,
        "__doc__": f"The EvasionError of gRPC's {_code.name} (the module's docstring says when)."})
_BY_NUMBER = {c.value[0]: c for c in grpc.StatusCode}


def error_for(code: grpc.StatusCode, message: str, field: str = "") -> EvasionError:
    """The EvasionError subclass for `code` (EvasionError itself for the others)."""
    cls = _BY_CODE.get(code, EvasionError)
    return cls(message, field, code=code)


def _field_of(status: rpc_status.Status) -> str:
    for detail in status.details:
        if detail.Is(error_details.BadRequest.DESCRIPTOR):
            bad = error_details.BadRequest()
            detail.Unpack(bad)
            for violation in bad.field_violations:
                if violation.field:
                    return violation.field
    return ""


def from_status(status: rpc_status.Status) -> EvasionError:
    """The error a google.rpc.Status stands for (a compute_many error item)."""
    code = _BY_NUMBER.get(status.code, grpc.StatusCode.UNKNOWN)
    return error_for(code, status.message, _field_of(status))


def from_rpc_error(e: grpc.RpcError) -> EvasionError:
    """The error a failed call stands for; the field from grpc-status-details-bin."""
    code = e.code() if hasattr(e, "code") else grpc.StatusCode.UNKNOWN
    message = (e.details() if hasattr(e, "details") else str(e)) or ""
    field = ""
    trailing = e.trailing_metadata() if hasattr(e, "trailing_metadata") else None
    for key, value in trailing or ():
        if key == "grpc-status-details-bin":
            status = rpc_status.Status()
            try:
                status.ParseFromString(value)
            except Exception:  # a malformed detail still leaves code and message
                break
            field = _field_of(status)
    err = error_for(code, message, field)
    err.__cause__ = e
    return err
