"""`planner.slot_recovery` through the benchmark's reasoner and planner processes."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow


def test_the_slot_recovery_reaches_the_planner_process(tmp_path: Path) -> None:
    """Val episode 1764 with the seek front-end, through the processes (the planner's noise is
    seeded by the row's id, so the path is not the in-process one): the shipped robot drives into
    furniture and ends the episode pressed against it (the world's clearance there is its
    radius). With `planner.slot_recovery` the planner process steps it off, so the same episode
    is driven differently, and its row names the option."""
    rows = {}
    for name, env in (("off", {}), ("on", {"SPARKD_PLANNER__SLOT_RECOVERY": "true"})):
        cmd = [sys.executable, "-m", "sparkd", "bench", "--out", str(tmp_path / name), "--json",
               "--no-progress", "--episodes", "1", "--split", "val", "--seed-offset", "1764",
               "--task", "vln", "--methods", "stream", "--modes", "idealized",
               "--front-end", "seek"]  # fmt: skip
        p = subprocess.run(
            cmd, capture_output=True, text=True, timeout=400, check=False, env={**os.environ, **env}
        )
        assert p.returncode == 0, p.stderr[-3000:]
        lines = (tmp_path / name / "results.jsonl").read_text().splitlines()
        (rows[name],) = [json.loads(line) for line in lines]
    assert rows["off"]["planner"] == "fast" and rows["on"]["planner"] == "fast,slot_recovery"
    assert rows["on"]["trace_hash"] != rows["off"]["trace_hash"]
