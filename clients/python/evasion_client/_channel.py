# SPDX-License-Identifier: Apache-2.0
"""What Client and AsyncClient share: the service config, TLS credentials, call metadata.

The service config (gRPC's JSON "methodConfig") retries UNAVAILABLE with exponential
backoff on every method of evasion.v1.EvasionService and grpc.health.v1.Health: no server
yet, a restart, or a call the server shed under load (it answers UNAVAILABLE with
Retry-After). Other codes are not retried: they are answers. Thread-safe: values only.
"""

import dataclasses
import json
import os
from typing import List, Optional, Tuple, Union

import grpc

DEFAULT_TIMEOUT = 30.0  # seconds, each unary call unless its timeout= says otherwise
SERVICE = "evasion.v1.EvasionService"
HEALTH = "grpc.health.v1.Health"


def service_config(max_attempts: int = 5, initial_backoff: float = 0.1,
                   max_backoff: float = 2.0, backoff_multiplier: float = 2.0) -> dict:
    """The gRPC service config the channels are made with (grpc.service_config)."""
    if not 2 <= max_attempts <= 5:  # gRPC caps maxAttempts at 5
        raise ValueError(f"max_attempts must be in [2, 5] (got {max_attempts})")
    return {
        "methodConfig": [{
            "name": [{"service": SERVICE}, {"service": HEALTH}],
            "retryPolicy": {
                "maxAttempts": max_attempts,
                "initialBackoff": f"{initial_backoff:g}s",
                "maxBackoff": f"{max_backoff:g}s",
                "backoffMultiplier": backoff_multiplier,
                "retryableStatusCodes": ["UNAVAILABLE"],
            },
        }]
    }


@dataclasses.dataclass(frozen=True)
class TLS:
    """TLS for the channel: the CA that signed the server's certificate (a PEM file's path
    or its bytes; None: the system's roots), and for mutual TLS the client's certificate
    chain and key (paths or bytes). server_name overrides the name checked against the
    server's certificate (when the target is an address the certificate does not name)."""
    root_certificates: Union[str, bytes, os.PathLike, None] = None
    certificate_chain: Union[str, bytes, os.PathLike, None] = None
    private_key: Union[str, bytes, os.PathLike, None] = None
    server_name: Optional[str] = None

    def credentials(self) -> grpc.ChannelCredentials:
        if (self.certificate_chain is None) != (self.private_key is None):
            raise ValueError("TLS: certificate_chain and private_key go together")
        return grpc.ssl_channel_credentials(
            root_certificates=_pem(self.root_certificates, "root_certificates"),
            private_key=_pem(self.private_key, "private_key"),
            certificate_chain=_pem(self.certificate_chain, "certificate_chain"))


def _pem(value, name: str) -> Optional[bytes]:
    if value is None or isinstance(value, bytes):
        return value
    try:
        with open(value, "rb") as f:
            return f.read()
    except OSError as e:
        raise ValueError(f"TLS {name}: cannot read {value}: {e.strerror}") from None


def as_tls(tls) -> Optional[TLS]:
    """Client(tls=...): None (plaintext), True (system roots), a TLS, a CA path or bytes."""
    if tls is None or tls is False:
        return None
    if tls is True:
        return TLS()
    if isinstance(tls, TLS):
        return tls
    if isinstance(tls, (str, bytes, os.PathLike)):
        return TLS(root_certificates=tls)
    raise TypeError(f"tls must be None, True, a TLS, or a CA file path or PEM bytes "
                    f"(got {type(tls).__name__})")


def channel_options(config: dict, tls: Optional[TLS],
                    max_receive_bytes: int) -> List[Tuple[str, object]]:
    options = [("grpc.service_config", json.dumps(config)), ("grpc.enable_retries", 1),
               ("grpc.max_receive_message_length", max_receive_bytes)]
    if tls is not None and tls.server_name:
        options.append(("grpc.ssl_target_name_override", tls.server_name))
    return options


def metadata(token: Optional[str]) -> Tuple[Tuple[str, str], ...]:
    if token is None:
        return ()
    if not isinstance(token, str) or not token or any(c in token for c in "\r\n"):
        raise ValueError("token must be a non-empty string on one line")
    return (("authorization", f"Bearer {token}"),)


def configure(client, target: str, token: Optional[str], tls, timeout: float,
              retry: Optional[dict], max_receive_bytes: int) -> Optional[TLS]:
    """The constructor arguments Client and AsyncClient share, checked and set on `client`
    (target, timeout, service_config, channel_options, _metadata); returns the TLS, or None
    for plaintext, for the caller's own (blocking or grpc.aio) channel."""
    if not isinstance(target, str) or not target:
        raise ValueError("target must be 'host:port'")
    if not (isinstance(timeout, (int, float)) and timeout > 0):
        raise ValueError(f"timeout must be > 0 seconds (got {timeout!r})")
    client.target = target
    client.timeout = float(timeout)
    client.service_config = service_config(**(retry or {}))
    client._metadata = metadata(token)
    tls = as_tls(tls)
    client.channel_options = channel_options(client.service_config, tls, max_receive_bytes)
    return tls
