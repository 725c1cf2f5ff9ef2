"""Transport benchmark: per-token hidden states from a writer process to a reader process.

Payload: float16 L×D hidden states (8×256 and 8×4096), as a ``VlmHidden`` wire message (msgpack)
for the message transports, raw into the slot buffer for shared memory. Transports:

* ``shm``       — sparkd's seqlock slot buffer (reader polls the sequence word)
* ``zenoh``     — sparkd Publisher/Subscriber: express, DROP, REAL_TIME, loopback TCP, explicit
                  endpoints, decoded by ``sparkd.wire.decode`` in the subscriber callback
* ``zenoh_unix`` — the same over a Unix domain socket (``unixsock-stream/PATH``), zenoh's
                  same-host link
* ``websocket`` — openpi-style: ``websockets`` asyncio server, msgpack binary frames
* ``grpc``      — LeRobot-style client streaming over grpcio (generic handler, raw bytes, no
                  protoc), the same msgpack payload (never pickle)

Latency is one-way: the writer stamps ``time.perf_counter_ns()`` into the message; the reader
subtracts it on arrival, after decoding (both processes share CLOCK_MONOTONIC on one host). Each
case: warm-up, a latency phase paced at ``--rate`` Hz, then a flood phase (writer as fast as it
can for ``--flood-s``) whose receive rate is ``rate_hz`` (for ``shm``: writes/s; a latest-value
buffer shows every write immediately, readers sample the newest).

JSON schema (``--json PATH``)::

    {"machine": {...}, "config": {...},
     "shm":   {"8x256": {"p50_ms", "p99_ms", "mean_ms", "n", "rate_hz", "dropped"}, "8x4096": {...},
               "p50_ms", "p99_ms", "rate_hz"},       # top level = the 8x4096 case
     "zenoh": {...}, "zenoh_unix": {...}, "websocket": {...}, "grpc": {...}}

Run: ``python benchmarks/transport.py --json out.json`` (≈ 40-60 s on a 2-core machine).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import multiprocessing as mp
import os
import platform
import socket
import subprocess
import sys
import threading
import time
import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

SIZES = {"8x256": (8, 256), "8x4096": (8, 4096)}
TRANSPORTS = ("shm", "zenoh", "zenoh_unix", "websocket", "grpc")
WARMUP, LATENCY, FLOOD, END = 0, 1, 2, 3  # phase, carried in the message's cycle field
GRPC_METHOD = "/sparkd.bench.Transport/Stream"
DIRECT = os.environ.get("SPARKD_BENCH_ZENOH_DIRECT", "0") == "1"  # 1: decode on zenoh's thread


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


# ------------------------------------------------------------------------------------ messages


def _encode(shape: tuple[int, int], phase: int, i: int, hidden: np.ndarray) -> bytes:
    from sparkd.wire import VlmHidden, encode

    t = time.perf_counter_ns()
    msg = VlmHidden(
        seq=i + 1, stamp=t * 1e-9, available=t * 1e-9, cycle=phase, k=i,
        layers=tuple(range(shape[0])), hidden=hidden,
    )  # fmt: skip
    return encode(msg)


class _Recorder:
    """Reader-side bookkeeping shared by all message transports (thread-safe enough: one writer)."""

    def __init__(self) -> None:
        self.lat_ns: list[int] = []
        self.flood_n = 0
        self.flood_t0 = 0
        self.flood_t1 = 0
        self.flood_first_k = -1
        self.flood_last_k = -1
        self.done = threading.Event()

    def on_bytes(self, data: bytes) -> None:
        from sparkd.wire import decode

        msg = decode(data)
        self.on_msg(msg.cycle, msg.k, round(msg.stamp * 1e9))

    def on_msg(self, phase: int, k: int, t_send_ns: int) -> None:
        now = time.perf_counter_ns()
        if phase == LATENCY:
            self.lat_ns.append(now - t_send_ns)
        elif phase == FLOOD:
            if self.flood_n == 0:
                self.flood_t0, self.flood_first_k = now, k
            self.flood_n += 1
            self.flood_t1, self.flood_last_k = now, k
        elif phase == END:
            self.done.set()

    def result(self) -> dict[str, Any]:
        lat = np.array(self.lat_ns, dtype=np.float64) / 1e6
        span = (self.flood_t1 - self.flood_t0) / 1e9
        sent = self.flood_last_k - self.flood_first_k + 1
        return {
            "p50_ms": float(np.percentile(lat, 50)) if lat.size else None,
            "p99_ms": float(np.percentile(lat, 99)) if lat.size else None,
            "mean_ms": float(lat.mean()) if lat.size else None,
            "n": int(lat.size),
            "rate_hz": (self.flood_n - 1) / span if span > 0 else None,
            "dropped": max(0, sent - self.flood_n),
        }


# ------------------------------------------------------------------------------------ readers


def reader_main(transport: str, shape: tuple[int, int], addr: str, ready: Any, out: Any) -> None:
    """Child process: receive until the END marker, put the result dict on ``out``."""
    rec = _Recorder()
    if transport == "shm":
        _read_shm(addr, rec, ready)
    elif transport.startswith("zenoh"):
        _read_zenoh(addr, rec, ready)
    elif transport == "websocket":
        asyncio.run(_read_ws(addr, rec, ready))
    elif transport == "grpc":
        _read_grpc(addr, rec, ready)
    out.put(rec.result())


def _read_shm(name: str, rec: _Recorder, ready: Any) -> None:
    from sparkd.bus.slot_buffer import SlotBuffer

    buf = SlotBuffer.attach(name)
    ready.set()
    last = buf.version()  # poll the sequence word; read() only when it moved
    while not rec.done.is_set():
        s = buf.version()
        if s == last or s & 1:
            continue
        r = buf.read(0.0)
        if r is None:
            continue
        last = s
        rec.on_msg(r.cycle, r.k, int(r.stamp))  # stamp carries perf_counter_ns exactly (< 2**53)
    buf.close()


def _read_zenoh(endpoint: str, rec: _Recorder, ready: Any) -> None:
    from sparkd.bus import BusSettings, Subscriber, open_session
    from sparkd.wire import KeySpace

    session = open_session(BusSettings(listen=[endpoint]))
    sub = Subscriber(
        session, KeySpace().vlm_hidden,
        callback=lambda m: rec.on_msg(m.cycle, m.k, round(m.stamp * 1e9)), direct=DIRECT,
    )  # fmt: skip
    ready.set()
    rec.done.wait(120)
    sub.close()
    session.close()


async def _read_ws(port: str, rec: _Recorder, ready: Any) -> None:
    import websockets

    async def handler(ws: Any) -> None:
        async for data in ws:
            rec.on_bytes(data)
            if rec.done.is_set():
                return

    async with websockets.serve(handler, "127.0.0.1", int(port), max_size=None, compression=None):
        ready.set()
        while not rec.done.is_set():
            await asyncio.sleep(0.01)


def _read_grpc(port: str, rec: _Recorder, ready: Any) -> None:
    from concurrent import futures

    import grpc

    def stream(request_iterator: Iterator[bytes], context: Any) -> bytes:
        for data in request_iterator:
            rec.on_bytes(data)
        return b""

    handler = grpc.method_handlers_generic_handler(
        "sparkd.bench.Transport", {"Stream": grpc.stream_unary_rpc_method_handler(stream)}
    )
    opts = [("grpc.max_receive_message_length", 64 << 20)]
    server = grpc.server(futures.ThreadPoolExecutor(max_workers=2), options=opts)
    server.add_generic_rpc_handlers((handler,))
    server.add_insecure_port(f"127.0.0.1:{port}")
    server.start()
    ready.set()
    rec.done.wait(120)
    server.stop(0.5)


# ------------------------------------------------------------------------------------ writers


def _schedule(args: argparse.Namespace) -> Iterator[tuple[int, int]]:
    """(phase, i) for warm-up, the paced latency phase, the flood, and END markers."""
    period = 1.0 / args.rate
    for i in range(args.warmup):
        yield WARMUP, i
        time.sleep(period)
    t0 = time.perf_counter()
    for i in range(args.n):
        # sleep, not spin: on 2 cores a spinning writer would steal the reader's CPU
        time.sleep(max(0.0, t0 + i * period - time.perf_counter()))
        yield LATENCY, i
    time.sleep(0.05)
    t_end = time.perf_counter() + args.flood_s
    i = 0
    while time.perf_counter() < t_end:
        yield FLOOD, i
        i += 1
    time.sleep(0.2)
    for j in range(20):  # END may be dropped by DROP transports: send it a few times
        yield END, j
        time.sleep(0.01)


def _writer(
    transport: str, shape: tuple[int, int], addr: str, args: argparse.Namespace
) -> dict[str, Any]:
    hidden = np.random.default_rng(0).standard_normal(shape).astype(np.float16)
    info: dict[str, Any] = {}
    if transport == "shm":
        from sparkd.bus.slot_buffer import SlotBuffer

        buf = SlotBuffer.attach(addr)
        n_flood, t0 = 0, 0.0
        for phase, i in _schedule(args):
            if phase == FLOOD and n_flood == 0:
                t0 = time.perf_counter()
            buf.write(hidden, phase, i, float(time.perf_counter_ns()))
            if phase == FLOOD:
                n_flood += 1
                t1 = time.perf_counter()
        info["write_rate_hz"] = n_flood / (t1 - t0)
        buf.close()
        return info
    if transport.startswith("zenoh"):
        import zenoh

        from sparkd.bus import BusSettings, open_session

        session = open_session(BusSettings(connect=[addr]))
        from sparkd.wire import KeySpace

        pub = session.declare_publisher(
            KeySpace().vlm_hidden, congestion_control=zenoh.CongestionControl.DROP,
            express=True, priority=zenoh.Priority.REAL_TIME,
        )  # fmt: skip
        time.sleep(0.5)  # route establishment
        for phase, i in _schedule(args):
            pub.put(_encode(shape, phase, i, hidden))
        session.close()
    elif transport == "websocket":
        from websockets.exceptions import ConnectionClosed
        from websockets.sync.client import connect

        with connect(f"ws://127.0.0.1:{addr}", max_size=None, compression=None) as ws:
            try:
                for phase, i in _schedule(args):
                    ws.send(_encode(shape, phase, i, hidden))
            except ConnectionClosed:  # the reader hangs up after the first END marker
                pass
    elif transport == "grpc":
        import grpc

        opts = [("grpc.max_send_message_length", 64 << 20)]
        with grpc.insecure_channel(f"127.0.0.1:{addr}", options=opts) as channel:
            grpc.channel_ready_future(channel).result(timeout=10)
            call = channel.stream_unary(GRPC_METHOD)
            call(_encode(shape, phase, i, hidden) for phase, i in _schedule(args))
    return info


# ------------------------------------------------------------------------------------ driver


def run_case(transport: str, size: str, args: argparse.Namespace) -> dict[str, Any]:
    shape = SIZES[size]
    ctx = mp.get_context("spawn")
    ready, out = ctx.Event(), ctx.Queue()
    shm = None
    if transport == "shm":
        from sparkd.bus.slot_buffer import SlotBuffer

        shm = SlotBuffer.create(f"sparkd-bench-{uuid.uuid4().hex[:8]}", shape, np.float16)
        addr = shm.name
    elif transport == "zenoh":
        addr = f"tcp/127.0.0.1:{_free_port()}"
    elif transport == "zenoh_unix":
        addr = f"unixsock-stream//tmp/sparkd-bench-{uuid.uuid4().hex[:8]}.sock"
    else:
        addr = str(_free_port())
    reader = ctx.Process(target=reader_main, args=(transport, shape, addr, ready, out))
    reader.start()
    try:
        if not ready.wait(60):
            raise RuntimeError(f"{transport} reader did not start")
        info = _writer(transport, shape, addr, args)
        res: dict[str, Any] = out.get(timeout=60)
        reader.join(10)
    finally:
        if reader.is_alive():
            reader.kill()
        if shm is not None:
            shm.close()
    if transport == "shm":
        res["reader_rate_hz"] = res["rate_hz"]
        res["rate_hz"] = info["write_rate_hz"]
        res["dropped"] = 0  # latest-value: intermediate versions are overwritten by design
    return res


def machine() -> dict[str, Any]:
    model = platform.processor()
    try:
        for line in subprocess.run(
            ["lscpu"], capture_output=True, text=True, check=False
        ).stdout.splitlines():
            if line.startswith("Model name"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    return {"cpu": model, "cores": os.cpu_count(), "python": platform.python_version()}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--json", type=Path, help="write results here")
    p.add_argument("--n", type=int, default=1000, help="latency-phase messages per case")
    p.add_argument("--rate", type=float, default=500.0, help="latency-phase send rate (Hz)")
    p.add_argument("--warmup", type=int, default=50)
    p.add_argument("--flood-s", type=float, default=1.0, help="max-rate phase duration (s)")
    p.add_argument("--transports", default=",".join(TRANSPORTS))
    args = p.parse_args(argv)
    results: dict[str, Any] = {
        "machine": machine(),
        "config": {k: str(v) for k, v in vars(args).items()},
    }
    rows = []
    for transport in args.transports.split(","):
        results[transport] = {}
        for size in SIZES:
            r = run_case(transport, size, args)
            results[transport][size] = r
            rows.append((transport, size, r))
        top = results[transport]["8x4096"]
        results[transport].update({k: top[k] for k in ("p50_ms", "p99_ms", "rate_hz")})
    print(f"machine: {results['machine']['cpu']} ({results['machine']['cores']} cores)")
    print(
        f"{'transport':<10} {'payload':<7} {'p50 ms':>8} {'p99 ms':>8} {'mean ms':>8} {'rate Hz':>10} {'dropped':>8}"
    )
    for transport, size, r in rows:
        print(
            f"{transport:<10} {size:<7} {r['p50_ms']:>8.3f} {r['p99_ms']:>8.3f} {r['mean_ms']:>8.3f} "
            f"{r['rate_hz']:>10.0f} {r['dropped']:>8d}"
        )
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
