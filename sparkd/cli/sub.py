"""`sparkd sub KEYEXPR`: decode and print live zenoh traffic, one line per message.

Each sample is decoded with `sparkd.wire.decode`; arrays are shown as dtype and shape. A
payload that does not decode is counted and shown as `BAD <key> <error>`, never a crash. Every
second, and at exit, a per-key summary gives counts, rates and bad payloads. Samples arriving
faster than they can be printed are counted as dropped, not lost silently.
"""

from __future__ import annotations

import argparse
import json
import queue
import sys
import threading
import time
from collections import Counter
from dataclasses import fields
from typing import Any

QUEUE_SIZE = 10_000
DEFAULT_CONNECT = "tcp/127.0.0.1:7447"  # the daemon's default zenoh listen endpoint


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("sub", help="decode and print live zenoh traffic")
    p.add_argument("keyexpr", nargs="?", default="sparkd/**", help="zenoh key expression")
    p.add_argument(
        "--connect",
        action="append",
        default=[],
        metavar="ENDPOINT",
        help=f"endpoint to connect to (repeatable; default {DEFAULT_CONNECT} unless --listen)",
    )
    p.add_argument("--listen", action="append", default=[], metavar="ENDPOINT")
    p.add_argument("--mode", choices=("peer", "client"), default="peer")
    p.add_argument("--scout", action="store_true", help="enable multicast scouting")
    p.add_argument("--json", action="store_true", help="one JSON object per line")
    p.add_argument("--count", type=int, help="exit after N decoded messages")
    p.add_argument("--duration", type=float, help="exit after S seconds")
    p.set_defaults(func=run)


class ArrayInfo(str):
    """An array shown as dtype[shape], e.g. `float16[8,4096]`."""

    __slots__ = ()


def _value_summary(value: Any) -> Any:
    import numpy as np

    if isinstance(value, np.ndarray):
        return ArrayInfo(f"{value.dtype}[{','.join(str(n) for n in value.shape)}]")
    if isinstance(value, float):
        return float(f"{value:.6g}")
    if isinstance(value, str):
        return value if len(value) <= 40 else value[:37] + "..."
    if isinstance(value, dict):
        return {k: _value_summary(v) for k, v in list(value.items())[:8]}
    if isinstance(value, tuple):
        return list(value) if len(value) <= 8 else [*value[:8], "..."]
    return value


def summarize(msg: Any) -> dict[str, Any]:
    """Fields of a decoded message other than v/seq/stamp, arrays as dtype[shape]."""
    skip = {"v", "seq", "stamp"}
    return {f.name: _value_summary(getattr(msg, f.name)) for f in fields(msg) if f.name not in skip}


def _text_line(key: str, msg: Any) -> str:
    parts = []
    for name, value in summarize(msg).items():
        if isinstance(value, ArrayInfo):
            shown = str(value)
        elif isinstance(value, str):
            shown = repr(value)
        else:  # compact: no spaces inside one field
            shown = (
                json.dumps(value, separators=(",", ":"))
                if isinstance(value, list | dict)
                else value
            )
        parts.append(f"{name}={shown}")
    return f"{key} {type(msg).__name__} seq={msg.seq} stamp={msg.stamp:.6g} " + " ".join(parts)


class _Stats:
    def __init__(self) -> None:
        self.ok: Counter[str] = Counter()
        self.bad: Counter[str] = Counter()
        self.window: Counter[str] = Counter()

    def report(self, elapsed: float, dropped: int, final: bool) -> dict[str, Any]:
        keys = sorted(set(self.ok) | set(self.bad))
        per_key = {
            k: {
                "count": self.ok[k],
                "bad": self.bad[k],
                "hz": round(self.window[k] / elapsed, 2) if elapsed > 0 else 0.0,
            }
            for k in keys
        }
        self.window.clear()
        return {"summary": per_key, "dropped": dropped, "final": final}


def _print_summary(report: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(report), flush=True)
        return
    label = "final" if report["final"] else "rates"
    items = [
        f"{k}: {s['count']} msgs {s['hz']} Hz bad {s['bad']}" for k, s in report["summary"].items()
    ]
    print(f"== {label}: " + ("; ".join(items) or "no messages") + f"; dropped {report['dropped']}")
    sys.stdout.flush()


def _zenoh_config(args: argparse.Namespace) -> Any:
    import zenoh

    connect = args.connect or ([] if args.listen else [DEFAULT_CONNECT])
    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps(args.mode))
    conf.insert_json5("connect/endpoints", json.dumps(connect))
    conf.insert_json5("listen/endpoints", json.dumps(args.listen))
    conf.insert_json5("scouting/multicast/enabled", json.dumps(bool(args.scout)))
    return conf


def run(args: argparse.Namespace) -> int:
    import zenoh

    from sparkd.wire import WireError, decode

    samples: queue.Queue[tuple[str, bytes]] = queue.Queue(maxsize=QUEUE_SIZE)
    dropped = 0
    lock = threading.Lock()

    def on_sample(sample: zenoh.Sample) -> None:  # runs on a zenoh thread
        nonlocal dropped
        try:
            samples.put_nowait((str(sample.key_expr), sample.payload.to_bytes()))
        except queue.Full:
            with lock:
                dropped += 1

    stats = _Stats()
    decoded = 0
    try:
        session = zenoh.open(_zenoh_config(args))
    except zenoh.ZError as exc:
        print(f"sparkd sub: cannot open zenoh session: {exc}", file=sys.stderr)
        return 1
    start = last = time.monotonic()
    deadline = start + args.duration if args.duration is not None else None
    try:
        subscriber = session.declare_subscriber(args.keyexpr, on_sample)
        print(f"sparkd sub: subscribed to {args.keyexpr}", file=sys.stderr, flush=True)
        while args.count is None or decoded < args.count:
            now = time.monotonic()
            if deadline is not None and now >= deadline:
                break
            if now - last >= 1.0:
                _print_summary(stats.report(now - last, dropped, final=False), args.json)
                last = now
            wait = 1.0 - (now - last)
            if deadline is not None:
                wait = min(wait, deadline - now)
            try:
                key, payload = samples.get(timeout=max(wait, 0.0))
            except queue.Empty:
                continue
            try:
                msg = decode(payload)
            except WireError as exc:
                stats.bad[key] += 1
                line = (
                    json.dumps({"key": key, "bad": str(exc)}) if args.json else f"BAD {key} {exc}"
                )
                print(line, flush=True)
                continue
            decoded += 1
            stats.ok[key] += 1
            stats.window[key] += 1
            if args.json:
                record = {"key": key, "type": type(msg).__name__, "seq": msg.seq}
                record |= {"stamp": msg.stamp, "fields": summarize(msg)}
                print(json.dumps(record), flush=True)
            else:
                print(_text_line(key, msg), flush=True)
        subscriber.undeclare()  # type: ignore[no-untyped-call]
    finally:
        session.close()  # type: ignore[no-untyped-call]
        _print_summary(stats.report(time.monotonic() - last, dropped, final=True), args.json)
    return 0
