"""`sparkd episodes {stats,export}`: inspect or export the benchmark's seeded episode splits."""

from __future__ import annotations

import argparse
import json


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("episodes", help="benchmark episode statistics and export")
    sub = p.add_subparsers(dest="episodes_command", metavar="ACTION", required=True)
    for name, help_ in (("stats", "print split statistics"), ("export", "write a split as JSONL")):
        q = sub.add_parser(name, help=help_)
        q.add_argument("--task", choices=("pointnav", "vln"), default="vln")
        q.add_argument("--split", choices=("train", "val", "test"), default="test")
        q.add_argument("-n", type=int, default=100, help="number of episodes")
        q.add_argument("--seed-offset", type=int, default=0)
        if name == "stats":
            q.add_argument("--json", action="store_true", help="machine-readable output")
            q.set_defaults(func=run_stats)
        else:
            q.add_argument("--out", required=True, help="output .jsonl file")
            q.set_defaults(func=run_export)


def _make(args: argparse.Namespace) -> list:  # type: ignore[type-arg]
    from sparkd.sim.episodes import make_episodes

    return make_episodes(args.task, args.split, args.n, seed_offset=args.seed_offset)


def _fmt_q(q: dict[str, float]) -> str:
    return "  ".join(f"{k} {v:.2f}" for k, v in q.items())


def run_stats(args: argparse.Namespace) -> int:
    from sparkd.sim.episode_stats import episode_stats

    st = episode_stats(_make(args))
    if args.json:
        print(json.dumps(st))
        return 0
    print(f"{args.task} / {args.split}: {st['episodes']} episodes, scenes {st['scene_kinds']}")
    print(f"start-goal geodesic (m): {_fmt_q(st['geodesic_m'])}")  # type: ignore[arg-type]
    print(f"patrol length (m):       {_fmt_q(st['patrol_length_m'])}")  # type: ignore[arg-type]
    print(f"pedestrians / episode:   {_fmt_q(st['pedestrians_per_episode'])}")  # type: ignore[arg-type]
    print(
        f"patterns: {st['patterns']}  (min encounters per episode: {st['encounters_per_episode_min']})"
    )
    if st["templates"]:
        print(f"templates used: {len(st['templates'])}  {st['templates']}")  # type: ignore[arg-type]
        for role, counts in st["vocabulary"].items():  # type: ignore[attr-defined]
            print(f"  {role:9s} " + ", ".join(f"{w} {c}" for w, c in counts.items()))
    return 0


def run_export(args: argparse.Namespace) -> int:
    from sparkd.sim.episodes import write_split_jsonl

    n = write_split_jsonl(args.out, _make(args))
    print(f"wrote {n} {args.task} episodes of split {args.split} to {args.out}")
    return 0
