# SPDX-License-Identifier: Apache-2.0
"""The pieces without a server: the stream's reordering and its checks, enum names, the
mapping of a google.rpc.Status to its exception."""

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


def test_the_schema_lives_in_a_pool_of_its_own():
    from google.protobuf import descriptor_pool
    from evasion_client import _proto
    assert pb.DESCRIPTOR.pool is _proto.POOL
    assert pb.ComputeStrategyRequest.DESCRIPTOR.file.pool is _proto.POOL
    with pytest.raises(KeyError):
        descriptor_pool.Default().FindFileByName("evasion/v1/evasion.proto")
