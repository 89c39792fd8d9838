# SPDX-License-Identifier: Apache-2.0
"""Client: the blocking client of evasion.v1.EvasionService (one method per RPC).

A Client owns one gRPC channel (HTTP/2 connection) made with the retry service config
(_channel.py), sends the bearer token with every call and gives every unary call a
deadline (timeout, 30 s unless told). Methods take plain values and return the frozen
dataclasses of _types.py; a failed call raises the EvasionError subclass of its gRPC
code, with the field of the server's BadRequest detail. Thread-safe: one Client may be
shared by threads (gRPC channels are); close() it, or use it as a context manager.
"""

from typing import Iterable, Iterator, Optional, Union

import grpc

from evasion_client import _channel, _types
from evasion_client._errors import EvasionError, Internal, from_rpc_error, from_status
from evasion_client._proto import Stub, health


class _BatchOrder:
    """The items of a ComputeStrategyBatch answer in request order (by their index), each
    a StrategyResult or the EvasionError of that item; Internal when the server skips or
    repeats an index."""

    def __init__(self, errors: str):
        if errors not in ("return", "raise"):
            raise ValueError(f"errors must be 'return' or 'raise' (got {errors!r})")
        self.raise_errors = errors == "raise"
        self.expected = 0
        self.pending = {}

    def add(self, item):
        if item.index < self.expected or item.index in self.pending:
            raise Internal(f"the stream answered item {item.index} twice")
        self.pending[item.index] = item
        while self.expected in self.pending:
            it = self.pending.pop(self.expected)
            self.expected += 1
            if it.HasField("result"):
                yield _types.strategy_result(it.result)
            else:
                err = from_status(it.error)
                if self.raise_errors:
                    raise err
                yield err

    def finish(self, sent: int, failure):
        if self.pending or self.expected != sent:
            raise Internal(f"the stream ended after {self.expected} of {sent} items")
        if failure:
            index, e = failure
            if isinstance(e, EvasionError):
                raise type(e)(f"scenario {index}: {e.message}", e.field, code=e.code)
            raise e


class _Requests:
    """The scenarios as requests, converted one at a time as the stream pulls them. A
    scenario that cannot be converted (or an iterable that raises) ends the stream there;
    the error is raised after the answers to the scenarios before it."""

    def __init__(self, scenarios):
        self.scenarios = scenarios
        self.sent = 0
        self.failure = None

    def _next(self, item):
        try:
            return _types.scenario_request(item)
        except Exception as e:  # noqa: BLE001 - re-raised by _BatchOrder.finish
            self.failure = (self.sent, e)
            return None

    def __iter__(self):
        try:
            for item in self.scenarios:
                request = self._next(item)
                if request is None:
                    return
                self.sent += 1
                yield request
        except Exception as e:  # noqa: BLE001 - the caller's iterable raised
            self.failure = (self.sent, e)

    async def __aiter__(self):
        try:
            if hasattr(self.scenarios, "__aiter__"):
                async for item in self.scenarios:
                    request = self._next(item)
                    if request is None:
                        return
                    self.sent += 1
                    yield request
            else:
                for request in self:  # records its own failure
                    yield request
        except Exception as e:  # noqa: BLE001 - the caller's iterable raised
            self.failure = (self.sent, e)


class _Methods:
    """The RPC methods Client and AsyncClient share: each turns plain values into its
    request and the answer into a _types value. The client's own _unary makes the call:
    Client's at once, AsyncClient's as a coroutine (so there the request is built, and bad
    input raised, when the call is awaited); compute_many's stream is the client's _batch."""

    def _open(self, channel) -> None:
        self._channel = channel
        self._stub = Stub(channel, _channel.SERVICE)
        self._health = Stub(channel, _channel.HEALTH)

    def _timeout(self, timeout: Optional[float]) -> float:
        return self.timeout if timeout is None else timeout

    def compute_strategy(self, evaders, u_min: float, u_max: float, *, pursuer=(0.0, 0.0),
                         algorithm: Union[_types.Algorithm, str] = _types.Algorithm.EXACT,
                         pursuit: Union[_types.Pursuit, str] = _types.Pursuit.MANHATTAN,
                         delta: float = 0.0, seed: int = 0, seq_grec_max_passes: int = 0,
                         include_intercepts: bool = True,
                         timeout: Optional[float] = None) -> _types.StrategyResult:
        """The evaders' speeds (captured in the given order) and the capture time."""
        return self._unary(self._stub.ComputeStrategy, timeout, _types.strategy_result,
                           _types.strategy_request, evaders, u_min, u_max, pursuer,
                           algorithm, pursuit, delta, seed, seq_grec_max_passes,
                           include_intercepts)

    def intercept_time(self, evaders, speeds, *, pursuer=(0.0, 0.0),
                       pursuit: Union[_types.Pursuit, str] = _types.Pursuit.MANHATTAN,
                       u_min: Optional[float] = None, u_max: Optional[float] = None,
                       include_intercepts: bool = True,
                       timeout: Optional[float] = None) -> _types.InterceptTimeResult:
        """The capture time of evaders moving at the given speeds (one per evader)."""
        return self._unary(self._stub.InterceptTime, timeout, _types.intercept_time_result,
                           _types.intercept_time_request, evaders, speeds, pursuer, pursuit,
                           u_min, u_max, include_intercepts)

    def upper_bound(self, n: int, u_min: float, u_max: float, area: float, *,
                    delta_x: float = 0.0, delta_y: float = 0.0, n_max: Optional[int] = None,
                    area_max: Optional[float] = None, area_min: Optional[float] = None,
                    include_curve: bool = False, curve_points: int = 0,
                    timeout: Optional[float] = None) -> _types.UpperBoundResult:
        """The large-n upper bound on the capture time (docs/upper-bound.md)."""
        return self._unary(self._stub.UpperBound, timeout, _types.upper_bound_result,
                           _types.upper_bound_request, n, u_min, u_max, area, delta_x,
                           delta_y, n_max, area_max, area_min, include_curve, curve_points)

    def capture_tour(self, evaders, u_min: float, u_max: float, fast, *, pursuer=(0.0, 0.0),
                     max_passes: int = 0, include_intercepts: bool = True,
                     time_limit_seconds: float = 0.0,
                     timeout: Optional[float] = None) -> _types.CaptureTourResult:
        """The bound's capture tour: the u_max group, a crossing, then the u_min group.

        time_limit_seconds > 0 is one wall budget for both path searches (split by their
        point counts; docs/service.md); 0 lets max_passes decide the effort.
        """
        return self._unary(self._stub.CaptureTour, timeout, _types.capture_tour_result,
                           _types.capture_tour_request, evaders, u_min, u_max, fast, pursuer,
                           max_passes, include_intercepts, time_limit_seconds)

    def plan_capture(self, pursuers, evaders, u_min: float, u_max: float, *,
                     pursuit: Union[_types.Pursuit, str] = _types.Pursuit.MANHATTAN,
                     speeds=(), method: Union[_types.PlanMethod, str] = _types.PlanMethod.AUTO,
                     seed: int = 0, timeout: Optional[float] = None) -> _types.PlanResult:
        """Which pursuer takes which evader, in which order (docs/plan.md)."""
        return self._unary(self._stub.PlanCapture, timeout, _types.plan_result,
                           _types.plan_capture_request, pursuers, evaders, u_min, u_max,
                           pursuit, speeds, method, seed)

    def health(self, service: str = "", *, timeout: Optional[float] = None) -> str:
        """grpc.health.v1 Check: "SERVING", "NOT_SERVING", ... ("" is the whole server)."""
        return self._unary(self._health.Check, timeout, _serving_status,
                           _health_request, service)

    def compute_many(self, scenarios: Iterable, *, timeout: Optional[float] = None,
                     errors: str = "return") -> Iterator[
                         Union[_types.StrategyResult, EvasionError]]:
        """Many ComputeStrategy scenarios on one ComputeStrategyBatch stream.

        scenarios: an iterable of Scenario(...) or dicts of compute_strategy's arguments,
        consumed lazily as the stream's flow control admits requests (AsyncClient: an
        async iterable too). Yields one value per scenario, in order: its StrategyResult,
        or (errors="return", the default) the EvasionError of that scenario alone;
        errors="raise" raises it and ends the stream. A call-level failure (UNAVAILABLE,
        UNAUTHENTICATED, DEADLINE_EXCEEDED) raises. timeout: the whole stream's deadline in
        seconds (None: no deadline). Closing the iterator early cancels the stream. The
        call starts at the first next() (AsyncClient: an async iterator, `async for`).
        """
        order = _BatchOrder(errors)  # checks `errors` now, not at the first answer
        return self._batch(_Requests(scenarios), order, timeout)


def _health_request(service: str):
    return health.HealthCheckRequest(service=service)


def _serving_status(response) -> str:
    return health.HealthCheckResponse.ServingStatus.Name(response.status)


class Client(_Methods):
    """A connection to the evasion service.

    target: "host:port". token: the bearer token (--auth-token-file on the server), sent
    as "authorization: Bearer <token>". tls: None (plaintext), True (system roots), a CA
    file path or PEM bytes, or a TLS(...) for mutual TLS. timeout: each unary call's
    deadline in seconds. retry: the service config's retry of UNAVAILABLE (a dict of
    service_config()'s keyword arguments). max_receive_bytes: the largest answer.
    """

    def __init__(self, target: str, token: Optional[str] = None, tls=None,
                 timeout: float = _channel.DEFAULT_TIMEOUT, retry: Optional[dict] = None,
                 max_receive_bytes: int = 64 << 20):
        tls = _channel.configure(self, target, token, tls, timeout, retry, max_receive_bytes)
        if tls is None:
            self._open(grpc.insecure_channel(target, options=self.channel_options))
        else:
            self._open(grpc.secure_channel(target, tls.credentials(),
                                           options=self.channel_options))

    def close(self) -> None:
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _unary(self, method, timeout, answer, request, *args):
        request = request(*args)
        try:
            response = method(request, timeout=self._timeout(timeout), metadata=self._metadata)
        except grpc.RpcError as e:
            raise from_rpc_error(e) from e
        return answer(response)

    def _batch(self, requests, order, timeout):
        call = self._stub.ComputeStrategyBatch(iter(requests), timeout=timeout,
                                               metadata=self._metadata)
        try:
            for item in call:
                yield from order.add(item)
        except grpc.RpcError as e:
            raise from_rpc_error(e) from e
        finally:
            call.cancel()
        order.finish(requests.sent, requests.failure)
