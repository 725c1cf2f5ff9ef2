"""`sparkd serve`: the daemon — FastAPI control plane plus its supervised reasoner and planner.

Configuration comes from `sparkd.config.resolve_config` (YAML file, then these flags, then
`SPARKD_*` variables). Binding anything but loopback needs a token (`SPARKD_TOKEN`); without one
the daemon refuses to start (exit status 2). SIGTERM / SIGINT stop uvicorn, whose lifespan then
stops every child process (within 5 s) before the process exits.
"""

from __future__ import annotations

import argparse
import logging
import sys

log = logging.getLogger(__name__)


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("serve", help="run the daemon (control plane + reasoner + planner)")
    p.add_argument("--config", metavar="FILE", help="YAML config (default configs/default.yaml)")
    p.add_argument("--host", help="HTTP bind address (default 127.0.0.1)")
    p.add_argument("--port", type=int, help="HTTP port (default 8600)")
    p.add_argument(
        "--zenoh-listen",
        metavar="ENDPOINT",
        action="append",
        help="zenoh listen endpoint, e.g. tcp/127.0.0.1:7447 (repeatable)",
    )
    p.add_argument("--robot", metavar="ID", help="robot id in the key space (default robot0)")
    p.add_argument("--clock", choices=("wall", "sim"), help="start with this clock mode")
    p.add_argument(
        "--components",
        default="reasoner,planner",
        help="supervised local processes ('planner' when the reasoner runs on another host)",
    )
    p.add_argument(
        "--set",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help="override any config key, e.g. planner.period_s=0.2",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import uvicorn

    from sparkd.api import create_app
    from sparkd.api.auth import AuthConfigError
    from sparkd.config import ConfigError, parse_overrides, resolve_config

    try:
        overrides: dict[str, object] = dict(parse_overrides(args.set))
        if args.host:
            overrides["api.host"] = args.host
        if args.port:
            overrides["api.port"] = args.port
        if args.zenoh_listen:
            overrides["zenoh.listen"] = list(args.zenoh_listen)
        if args.robot:
            overrides["robot.id"] = args.robot
        if args.clock:
            overrides["clock.mode"] = args.clock
        settings = resolve_config(args.config, overrides)
        names = tuple(n for n in args.components.split(",") if n)
        app = create_app(settings, components=names)
    except (ConfigError, AuthConfigError) as e:
        print(f"sparkd serve: {e}", file=sys.stderr)
        return 2
    config = uvicorn.Config(
        app,
        host=settings.api.host,
        port=settings.api.port,
        log_level="info",
        lifespan="on",
        timeout_graceful_shutdown=3,
        ws_ping_interval=20.0,
    )
    server = uvicorn.Server(config)
    server.run()
    # uvicorn swallows lifespan start-up failures into `started = False`.
    return 0 if server.started else 1
