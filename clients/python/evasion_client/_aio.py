# SPDX-License-Identifier: Apache-2.0
"""AsyncClient: Client's methods as coroutines over grpc.aio (one channel per client).

The same arguments, answers, errors, deadlines, token, TLS and retry service config as
Client (_client.py); compute_many is an async iterator and accepts an iterable or an
async iterable of scenarios. Use from one event loop (grpc.aio's rule); close() with
await, or `async with AsyncClient(...) as client`.
"""

from typing import AsyncIterator, Optional, Union

import grpc
import grpc.aio

from evasion_client import _channel, _types
from evasion_client._client import _BatchOrder, _Requests
from evasion_client._errors import EvasionError, from_rpc_error
from evasion_client._proto import Stub, health


class AsyncClient:
    """The asyncio variant of Client; see Client for the arguments."""

    def __init__(self, target: str, token: Optional[str] = None, tls=None,
                 timeout: float = _channel.DEFAULT_TIMEOUT, retry: Optional[dict] = None,
                 max_receive_bytes: int = 64 << 20):
        tls = _channel.configure(self, target, token, tls, timeout, retry, max_receive_bytes)
        if tls is None:
            self._channel = grpc.aio.insecure_channel(target, options=self.channel_options)
        else:
            self._channel = grpc.aio.secure_channel(target, tls.credentials(),
                                                    options=self.channel_options)
        self._stub = Stub(self._channel, _channel.SERVICE)
        self._health = Stub(self._channel, _channel.HEALTH)

    async def close(self) -> None:
        await self._channel.close()

    async def __aenter__(self):
        return self

    async def __aexit__(self, *exc):
        await self.close()
        return False

    async def _call(self, method, request, timeout):
        try:
            return await method(request, timeout=self.timeout if timeout is None else timeout,
                                metadata=self._metadata)
        except grpc.RpcError as e:
            raise from_rpc_error(e) from e

    async def compute_strategy(self, evaders, u_min: float, u_max: float, *,
                               pursuer=(0.0, 0.0),
                               algorithm: Union[_types.Algorithm, str] = _types.Algorithm.EXACT,
                               pursuit: Union[_types.Pursuit, str] = _types.Pursuit.MANHATTAN,
                               delta: float = 0.0, seed: int = 0, seq_grec_max_passes: int = 0,
                               include_intercepts: bool = True,
                               timeout: Optional[float] = None) -> _types.StrategyResult:
        request = _types.strategy_request(evaders, u_min, u_max, pursuer, algorithm, pursuit,
                                          delta, seed, seq_grec_max_passes,
                                          include_intercepts)
        return _types.strategy_result(
            await self._call(self._stub.ComputeStrategy, request, timeout))

    async def intercept_time(self, evaders, speeds, *, pursuer=(0.0, 0.0),
                             pursuit: Union[_types.Pursuit, str] = _types.Pursuit.MANHATTAN,
                             u_min: Optional[float] = None, u_max: Optional[float] = None,
                             include_intercepts: bool = True,
                             timeout: Optional[float] = None) -> _types.InterceptTimeResult:
        request = _types.intercept_time_request(evaders, speeds, pursuer, pursuit, u_min,
                                                u_max, include_intercepts)
        return _types.intercept_time_result(
            await self._call(self._stub.InterceptTime, request, timeout))

    async def upper_bound(self, n: int, u_min: float, u_max: float, area: float, *,
                          delta_x: float = 0.0, delta_y: float = 0.0,
                          n_max: Optional[int] = None, area_max: Optional[float] = None,
                          area_min: Optional[float] = None, include_curve: bool = False,
                          curve_points: int = 0,
                          timeout: Optional[float] = None) -> _types.UpperBoundResult:
        request = _types.upper_bound_request(n, u_min, u_max, area, delta_x, delta_y, n_max,
                                             area_max, area_min, include_curve, curve_points)
        return _types.upper_bound_result(
            await self._call(self._stub.UpperBound, request, timeout))

    async def capture_tour(self, evaders, u_min: float, u_max: float, fast, *,
                           pursuer=(0.0, 0.0), max_passes: int = 0,
                           include_intercepts: bool = True,
                           time_limit_seconds: float = 0.0,
                           timeout: Optional[float] = None) -> _types.CaptureTourResult:
        request = _types.capture_tour_request(evaders, u_min, u_max, fast, pursuer,
                                              max_passes, include_intercepts,
                                              time_limit_seconds)
        return _types.capture_tour_result(
            await self._call(self._stub.CaptureTour, request, timeout))

    async def plan_capture(self, pursuers, evaders, u_min: float, u_max: float, *,
                           pursuit: Union[_types.Pursuit, str] = _types.Pursuit.MANHATTAN,
                           speeds=(),
                           method: Union[_types.PlanMethod, str] = _types.PlanMethod.AUTO,
                           seed: int = 0,
                           timeout: Optional[float] = None) -> _types.PlanResult:
        request = _types.plan_capture_request(pursuers, evaders, u_min, u_max, pursuit,
                                              speeds, method, seed)
        return _types.plan_result(await self._call(self._stub.PlanCapture, request, timeout))

    async def health(self, service: str = "", *, timeout: Optional[float] = None) -> str:
        r = await self._call(self._health.Check,
                             health.HealthCheckRequest(service=service), timeout)
        return health.HealthCheckResponse.ServingStatus.Name(r.status)

    def compute_many(self, scenarios, *, timeout: Optional[float] = None,
                     errors: str = "return") -> AsyncIterator[
                         Union[_types.StrategyResult, EvasionError]]:
        """Client.compute_many as an async iterator (`async for r in client.compute_many(..)`)."""
        order = _BatchOrder(errors)  # checks `errors` now, not at the first answer
        return self._batch(scenarios, order, timeout)

    async def _batch(self, scenarios, order, timeout):
        requests = _Requests(scenarios)
        call = self._stub.ComputeStrategyBatch(requests.__aiter__(), timeout=timeout,
                                               metadata=self._metadata)
        try:
            async for item in call:
                for value in order.add(item):
                    yield value
        except grpc.RpcError as e:
            raise from_rpc_error(e) from e
        finally:
            call.cancel()
        order.finish(requests.sent, requests.failure)
