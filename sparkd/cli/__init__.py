"""The `sparkd` command line: one entry point, one module per sub-command.

Each module in `COMMANDS` exposes `register(subparsers)` that adds its parser and sets
`func(args) -> int` as the default. Heavy imports happen inside `func`, so `sparkd --help` and
`sparkd version` stay fast.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence

# Sub-command modules, in the order `sparkd --help` lists them. A module that is missing
# (a component not built yet) is skipped rather than breaking the whole CLI.
COMMANDS = (
    "version",
    "sub",
    "serve",
    "episode",
    "bench",
    "episodes",
    "train",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sparkd", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"sparkd.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"sparkd.cli.{name}":
                continue
            raise
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO,
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
    )
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
