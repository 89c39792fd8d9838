# SPDX-License-Identifier: Apache-2.0
"""The pieces without a server: the stream's reordering and its checks, enum names, the
mapping of a google.rpc.Status to its exception."""

import os
import subprocess
import sys

import grpc
import pytest

import evasion_client as ec
from evasion_client._client import _BatchOrder
from evasion_client._errors import from_status
from evasion_client._proto import error_details, evasion as pb, status as rpc_status


class Item:
    """A ComputeStrategyBatchItem's shape (index, result or error), without the schema."""

    def __init__(self, index, total=None, error=None):
        self.index, self.error = index, error
        self.result = pb.ComputeStrategyResponse(total_time=total or 0.0, speeds=[0.5])

    def HasField(self, name):
        return name == "result" and self.error is None


def bad_request(code, message, field):
    status = rpc_status.Status(code=code.value[0], message=message)
    bad = error_details.BadRequest()
    bad.field_violations.add(field=field, description=message)
    status.details.add().Pack(bad)
    return status


def test_items_in_any_order_come_out_in_request_order():
    order = _BatchOrder("return")
    out = []
    for i in [2, 0, 3, 1, 5, 4]:
        out += [r.total_time for r in order.add(Item(i, total=float(i)))]
    assert out == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    order.finish(6, None)


def test_a_repeated_or_missing_index_is_internal():
    order = _BatchOrder("return")
    list(order.add(Item(0)))
    with pytest.raises(ec.Internal):
        list(order.add(Item(0)))
    order = _BatchOrder("return")
    list(order.add(Item(1)))
    with pytest.raises(ec.Internal, match="after 0 of 2"):
        order.finish(2, None)


def test_an_error_item_is_returned_or_raised():
    status = bad_request(grpc.StatusCode.INVALID_ARGUMENT, "u_max must be < 1 (got 1.2)",
                         "u_max")
    got = list(_BatchOrder("return").add(Item(0, error=status)))
    assert got == [ec.InvalidArgument("u_max must be < 1 (got 1.2)", "u_max")]
    with pytest.raises(ec.InvalidArgument) as e:
        list(_BatchOrder("raise").add(Item(0, error=status)))
    assert e.value.field == "u_max"
    with pytest.raises(ValueError, match="errors must be"):
        _BatchOrder("ignore")


@pytest.mark.parametrize("code, cls", [
    (grpc.StatusCode.RESOURCE_EXHAUSTED, ec.ResourceExhausted),
    (grpc.StatusCode.OUT_OF_RANGE, ec.OutOfRange),
    (grpc.StatusCode.DEADLINE_EXCEEDED, ec.DeadlineExceeded),
    (grpc.StatusCode.UNAVAILABLE, ec.Unavailable),
    (grpc.StatusCode.DATA_LOSS, ec.EvasionError),
])
def test_each_code_has_its_class(code, cls):
    err = from_status(bad_request(code, "m", "evaders[3].y"))
    assert type(err) is cls and err.code == code and err.field == "evaders[3].y"
    assert isinstance(err, ec.EvasionError)
    plain = from_status(rpc_status.Status(code=code.value[0], message="m"))
    assert plain.field == "" and type(plain) is cls


@pytest.mark.parametrize("name", ["SEQ_GREC", "seq-grec", "Seq_GreC", "ALGORITHM_SEQ_GREC",
                                  ec.Algorithm.SEQ_GREC])
def test_enum_names_in_any_spelling(name):
    assert ec.Algorithm.parse(name, "algorithm") is ec.Algorithm.SEQ_GREC
    assert ec.Algorithm.SEQ_GREC == "SEQ_GREC"


def test_enum_wire_names_round_trip():
    for cls, proto in ((ec.Algorithm, pb.Algorithm), (ec.Pursuit, pb.Pursuit),
                       (ec.PlanMethod, pb.PlanMethod)):
        for member in cls:
            number = proto.Value(member.wire())
            assert cls.from_wire(number, proto, None) is member
    assert ec.PlanMethod.AUTO.wire() == "PLAN_METHOD_UNSPECIFIED"
    assert ec.Algorithm.from_wire(0, pb.Algorithm, ec.Algorithm.EXACT) is ec.Algorithm.EXACT
    assert ec.Algorithm.from_wire(99, pb.Algorithm, ec.Algorithm.EXACT) is ec.Algorithm.EXACT


# What evasion_client._proto builds from schema.binpb; run in this process and, in a
# subprocess, with protobuf's pure-Python implementation (another code path of the
# message classes and descriptors than Debian's default C++ one).
SCHEMA_CHECKS = """
from evasion_client import _proto
kinds = {name: kind for name, kind, _, _ in _proto.methods("evasion.v1.EvasionService")}
assert kinds == {"ComputeStrategy": "unary_unary", "InterceptTime": "unary_unary",
                 "UpperBound": "unary_unary", "CaptureTour": "unary_unary",
                 "ComputeStrategyBatch": "stream_stream", "PlanCapture": "unary_unary"}, kinds
kinds = {name: kind for name, kind, _, _ in _proto.methods("grpc.health.v1.Health")}
assert kinds == {"Check": "unary_unary", "Watch": "unary_stream"}, kinds
r = _proto.health.HealthCheckResponse(status=_proto.health.HealthCheckResponse.SERVING)
assert _proto.health.HealthCheckResponse.ServingStatus.Name(r.status) == "SERVING"
assert _proto.evasion.Algorithm.Value("ALGORITHM_SEQ_GREC") == _proto.evasion.ALGORITHM_SEQ_GREC
bad = _proto.error_details.BadRequest(field_violations=[
    _proto.error_details.BadRequest.FieldViolation(field="u_max", description="d")])
status = _proto.status.Status(code=3, message="m")
status.details.add().Pack(bad)
detail = _proto.status.Status.FromString(status.SerializeToString()).details[0]
assert detail.Is(_proto.error_details.BadRequest.DESCRIPTOR)
got = _proto.error_details.BadRequest()
assert detail.Unpack(got) and got.field_violations[0].field == "u_max"
request = _proto.evasion.ComputeStrategyRequest(u_min=0.2, u_max=0.6)
request.evaders.add(x=1, y=2)
assert _proto.evasion.ComputeStrategyRequest.FromString(request.SerializeToString()) == request
"""


def test_the_schema_builds_classes_and_stub_kinds():
    exec(SCHEMA_CHECKS, {})


def test_the_schema_builds_under_the_pure_python_protobuf():
    env = dict(os.environ, PROTOCOL_BUFFERS_PYTHON_IMPLEMENTATION="python",
               PYTHONPATH=os.pathsep.join(sys.path))
    code = ("from google.protobuf.internal import api_implementation\n"
            "assert api_implementation.Type() == 'python', api_implementation.Type()\n"
            + SCHEMA_CHECKS)
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr


def test_the_schema_lives_in_a_pool_of_its_own():
    from google.protobuf import descriptor_pool
    from evasion_client import _proto
    assert pb.DESCRIPTOR.pool is _proto.POOL
    assert pb.ComputeStrategyRequest.DESCRIPTOR.file.pool is _proto.POOL
    with pytest.raises(KeyError):
        descriptor_pool.Default().FindFileByName("evasion/v1/evasion.proto")
