"""Light client of the sparkd daemon: episodes over REST, events over websocket, zenoh streams.

Depends only on httpx, websockets, zenoh, msgpack and numpy (no torch), so it runs on a laptop or
on the robot. `SparkdClient` talks to the control plane; `subscribe_stream` decodes live zenoh
traffic (`vlm/token`, `bridge/slots`, `plan/traj`, ...) with `sparkd_client.wire`.
"""

from __future__ import annotations

import contextlib
import json
import queue
from collections.abc import AsyncIterator, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import httpx

from sparkd_client.wire import KeySpace, WireError, decode


class SparkdError(RuntimeError):
    """An error reply of the daemon (`status`, and the JSON `error` / `detail`)."""

    def __init__(self, status: int, body: Any) -> None:
        detail = body.get("detail") if isinstance(body, dict) else body
        super().__init__(f"HTTP {status}: {detail}")
        self.status = status
        self.body = body


class SparkdClient:
    """Synchronous REST client; `events()` is async (websocket)."""

    def __init__(self, url: str = "http://127.0.0.1:8600", token: str | None = None, timeout: float = 30.0) -> None:  # fmt: skip
        self.url = url.rstrip("/")
        self.token = token
        self._headers = {"Authorization": f"Bearer {token}"} if token else {}
        self._http = httpx.Client(base_url=self.url, headers=self._headers, timeout=timeout)

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> SparkdClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _call(self, method: str, path: str, **kw: Any) -> Any:
        r = self._http.request(method, path, **kw)
        try:
            body = r.json()
        except ValueError:
            body = r.text
        if r.status_code >= 400:
            raise SparkdError(r.status_code, body)
        return body

    # -- REST ----------------------------------------------------------------------------
    def health(self) -> dict[str, Any]:
        return dict(self._call("GET", "/healthz"))

    def ready(self) -> bool:
        return self._http.get("/readyz").status_code == 200

    def processes(self) -> list[dict[str, Any]]:
        return list(self._call("GET", "/v1/processes"))

    def start_episode(self, **request: Any) -> dict[str, Any]:
        """`start_episode(task="vln", scene={"kind": "office", "seed": 0}, method="stream")`."""
        return dict(self._call("POST", "/v1/episodes", json=request))

    def episodes(self) -> list[dict[str, Any]]:
        return list(self._call("GET", "/v1/episodes"))

    def episode(self, episode_id: str) -> dict[str, Any]:
        return dict(self._call("GET", f"/v1/episodes/{episode_id}"))

    def stop_episode(self, episode_id: str) -> dict[str, Any]:
        return dict(self._call("POST", f"/v1/episodes/{episode_id}/stop"))

    def clock(self) -> dict[str, Any]:
        return dict(self._call("GET", "/v1/clock"))

    def set_clock(self, mode: str, dt: float = 0.05) -> dict[str, Any]:
        return dict(self._call("PUT", "/v1/clock", json={"mode": mode, "dt": dt}))

    def advance(self, ticks: int | None = None, dt: float | None = None) -> dict[str, Any]:
        body = {"ticks": ticks} if ticks is not None else {"dt": dt}
        return dict(self._call("POST", "/v1/clock/advance", json=body))

    # -- websocket -----------------------------------------------------------------------
    async def events(self, episode_id: str) -> AsyncIterator[dict[str, Any]]:
        """Events of an episode (`hello`, `tick`, `token`, `end`) until the stream ends."""
        import websockets

        ws_url = self.url.replace("http://", "ws://").replace("https://", "wss://")
        async with websockets.connect(
            f"{ws_url}/v1/episodes/{episode_id}/stream", additional_headers=self._headers
        ) as ws:
            async for raw in ws:
                event = json.loads(raw)
                yield event
                if event.get("type") == "end":
                    return


# -- zenoh ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class StreamMessage:
    key: str
    message: Any  # a decoded sparkd_client.wire message


STREAM_KEYS = ("vlm/token", "bridge/slots", "plan/traj")


def subscribe_stream(
    connect: Sequence[str],
    *,
    robot: str = "robot0",
    prefix: str = "sparkd",
    keys: Sequence[str] = STREAM_KEYS,
    timeout: float | None = None,
    first_timeout: float | None = None,
    max_queue: int = 10_000,
) -> Iterator[StreamMessage]:
    """Decoded messages from the daemon's zenoh endpoint(s) (e.g. `tcp/robot.local:7447`).

    Payloads that fail to decode are skipped; when the local queue is full the newest are
    dropped. Iteration stops after `timeout` s without a message (None: never); the wait for
    the first message uses `first_timeout` (default: `timeout`).
    """
    import zenoh

    space = KeySpace(prefix=prefix, robot=robot)
    cfg = zenoh.Config()
    cfg.insert_json5("mode", '"client"')
    cfg.insert_json5("connect/endpoints", json.dumps(list(connect)))
    cfg.insert_json5("scouting/multicast/enabled", "false")
    q: queue.Queue[StreamMessage] = queue.Queue(max_queue)

    def on_sample(sample: Any) -> None:
        try:
            msg = decode(sample.payload.to_bytes())
        except WireError:
            return
        with contextlib.suppress(queue.Full):
            q.put_nowait(StreamMessage(str(sample.key_expr), msg))

    session = zenoh.open(cfg)
    subs = [session.declare_subscriber(space.robot_key(k), on_sample) for k in keys]
    try:
        wait = first_timeout if first_timeout is not None else timeout
        while True:
            try:
                item = q.get(timeout=wait)
            except queue.Empty:
                return
            wait = timeout
            yield item
    finally:
        for s in subs:
            s.undeclare()
        session.close()
