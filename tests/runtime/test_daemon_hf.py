"""The daemon with a `transformers` VLM as its reasoner: `sparkd train bridge --hf` trains that
model's own bridge on real (tiny) training data, and `sparkd serve` with `reasoner.backend: hf`
runs a VLN episode whose planner follows the slots of that bridge. Real processes throughout."""

from __future__ import annotations

import asyncio
import json
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

pytest.importorskip("transformers")

from test_daemon import ROOT, Daemon, Recorder
from tiny_hf import save_llava

from sparkd.config import ReasonerSettings
from sparkd.runtime.reasoner import load_bridge
from sparkd.train.data import generate


def test_hf_backend_needs_a_model_and_its_bridge() -> None:
    with pytest.raises(ValueError, match="model_path"):
        ReasonerSettings(backend="hf")
    with pytest.raises(ValueError, match="bridge_checkpoint"):
        ReasonerSettings(backend="hf", model_path=Path("m"))
    with pytest.raises(ValueError, match="device is for backend hf"):
        ReasonerSettings(device="cuda")
    ReasonerSettings(backend="hf", model_path=Path("m"), bridge_checkpoint=Path("b"))


def test_a_bridge_must_match_the_vlms_stream() -> None:
    with pytest.raises(ValueError, match="has no meanpool bridge"):
        load_bridge(None, "meanpool", "hf", 1, 32)
    with pytest.raises(ValueError, match=r"takes 3 layers × 128 wide hidden states.*1 × 32"):
        load_bridge(None, "xattn", "embedded", 1, 32)
    assert load_bridge(None, "xattn", "embedded", 3, 128).cfg.hidden_dim == 128


def test_a_wrong_model_path_is_shown_in_the_processes_view(tmp_path: Path) -> None:
    """The reasoner cannot start; the daemon keeps restarting it (with backoff), is not ready,
    and `/v1/processes` says why."""
    d = Daemon(
        "--set", "reasoner.backend=hf", "--set", f"reasoner.model_path={tmp_path / 'nope'}",
        "--set", f"reasoner.bridge_checkpoint={tmp_path / 'nope'}",
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        view: dict[str, Any] = {}
        while time.monotonic() < deadline:
            try:
                procs = {p["name"]: p for p in d.http.get("/v1/processes").json()}
                view = procs.get("reasoner", {})
                if view.get("last_error") and view.get("restarts", 0) >= 1:
                    break  # it failed, and was started again
            except httpx.TransportError:
                pass
            time.sleep(0.3)
        assert "no transformers model at" in str(view.get("last_error")), view
        assert view["restarts"] >= 1
        assert d.http.get("/readyz").status_code == 503
    finally:
        children = d.descendants()
        d.stop()
        for c in children:
            if c.is_running():
                c.kill()


@pytest.fixture(scope="module")
def hf_setup(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Path, Path]]:
    """(tiny LLaVA folder, the bridges trained on it by the CLI)."""
    tmp = tmp_path_factory.mktemp("hf")
    model = save_llava(tmp)
    data = tmp / "data"
    generate("vln", "train", 2, data / "train_vln.npz", workers=1)
    out = tmp / "assets"
    run = subprocess.run(
        [sys.executable, "-m", "sparkd", "train", "bridge", "--hf", str(model), "--out", str(out),
         "--data-dir", str(data), "--steps", "3", "--hf-tokens", "6", "--json"],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr[-3000:]
    report = json.loads(run.stdout)
    assert report["bridge"]["xattn"]["data"]["hf_model"] == str(model)
    yield model, out


def test_cli_refuses_to_overwrite_the_shipped_bridges_with_an_hf_one(tmp_path: Path) -> None:
    run = subprocess.run(
        [sys.executable, "-m", "sparkd", "train", "bridge", "--hf", str(tmp_path)],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert run.returncode != 0 and "--out DIR" in run.stderr


def test_cli_refuses_label_answers_for_an_hf_model(tmp_path: Path) -> None:
    run = subprocess.run(
        [sys.executable, "-m", "sparkd", "train", "bridge", "--hf", str(tmp_path), "--out",
         str(tmp_path / "out"), "--answers", "label"],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert run.returncode != 0 and "--answers own" in run.stderr
    assert not (tmp_path / "out").exists()


def test_cli_says_which_training_data_is_missing(tmp_path: Path) -> None:
    run = subprocess.run(
        [sys.executable, "-m", "sparkd", "train", "bridge", "--hf", str(tmp_path), "--out",
         str(tmp_path / "out"), "--data-dir", str(tmp_path / "none")],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert run.returncode != 0 and "run `sparkd train data` first" in run.stderr
    assert not (tmp_path / "out").exists()


def test_cli_trains_bridges_on_the_hf_models_hidden_states(hf_setup: tuple[Path, Path]) -> None:
    from sparkd.models.bridge import LatentBridge

    _, out = hf_setup
    for kind, name in (("xattn", "bridge"), ("meanpool", "bridge_meanpool")):
        b = LatentBridge.load(str(out / name), kind=kind)
        assert (b.cfg.n_layers, b.cfg.hidden_dim) == (1, 32)  # the tiny model's stream
        assert b(np.zeros((2, 1, 32), np.float32)).shape == (8, 128)  # the planner's slots


def test_daemon_runs_a_vln_episode_on_the_hf_vlm(hf_setup: tuple[Path, Path]) -> None:
    model, out = hf_setup
    d = Daemon(
        "--set", "reasoner.backend=hf", "--set", f"reasoner.model_path={model}",
        "--set", f"reasoner.bridge_checkpoint={out / 'bridge'}",
        "--set", "reasoner.max_tokens=6",
    )  # fmt: skip
    children = []
    try:
        d.wait_ready()
        children = d.descendants()
        r = d.http.post("/v1/episodes", json={"task": "vln", "scene": {"kind": "office", "seed": 1},
                                              "method": "stream", "max_duration_s": 3.0})  # fmt: skip
        assert r.status_code == 201, r.text
        rec = Recorder(f"ws://127.0.0.1:{d.port}/v1/episodes/{r.json()['id']}/stream")
        asyncio.run(asyncio.wait_for(rec.run(), 300))
        (end,) = rec.of("end")
        assert end["status"] == "finished", end
        assert end["tokens"] >= 6 and end["plans"] >= 1
        # the planner planned on slots of the hf model's bridge (cycle ≥ 1), not the fallback
        guided = [e for e in rec.of("tick") if e["slot"]["cycle"] >= 1 and not e["fallback"]]
        assert guided, "no tick planned on the hf reasoner's slots"
    finally:
        d.stop()
        for c in children:
            if c.is_running():
                c.kill()
