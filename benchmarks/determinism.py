"""Is a lockstep benchmark run the same under CPU load? Runs one learned episode several times,
each in a fresh process (its own reasoner and planner processes), optionally beside busy-loop
processes, and compares the trace hashes. Prints a table and writes JSON.

    python benchmarks/determinism.py --runs 3 --burners 2 --json runs/perf/determinism.json

A `profile:` latency run must give one hash: the latency model, not the machine, decides when
outputs arrive. (It is a measurement, not a test: whether load exposes a race depends on the
machine; the tests check the mechanism, tests/runtime/test_slot_barrier.py.)
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import subprocess
import sys
import time
from pathlib import Path

RUN = """
import json, sys
from sparkd.bench.executors import map_jobs
from sparkd.bench.learned import close_shared_workers
from sparkd.bench.runner import BenchSettings, _job
task, method, mode, seed = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
s = BenchSettings(task=task, methods=(method,), modes=(mode,), episodes=1)
rows = [r for rs in map_jobs(_job, [(s, seed, ((method, mode),))], workers=1) for r in rs]
close_shared_workers()
r = rows[0]
print(json.dumps({k: r[k] for k in ("trace_hash", "SR", "NE", "steps", "wall_s")}))
"""


def _burn(stop_at: float) -> None:
    x = 0
    while time.monotonic() < stop_at:
        x += 1


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--burners", type=int, default=2, help="busy-loop processes beside each run")
    p.add_argument("--task", default="vln")
    p.add_argument("--method", default="stream")
    p.add_argument("--mode", default="realistic")
    p.add_argument("--seed", type=int, default=200_000)
    p.add_argument("--json", type=Path, default=None)
    args = p.parse_args()
    rows = []
    for i in range(args.runs):
        burners = [
            mp.get_context("spawn").Process(target=_burn, args=(time.monotonic() + 3600,))
            for _ in range(args.burners)
        ]
        for b in burners:
            b.start()
        try:
            out = subprocess.run(
                [sys.executable, "-c", RUN, args.task, args.method, args.mode, str(args.seed)],
                check=True,
                capture_output=True,
                text=True,
            )
        finally:
            for b in burners:
                b.terminate()
                b.join()
        row = json.loads(out.stdout.strip().splitlines()[-1])
        rows.append(row)
        print(
            f"run {i + 1}/{args.runs}: hash {row['trace_hash'][:16]}  SR {row['SR']:.0f}  "
            f"NE {row['NE']:.3f}  steps {row['steps']}  wall {row['wall_s']:.1f} s",
            flush=True,
        )
    distinct = sorted({r["trace_hash"] for r in rows})
    print(
        f"{args.task}/{args.method}/{args.mode} seed {args.seed}, {args.burners} burner(s): "
        f"{len(distinct)} distinct trace hash(es) in {len(rows)} runs"
    )
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        report = {"args": {k: str(v) for k, v in vars(args).items()}, "runs": rows}
        report["distinct"] = len(distinct)
        args.json.write_text(json.dumps(report, indent=1) + "\n")
    return 0 if len(distinct) == 1 else 1


if __name__ == "__main__":
    raise SystemExit(main())
