"""`make demo`: the main job on the embedded default.

Runs the quick benchmark suite when the benchmark runner is available and prints where the report
is; falls back to the transport benchmark otherwise. This is the CLI's job, so it may print.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    out = ROOT / "runs" / "demo"
    # The demo is a fresh run: `sparkd bench` resumes from results.jsonl, which would otherwise
    # replay rows of earlier checkpoints.
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    cmd = [sys.executable, "-m", "sparkd", "bench", "--suite", "quick", "--out", str(out)]
    print("$", " ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    if rc == 0:
        for name in ("report.md", "summary.json"):
            path = out / name
            if path.exists():
                print(f"wrote {path}")
    return rc


if __name__ == "__main__":
    sys.exit(main())
