"""`sparkd version`: print the software version (and, with --json, the library versions)."""

from __future__ import annotations

import argparse
import json
import platform
import sys
from importlib import metadata

import sparkd


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("version", help="print the sparkd version")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def _dist_version(name: str) -> str | None:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def run(args: argparse.Namespace) -> int:
    info = {
        "sparkd": sparkd.__version__,
        "python": platform.python_version(),
        "eclipse-zenoh": _dist_version("eclipse-zenoh"),
        "torch": _dist_version("torch"),
        "numpy": _dist_version("numpy"),
    }
    if args.json:
        print(json.dumps(info))
    else:
        print(f"sparkd {sparkd.__version__}")
        for k, v in info.items():
            if k != "sparkd":
                print(f"  {k}: {v or 'not installed'}", file=sys.stdout)
    return 0
