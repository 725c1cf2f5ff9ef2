"""`sparkd train` stops with a clear message, before any work, when a stage's inputs are missing."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def train(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "sparkd", "train", *args],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip


def test_a_stage_without_its_training_data_says_run_the_data_stage(tmp_path: Path) -> None:
    for stage in ("planner", "critic", "vlm", "bridge", "distill"):
        run = train(stage, "--out", str(tmp_path / "out"), "--data-dir", str(tmp_path / "none"))
        assert run.returncode != 0, stage
        assert "no training data at" in run.stderr and "sparkd train data" in run.stderr, stage
        assert "Traceback" not in run.stderr, stage
    assert not (tmp_path / "out").exists()


def test_a_stage_without_the_checkpoints_it_builds_on_names_them(tmp_path: Path) -> None:
    data = tmp_path / "data"
    data.mkdir()
    for name in ("train_pointnav.npz", "train_vln.npz"):
        np.savez(data / name, episode=np.zeros(1, np.int32))  # present; never read
    for stage in ("bridge", "distill"):
        run = train(stage, "--out", str(tmp_path / "out"), "--data-dir", str(data))
        assert run.returncode != 0, stage
        assert f"{tmp_path / 'out' / 'vlm'} has none" in run.stderr, stage
        assert "Traceback" not in run.stderr, stage
    assert not (tmp_path / "out").exists()
