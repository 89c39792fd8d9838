# SPDX-License-Identifier: Apache-2.0
"""The schema's message classes and client stubs, built at import from schema.binpb.

schema.binpb is a FileDescriptorSet (protoc --include_imports) of evasion/v1/evasion.proto,
the files it imports and grpc/health/v1/health.proto; clients/python/gen_protos.py writes
it and the ctest pyclient_protos_committed checks it byte for byte, so `pip install` needs
neither protoc nor grpc_tools. Its files go into POOL, a descriptor pool of the package's
own (never protobuf's default pool), so that they cannot clash with another copy of
google/rpc/status.proto, grpc/health/v1/health.proto, ... in the same interpreter.

  evasion, health, status, error_details   one namespace per file: its message classes
                                           (nested ones as class attributes), enums
                                           (EnumTypeWrapper) and top-level enum values
  Stub(channel, "evasion.v1.EvasionService")  one callable per method, for a grpc.Channel
                                           or a grpc.aio.Channel
  methods(service)                         (name, kind, request, response) of each method

Works with protobuf 4.21 (Debian 12: MessageFactory(pool).GetPrototype) and >= 4.22
(message_factory.GetMessageClass). Thread-safe after import: read-only values.
"""

import pkgutil
import types

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from google.protobuf.internal import enum_type_wrapper

POOL = descriptor_pool.DescriptorPool()
# (service, method) -> (client_streaming, server_streaming), read from the set itself:
# 4.21's MethodDescriptor has no such attributes, and its pure-Python CopyToProto cannot
# serialize a descriptor of a pool built this way.
_STREAMING = {}
for _file in descriptor_pb2.FileDescriptorSet.FromString(
        pkgutil.get_data(__name__, "schema.binpb")).file:
    POOL.AddSerializedFile(_file.SerializeToString())  # protoc lists imports first
    for _service in _file.service:
        for _method in _service.method:
            _STREAMING[(f"{_file.package}.{_service.name}", _method.name)] = (
                _method.client_streaming, _method.server_streaming)

if hasattr(message_factory, "GetMessageClass"):  # protobuf >= 4.22
    _message_class = message_factory.GetMessageClass
else:  # protobuf 4.21
    _message_class = message_factory.MessageFactory(POOL).GetPrototype


def _message(descriptor):
    cls = _message_class(descriptor)
    for name, nested in descriptor.nested_types_by_name.items():
        if not hasattr(cls, name):  # 4.21 does not attach nested classes, newer ones do
            setattr(cls, name, _message(nested))
    return cls


def _namespace(file_name: str) -> types.SimpleNamespace:
    file = POOL.FindFileByName(file_name)
    ns = types.SimpleNamespace(DESCRIPTOR=file)
    for name, message in file.message_types_by_name.items():
        setattr(ns, name, _message(message))
    for name, enum in file.enum_types_by_name.items():
        setattr(ns, name, enum_type_wrapper.EnumTypeWrapper(enum))
        for value in enum.values:
            setattr(ns, value.name, value.number)
    return ns


evasion = _namespace("evasion/v1/evasion.proto")
health = _namespace("grpc/health/v1/health.proto")
status = _namespace("google/rpc/status.proto")
error_details = _namespace("google/rpc/error_details.proto")


def methods(service: str):
    """(name, kind, request class, response class) of each method of `service` (a full
    name); kind is "unary_unary", "unary_stream", "stream_unary" or "stream_stream", the
    name of the grpc.Channel method that calls it."""
    for method in POOL.FindServiceByName(service).methods:
        client, server = _STREAMING[(service, method.name)]
        kind = ("stream" if client else "unary") + "_" + ("stream" if server else "unary")
        yield (method.name, kind, _message(method.input_type), _message(method.output_type))


class Stub:
    """A client stub of one service of the schema: one attribute per method, made by the
    channel's unary_unary / unary_stream / stream_unary / stream_stream (a grpc.Channel or a
    grpc.aio.Channel), called like protoc's generated stubs."""

    def __init__(self, channel, service: str):
        for name, kind, request, response in methods(service):
            setattr(self, name, getattr(channel, kind)(
                f"/{service}/{name}", request_serializer=request.SerializeToString,
                response_deserializer=response.FromString))
