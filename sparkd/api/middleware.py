"""Pure-ASGI guards that run before any route: bearer auth (HTTP and websocket) and body size.

Written as raw ASGI rather than ``BaseHTTPMiddleware`` so that they also cover websocket
handshakes and never buffer a body: a request announcing more than ``max_body`` bytes is refused
with 413 before it is read, and a chunked one is cut off as soon as it crosses the limit.
"""

from __future__ import annotations

import json
from typing import Any

from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from sparkd.api.auth import WS_UNAUTHORIZED, bearer_ok

_OPEN_PATHS = frozenset({"/healthz"})  # liveness probes work without a token


class BodyTooLarge(HTTPException):
    """Raised from `receive` when a streamed body crosses the limit.

    An HTTPException, so that FastAPI's body parsing passes it through as a 413 (it turns other
    exceptions raised while reading the body into 400).
    """

    def __init__(self, limit: int) -> None:
        super().__init__(413, f"request body over {limit} bytes")


async def _send_json(send: Send, status: int, body: dict[str, Any], headers: list[Any]) -> None:
    data = json.dumps(body).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(data)).encode()),
                *headers,
            ],
        }
    )
    await send({"type": "http.response.body", "body": data})


class GuardMiddleware:
    """Auth for every HTTP/websocket request (except /healthz) and bounded request bodies."""

    def __init__(self, app: ASGIApp, *, token: str | None, max_body: int) -> None:
        self.app = app
        self.token = token
        self.max_body = max_body

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        kind = scope["type"]
        if kind not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
        if (
            self.token is not None
            and scope["path"] not in _OPEN_PATHS
            and not bearer_ok(headers, self.token)
        ):
            if kind == "websocket":
                # Close during the handshake: the client sees 403 / close code 4401 and the
                # route (and anything it would stream) never runs.
                await receive()  # websocket.connect
                await send({"type": "websocket.close", "code": WS_UNAUTHORIZED})
            else:
                await _send_json(
                    send,
                    401,
                    {"error": "unauthorized", "detail": "missing or invalid bearer token"},
                    [(b"www-authenticate", b"Bearer")],
                )
            return
        if kind == "websocket":
            await self.app(scope, receive, send)
            return
        length = headers.get("content-length")
        if length is not None and (not length.isdigit() or int(length) > self.max_body):
            await _send_json(
                send,
                413,
                {
                    "error": "payload_too_large",
                    "detail": f"request body over {self.max_body} bytes",
                },
                [],
            )
            return
        await self._bounded(scope, receive, send)

    async def _bounded(self, scope: Scope, receive: Receive, send: Send) -> None:
        seen = 0
        started = False

        async def limited_receive() -> Message:
            nonlocal seen
            msg = await receive()
            if msg["type"] == "http.request":
                seen += len(msg.get("body", b""))
                if seen > self.max_body:
                    raise BodyTooLarge(self.max_body)
            return msg

        async def tracking_send(msg: Message) -> None:
            nonlocal started
            if msg["type"] == "http.response.start":
                started = True
            await send(msg)

        try:
            await self.app(scope, limited_receive, tracking_send)
        except BodyTooLarge:
            if not started:
                await _send_json(
                    send,
                    413,
                    {
                        "error": "payload_too_large",
                        "detail": f"request body over {self.max_body} bytes",
                    },
                    [],
                )
