"""`WS /v1/episodes/{id}/stream`: JSON events of one episode (`hello`, `tick`, `token`, `end`).

Each client has its own bounded queue fed by the episode's `Broadcast`; the episode never waits
for a client. A client falls behind in two ways, both end in a drop (counted on /metrics as
`sparkd_ws_dropped_clients_total`) and a close with 1013 ("try again later"): its queue fills
(the broadcast drops it), or one send blocks longer than `stream_send_timeout_s` (it stopped
reading and the socket buffers are full). An unknown episode is refused with 4404 before accept.
"""

from __future__ import annotations

import asyncio
import contextlib
import json

from fastapi import APIRouter, WebSocket, WebSocketDisconnect

from sparkd.api.state import DaemonWsDep
from sparkd.runtime.episodes import EpisodeNotFound

router = APIRouter(tags=["stream"])

WS_NOT_FOUND = 4404
WS_SLOW_CONSUMER = 1013


async def _drain(websocket: WebSocket) -> None:
    """Read (and ignore) client frames so a disconnect is noticed."""
    with contextlib.suppress(WebSocketDisconnect, RuntimeError):
        while True:
            msg = await websocket.receive()
            if msg["type"] == "websocket.disconnect":
                return


@router.websocket("/v1/episodes/{episode_id}/stream")
async def stream(websocket: WebSocket, episode_id: str, d: DaemonWsDep) -> None:
    try:
        ep = d.episodes.get(episode_id)
    except EpisodeNotFound:
        await websocket.close(code=WS_NOT_FOUND, reason=f"no episode {episode_id}")
        return
    sub = ep.broadcast.subscribe()
    d.metrics.ws_clients.inc()
    slow = False
    try:
        await websocket.accept()
        await websocket.send_text(
            json.dumps({"type": "hello", "episode": ep.id, "status": ep.status})
        )
        reader = asyncio.create_task(_drain(websocket))
        try:
            while True:
                getter = asyncio.ensure_future(sub.get())
                done, _ = await asyncio.wait({getter, reader}, return_when=asyncio.FIRST_COMPLETED)
                if getter not in done:  # the client went away
                    getter.cancel()
                    return
                event = getter.result()
                if event is None:
                    slow = sub.dropped
                    break
                d.metrics.ws_events.labels(event.get("type", "?")).inc()
                try:
                    await asyncio.wait_for(
                        websocket.send_text(json.dumps(event)), d.stream_send_timeout_s
                    )
                except TimeoutError:
                    slow = True
                    if not sub.dropped:  # else its queue filled meanwhile: counted already
                        d.metrics.ws_dropped.inc()
                    return  # abandon: the socket is stuck, uvicorn tears it down
        finally:
            reader.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await reader
        with contextlib.suppress(Exception):
            if slow:
                await asyncio.wait_for(
                    websocket.close(code=WS_SLOW_CONSUMER, reason="slow consumer: dropped"), 1.0
                )
            else:
                await asyncio.wait_for(websocket.close(code=1000), 1.0)
    except (WebSocketDisconnect, RuntimeError):
        pass
    finally:
        sub.close()
        d.metrics.ws_clients.dec()
