# SPDX-License-Identifier: Apache-2.0
"""AsyncClient: Client's methods as coroutines over grpc.aio (one channel per client).

The same arguments, answers, errors, deadlines, token, TLS and retry service config as
Client (_client.py); compute_many is an async iterator and accepts an iterable or an
async iterable of scenarios. Use from one event loop (grpc.aio's rule); close() with
await, or `async with AsyncClient(...) as client`.
"""

from typing import Optional

import grpc
import grpc.aio

from evasion_client import _channel
from evasion_client._client import _Methods
from evasion_client._errors import from_rpc_error


class AsyncClient(_Methods):
    """The asyncio variant of Client; see Client for the arguments. Its methods return
    awaitables (coroutines), compute_many an async iterator."""

    def __init__(self, target: str, token: Optional[str] = None, tls=None,
                 timeout: float = _channel.DEFAULT_TIMEOUT, retry: Optional[dict] = None,
                 max_receive_bytes: int = 64 << 20):
        tls = _channel.configure(self, target, token, tls, timeout, retry, max_receive_bytes)
        if tls is None:
            self._open(grpc.aio.insecure_channel(target, options=self.channel_options))
        else:
            self._open(grpc.aio.secure_channel(target, tls.credentials(),
                                               options=self.channel_options))

    async def close(self) -> None:
        await self._channel.close()

    async def __aenter__(self):
        return self

    async def __aexit__(self, *exc):
        await self.close()
        return False

    async def _unary(self, method, timeout, answer, request, *args):
        request = request(*args)
        try:
            response = await method(request, timeout=self._timeout(timeout),
                                    metadata=self._metadata)
        except grpc.RpcError as e:
            raise from_rpc_error(e) from e
        return answer(response)

    async def _batch(self, requests, order, timeout):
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
