"""Bearer-token authentication and the bind-address rule.

The daemon binds 127.0.0.1 by default and then needs no token. Binding anything else (a robot's
LAN address, 0.0.0.0) without a token is refused at start-up (:func:`check_bind`); with a token,
every HTTP request and every websocket handshake must carry ``Authorization: Bearer <token>``.
A websocket without it is closed with 4401 *before* the handshake is accepted, so nothing leaks.
Tokens are compared in constant time.
"""

from __future__ import annotations

import hmac
import ipaddress
from collections.abc import Mapping

LOOPBACK_NAMES = frozenset({"localhost", "localhost.localdomain", "ip6-localhost"})
WS_UNAUTHORIZED = 4401  # websocket close code: 4000 + HTTP 401


class AuthConfigError(RuntimeError):
    """The daemon would bind a non-loopback address without a token."""


def is_loopback(host: str) -> bool:
    """True for 127.0.0.0/8, ::1 and localhost names; False for 0.0.0.0 and everything else."""
    h = host.strip().strip("[]").lower()
    if h in LOOPBACK_NAMES:
        return True
    try:
        return ipaddress.ip_address(h).is_loopback
    except ValueError:
        return False


def check_bind(host: str, token: str | None) -> str | None:
    """Return the token the app must require (None = open on loopback), or raise.

    A token given on loopback is still enforced: whoever sets one expects it to be checked.
    """
    if token is not None and not token.strip():
        token = None
    if token is None and not is_loopback(host):
        raise AuthConfigError(
            f"refusing to bind {host!r} without a token: set SPARKD_TOKEN (or api.token), "
            "or bind 127.0.0.1"
        )
    return token


def bearer_ok(headers: Mapping[str, str], token: str | None) -> bool:
    """Does `headers` carry ``Authorization: Bearer <token>``? Always True when no token is set."""
    if token is None:
        return True
    value = headers.get("authorization", "")
    scheme, _, given = value.partition(" ")
    if scheme.lower() != "bearer" or not given:
        return False
    return hmac.compare_digest(given.strip().encode(), token.encode())
