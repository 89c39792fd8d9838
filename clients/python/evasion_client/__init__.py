# SPDX-License-Identifier: Apache-2.0
"""evasion_client: the Python client of the evasion service (evasion.v1.EvasionService).

    from evasion_client import Client
    with Client("localhost:50051") as c:
        r = c.compute_strategy([(1, 2), (-1, 3)], u_min=0.2, u_max=0.6)
        print(r.total_time, r.speeds)

Client (blocking) and AsyncClient (grpc.aio) have one method per RPC; answers are frozen
dataclasses, failures EvasionError subclasses with .code, .message and .field. See
clients/python/README.md.
"""

from evasion_client._aio import AsyncClient
from evasion_client._channel import DEFAULT_TIMEOUT, TLS, service_config
from evasion_client._client import Client
from evasion_client._errors import (Cancelled, DeadlineExceeded, EvasionError,
                                    FailedPrecondition, Internal, InvalidArgument, NotFound,
                                    OutOfRange, PermissionDenied, ResourceExhausted,
                                    Unauthenticated, Unavailable, Unimplemented)
from evasion_client._types import (Algorithm, BoundParts, CaptureTourResult, Intercept,
                                   InterceptTimeResult, PlanMethod, PlanResult, PursuerPlan,
                                   Pursuit, Scenario, StrategyResult, UpperBoundResult)

__version__ = "1.0.0"

__all__ = [
    "AsyncClient", "Client", "DEFAULT_TIMEOUT", "TLS", "service_config", "Algorithm",
    "Pursuit", "PlanMethod", "Scenario", "Intercept", "StrategyResult", "InterceptTimeResult",
    "BoundParts", "UpperBoundResult", "CaptureTourResult", "PursuerPlan", "PlanResult",
    "EvasionError", "InvalidArgument", "FailedPrecondition", "OutOfRange",
    "ResourceExhausted", "Unauthenticated", "PermissionDenied", "Unavailable",
    "DeadlineExceeded", "Cancelled", "Unimplemented", "NotFound", "Internal",
]
