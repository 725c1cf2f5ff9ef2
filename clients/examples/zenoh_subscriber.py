"""Watch a sparkd daemon from another machine: print its tokens, slots and trajectories.

Needs only the light client (`pip install ./clients/python`), no torch:

    python clients/examples/zenoh_subscriber.py --connect tcp/ROBOT_OR_ROUTER:7447 [--robot robot0]

`--summary-after S` stops after S seconds without traffic (after the first message) and prints one JSON line with the count
of decoded messages per key (used by the end-to-end test).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter

from sparkd_client.client import STREAM_KEYS, subscribe_stream


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--connect", action="append", required=True, help="zenoh endpoint (repeatable)")
    p.add_argument("--robot", default="robot0")
    p.add_argument("--prefix", default="sparkd")
    p.add_argument("--summary-after", type=float, default=None, metavar="S")
    args = p.parse_args()
    counts: Counter[str] = Counter()
    print(json.dumps({"ready": True}), flush=True)
    for item in subscribe_stream(
        args.connect,
        robot=args.robot,
        prefix=args.prefix,
        timeout=args.summary_after,
        first_timeout=None if args.summary_after is None else 120.0,
    ):
        m = item.message
        suffix = item.key.split(f"/{args.robot}/", 1)[-1]
        counts[suffix] += 1
        if args.summary_after is not None:
            continue
        if suffix == "vlm/token":
            print(f"token  cycle={m.cycle} k={m.k} {m.text!r}{' (final)' if m.final else ''}")
        elif suffix == "bridge/slots":
            print(f"slots  cycle={m.cycle} k={m.k} shape={m.slots.shape} final={m.final}")
        elif suffix == "plan/traj":
            end = m.traj[-1]
            print(f"traj   slot=({m.slot_cycle},{m.slot_k}) age={m.slot_age:.3f}s "
                  f"compute={m.compute_s * 1e3:.1f}ms end=({end[0]:.2f},{end[1]:.2f}) "
                  f"fallback={m.fallback}")  # fmt: skip
    if args.summary_after is not None:
        print(json.dumps({k: counts.get(k, 0) for k in STREAM_KEYS}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
