"""`sparkd bench`: run methods over a benchmark split and write results.jsonl / summary.json.

Heavy imports (the simulator, numpy work) happen inside `run`, so `sparkd --help` stays fast.
A rerun into the same `--out` resumes: finished (episode, method, mode) rows are skipped.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

SUITES = {"quick": 20, "standard": 100, "full": 500}


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("bench", help="run the dynamic social-navigation benchmark")
    p.add_argument(
        "--suite",
        choices=sorted(SUITES),
        help="episode count preset (quick 20, standard 100, full 500)",
    )
    p.add_argument("--task", choices=("pointnav", "vln"), default="pointnav")
    p.add_argument("--methods", default="pathfollower,orca", help="comma-separated method names")
    p.add_argument("--modes", default="idealized", help="comma-separated: idealized,realistic")
    p.add_argument("--latency", default="measured", help="latency model of the realistic mode")
    p.add_argument(
        "--episodes", type=int, help="episodes per method (default: the suite's, else 100)"
    )
    p.add_argument("--split", choices=("train", "val", "test"), default="test")
    p.add_argument("--seed-offset", type=int, default=0, help="first episode seed inside the split")
    p.add_argument("--workers", type=int, default=1, help="worker processes")
    p.add_argument("--executor", choices=("local",), default="local")
    p.add_argument("--out", type=Path, default=Path("bench_out"), help="output directory")
    p.add_argument("--json", action="store_true", help="print summary.json to stdout")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from sparkd.bench.runner import BenchSettings, run_bench

    episodes = args.episodes if args.episodes is not None else SUITES.get(args.suite or "", 100)
    methods = tuple(m.strip() for m in args.methods.split(",") if m.strip())
    modes = tuple(m.strip() for m in args.modes.split(",") if m.strip())
    try:
        settings = BenchSettings(
            task=args.task,
            methods=methods,
            modes=modes,
            episodes=episodes,
            split=args.split,
            seed_offset=args.seed_offset,
            workers=max(args.workers, 1),
        )
        summary = run_bench(settings, args.out, progress=not args.no_progress)
    except ValueError as exc:
        print(f"sparkd bench: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(summary))
    else:
        _table(summary)
    return 0


def _table(summary: dict) -> None:  # type: ignore[type-arg]
    cols = ("SR", "SPL", "NE", "PSC", "Col", "AvgD")
    print(
        f"{'method':<14}{'mode':<11}{'eps':>5}" + "".join(f"{c:>8}" for c in cols) + "   SR 95% CI"
    )
    for c in summary["cells"]:
        vals = "".join(f"{'-' if c[k] is None else format(c[k], '.2f'):>8}" for k in cols)
        lo, hi = c["ci95"]["SR"]
        ci = "-" if lo is None else f"[{lo:.1f}, {hi:.1f}]"
        print(f"{c['method']:<14}{c['mode']:<11}{c['episodes']:>5}{vals}   {ci}")
