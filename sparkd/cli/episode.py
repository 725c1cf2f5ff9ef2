"""`sparkd episode start|status|stop`: drive episodes of a running daemon through the client."""

from __future__ import annotations

import argparse
import json
import os
import sys


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("episode", help="start, inspect or stop an episode on the daemon")
    p.add_argument("--url", default=os.environ.get("SPARKD_URL", "http://127.0.0.1:8600"))
    p.add_argument("--token", default=os.environ.get("SPARKD_TOKEN"), help="bearer token")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    sub = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    s = sub.add_parser("start", help="start an episode on the built-in simulator")
    s.add_argument("--task", choices=("vln", "pointnav"), default="vln")
    s.add_argument("--scene", default="office", help="scene kind")
    s.add_argument("--scene-seed", type=int, default=0)
    s.add_argument("--instruction")
    s.add_argument("--goal", type=float, nargs=2, metavar=("X", "Y"))
    s.add_argument(
        "--method", choices=("stream", "wta", "meanpool", "single", "s1"), default="stream"
    )
    s.add_argument("--mode", choices=("idealized", "realistic"), default="idealized")
    s.add_argument("--latency", help="zero | measured | profile:NAME (realistic mode)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--max-duration", type=float, default=30.0, help="seconds of episode time")
    s.add_argument("--follow", action="store_true", help="stream events until the end")
    st = sub.add_parser("status", help="one episode, or all")
    st.add_argument("id", nargs="?")
    sp = sub.add_parser("stop", help="stop an episode")
    sp.add_argument("id")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import asyncio

    from sparkd_client.client import SparkdClient, SparkdError

    with SparkdClient(args.url, token=args.token) as c:
        try:
            if args.action == "start":
                req: dict[str, object] = {
                    "task": args.task,
                    "scene": {"kind": args.scene, "seed": args.scene_seed},
                    "method": args.method,
                    "mode": args.mode,
                    "seed": args.seed,
                    "max_duration_s": args.max_duration,
                }
                if args.instruction:
                    req["instruction"] = args.instruction
                if args.goal:
                    req["goal"] = list(args.goal)
                if args.latency:
                    req["latency"] = args.latency
                out: object = c.start_episode(**req)
                _show(out, args.json)
                if args.follow:
                    asyncio.run(_follow(c, str(out["id"]), args.json))  # type: ignore[index]
                return 0
            if args.action == "status":
                out = c.episode(args.id) if args.id else c.episodes()
            else:
                out = c.stop_episode(args.id)
        except SparkdError as e:
            print(f"sparkd episode: {e}", file=sys.stderr)
            return 1
    _show(out, args.json)
    return 0


async def _follow(c: object, episode_id: str, as_json: bool) -> None:
    async for ev in c.events(episode_id):  # type: ignore[attr-defined]
        if as_json:
            print(json.dumps(ev), flush=True)
        elif ev["type"] == "token":
            print(ev["text"], end=" " if not ev["final"] else "\n", flush=True)
        elif ev["type"] == "end":
            print(f"\nend: {ev['status']} {json.dumps(ev['metrics'])}")


def _show(obj: object, as_json: bool) -> None:
    print(json.dumps(obj) if as_json else json.dumps(obj, indent=2))
