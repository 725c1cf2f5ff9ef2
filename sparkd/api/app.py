"""`create_app(settings)`: the FastAPI control plane of the daemon (DESIGN §7).

The lifespan opens every resource and closes it in reverse: the zenoh session (listening on the
daemon's endpoint, which the component processes connect to), the bus subscribers that feed the
episode events and /metrics, a `TaskGroup` that owns every background task, and the process
supervisor with the reasoner and planner. Nothing is created at import time; the settings are
built by the caller (`sparkd serve`) and passed in.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import os
from collections.abc import AsyncIterator, Sequence
from contextlib import AsyncExitStack, asynccontextmanager
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from sparkd.api import clock as clock_routes
from sparkd.api import episodes, health, processes, stream
from sparkd.api import metrics as metrics_routes
from sparkd.api.auth import check_bind
from sparkd.api.metrics import DaemonMetrics
from sparkd.api.middleware import GuardMiddleware
from sparkd.api.state import Daemon
from sparkd.bus.counters import BusCounters
from sparkd.bus.liveliness import LivelinessEvent, LivelinessWatcher
from sparkd.bus.pubsub import Subscriber
from sparkd.bus.session import open_session
from sparkd.clock import WallClock
from sparkd.runtime.control import ControlPublisher, control_key
from sparkd.runtime.episodes import EpisodeManager
from sparkd.runtime.lockstep import ClockController, ClockMode
from sparkd.runtime.supervisor import ProcessSpec, Supervisor
from sparkd.wire import Metrics, PlanTraj, VlmToken

log = logging.getLogger(__name__)

COMPONENTS = ("reasoner", "planner")
DEFAULT_MAX_BODY = 64 * 1024
CONTROL_REPUBLISH_S = 1.0


def _opt(section: Any, name: str, default: Any) -> Any:
    value = getattr(section, name, default)
    return default if value is None else value


def child_config(settings: Any) -> dict[str, Any]:
    """The config handed to component processes (JSON; the API token never leaves the daemon)."""
    data: dict[str, Any] = settings.model_dump(mode="json")
    api = data.get("api")
    if isinstance(api, dict):
        api.pop("token", None)
    return data


def _field_path(loc: tuple[Any, ...] | list[Any]) -> str:
    parts = [str(p) for p in loc]
    if parts and parts[0] == "body":
        parts = parts[1:]
    return ".".join(parts) or "body"


async def _http_error(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, StarletteHTTPException)
    names = {401: "unauthorized", 404: "not_found", 409: "conflict", 413: "payload_too_large"}
    return JSONResponse(
        {"error": names.get(exc.status_code, "http_error"), "detail": exc.detail},
        status_code=exc.status_code,
        headers=getattr(exc, "headers", None),
    )


async def _validation_error(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    errors = [
        {"field": _field_path(e.get("loc", ())), "message": str(e.get("msg", "invalid"))}
        for e in exc.errors()
    ]
    summary = "; ".join(f"{e['field']}: {e['message']}" for e in errors)
    return JSONResponse(
        {"error": "validation_error", "detail": summary, "fields": errors}, status_code=422
    )


async def _internal_error(request: Request, exc: Exception) -> JSONResponse:
    log.exception("unhandled error on %s %s", request.method, request.url.path, exc_info=exc)
    return JSONResponse(
        {"error": "internal", "detail": f"{type(exc).__name__}: {exc}"}, status_code=500
    )


def create_app(settings: Any, *, components: Sequence[str] = COMPONENTS) -> FastAPI:
    """Build the control-plane app. Raises `AuthConfigError` for a non-loopback bind w/o token.

    `components` are the supervised processes started with the app (tests pass `()` to exercise
    the control plane alone).
    """
    api = settings.api
    token = check_bind(str(api.host), _opt(api, "token", None) or os.environ.get("SPARKD_TOKEN"))
    max_body = int(_opt(api, "max_body_bytes", DEFAULT_MAX_BODY))
    names = tuple(components)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        async with AsyncExitStack() as stack:
            daemon = await _open(app, settings, stack, names)
            app.state.daemon = daemon
            try:
                yield
            finally:
                app.state.daemon = None

    app = FastAPI(title="sparkd", version="0.1.0", lifespan=lifespan)
    app.add_middleware(GuardMiddleware, token=token, max_body=max_body)
    app.add_exception_handler(StarletteHTTPException, _http_error)
    app.add_exception_handler(RequestValidationError, _validation_error)
    app.add_exception_handler(Exception, _internal_error)
    for r in (
        health.router,
        processes.router,
        episodes.router,
        stream.router,
        clock_routes.router,
        metrics_routes.router,
    ):
        app.include_router(r)
    return app


async def _open(
    app: FastAPI, settings: Any, stack: AsyncExitStack, names: tuple[str, ...]
) -> Daemon:
    loop = asyncio.get_running_loop()
    zcfg = settings.zenoh
    keys = settings.robot.keys()
    counters = BusCounters()
    metrics = DaemonMetrics(counters)
    app.state.metrics = metrics
    models_loaded: set[str] = set()

    session = await asyncio.to_thread(open_session, zcfg)
    stack.callback(session.close)
    control = ControlPublisher(session, control_key(keys.prefix, keys.robot), counters)
    stack.callback(control.close)

    tg = await stack.enter_async_context(asyncio.TaskGroup())
    background: list[asyncio.Task[None]] = []

    supervisor = Supervisor(
        WallClock(),
        on_restart=lambda name: metrics.restarts.labels(name).inc(),
        on_exit=lambda name, rc: models_loaded.discard(name),
    )
    await stack.enter_async_context(supervisor)
    metrics.set_process_source(
        lambda: [(p.name, p.pid is not None, p.restarts) for p in supervisor.snapshot()]
    )

    config_json = json.dumps(child_config(settings))
    clock_cfg = getattr(settings, "clock", None)
    mode: ClockMode = "sim" if str(_opt(clock_cfg, "mode", "wall")) == "sim" else "wall"
    dt = float(_opt(clock_cfg, "dt", 0.05))

    def argv(name: str, extra: list[str]) -> list[str]:
        return [
            "-m",
            f"sparkd.runtime.{name}",
            "--clock",
            clock.mode,
            "--dt",
            repr(clock.dt),
            *extra,
        ]

    def spec(name: str, extra: list[str] | None = None, restart: bool = True) -> ProcessSpec:
        env = {"SPARKD_CONFIG_JSON": config_json}
        return ProcessSpec(name=name, argv=argv(name, extra or []), env=env, restart=restart)

    async def on_mode_change(new_mode: ClockMode, new_dt: float) -> None:
        for name in names:
            if supervisor.get(name) is not None:
                await supervisor.stop(name)
                models_loaded.discard(name)
                supervisor.start(spec(name))

    clock = ClockController(
        session,
        keys,
        counters,
        set(names),
        mode=mode,
        dt=dt,
        on_mode_change=on_mode_change,
    )
    stack.callback(clock.close)

    episodes = EpisodeManager(
        loop=loop,
        tg=tg,
        supervisor=supervisor,
        clock=clock,
        control=control,
        component_spec=spec,
        stream_queue=int(_opt(settings.api, "stream_queue", 512)),
        on_drop=metrics.ws_dropped.inc,
        on_end=lambda status: metrics.episodes.labels(status).inc(),
    )

    def on_metrics(msg: Metrics) -> None:
        eid = msg.episode_id
        if eid.startswith("@"):
            _heartbeat(
                loop, supervisor, metrics, models_loaded, keys.prefix, eid[1:], dict(msg.values)
            )
        else:
            episodes.on_metrics(msg)

    def on_plan(msg: PlanTraj) -> None:
        metrics.plan_compute.observe(float(msg.compute_s))
        if msg.slot_k >= 0:
            metrics.slot_age.observe(max(0.0, float(msg.slot_age)))
        episodes.on_plan(msg)

    def on_alive(ev: LivelinessEvent) -> None:
        loop.call_soon_threadsafe(supervisor.set_alive, ev.component, ev.alive)

    subs: list[Any] = [
        Subscriber(session, keys.metrics, callback=on_metrics, counters=counters, msg_type=Metrics),
        Subscriber(
            session,
            keys.vlm_token,
            callback=episodes.on_token,
            counters=counters,
            msg_type=VlmToken,
        ),
        Subscriber(session, keys.plan_traj, callback=on_plan, counters=counters, msg_type=PlanTraj),
        # Monitoring only: counts what robots publish (and what garbage arrives) on obs.
        Subscriber(session, keys.obs, latest=True, counters=counters),
        LivelinessWatcher(session, keys, on_event=on_alive),
    ]
    # Closed after the supervisor and task group (LIFO), before the session.
    for s in subs:
        stack.callback(s.close)

    async def republish_control() -> None:
        while True:
            await asyncio.sleep(CONTROL_REPUBLISH_S)
            control.put()

    background.append(tg.create_task(republish_control(), name="control-republish"))

    async def cancel_background() -> None:
        for ep in list(episodes.episodes.values()):
            if ep.status not in ("finished", "stopped", "failed"):
                episodes.stop(ep.id)
        for task in background:
            task.cancel()
        # Episode tasks see stop_requested and finish (stopping the simulator) on their own.
        pending = [t for t in asyncio.all_tasks() if t.get_name().startswith("episode-")]
        if pending:
            _, late = await asyncio.wait(pending, timeout=4.0)
            for t in late:
                t.cancel()

    # Registered after the supervisor: runs before it stops the children.
    stack.push_async_callback(cancel_background)

    for name in names:
        supervisor.start(spec(name))
    log.info(
        "control plane up: robot %s, zenoh %s, clock %s", keys.robot, list(zcfg.listen), clock.mode
    )
    return Daemon(
        settings=settings,
        session=session,
        keys=keys,
        supervisor=supervisor,
        clock=clock,
        episodes=episodes,
        metrics=metrics,
        models_loaded=models_loaded,
        stream_send_timeout_s=float(_opt(settings.api, "stream_send_timeout_s", 2.0)),
    )


def _heartbeat(
    loop: asyncio.AbstractEventLoop,
    supervisor: Supervisor,
    metrics: DaemonMetrics,
    models_loaded: set[str],
    prefix: str,
    component: str,
    values: dict[str, float],
) -> None:
    snap: dict[str, dict[str, int]] = {}
    other: dict[str, float] = {}
    for name, value in values.items():
        kind, sep, key = name.partition("|")
        if sep and kind in ("sent", "received", "bad", "missed"):
            snap.setdefault(f"{prefix}/{key}", {})[kind] = int(value)
        elif name != "pid":
            other[name] = float(value)
    metrics.update_component(component, snap, other)

    def apply() -> None:
        supervisor.heartbeat(component)
        if values.get("models_loaded", 0.0) > 0.0:
            models_loaded.add(component)

    with contextlib.suppress(RuntimeError):  # loop closed during shutdown
        loop.call_soon_threadsafe(apply)
