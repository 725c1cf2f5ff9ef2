"""Room-recogniser training: block labels from the room boxes, a falling loss, exact resume, the
CLI stage."""

from __future__ import annotations

import hashlib
import json
import math
import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch

import sparkd.train.room_net as trn
from sparkd.models.checkpoint import ASSETS
from sparkd.models.room_net import ROOM_LABELS, RoomNet, RoomNetConfig, RoomRecogniser
from sparkd.sim.episodes import make_episodes
from sparkd.sim.scenes import make_scene
from sparkd.train.room_net import (
    block_labels,
    gen_room_data,
    load_room_data,
    room_loss,
    save_room_data,
    train_room_net,
)

ROOT = Path(__file__).resolve().parents[2]
TINY = RoomNetConfig(width=(8, 16, 16, 24))  # the loops' speed, not the shipped size


@pytest.fixture(autouse=True)
def one_thread() -> Iterator[None]:
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


@pytest.fixture(scope="module")
def tiny() -> dict[str, np.ndarray]:
    return gen_room_data("train", 2, 8)


def test_block_labels_are_the_room_of_the_surface_each_block_shows(
    tiny: dict[str, np.ndarray], tmp_path: Path
) -> None:
    lab = tiny["lab"]
    assert lab.shape == (16, 16, 16) and lab.dtype == np.int8
    assert 0.1 < (lab >= 0).mean() < 0.95  # floors labelled; walls, far views and people not
    spec = make_episodes("vln", "train", 1)[0]
    scene = make_scene(spec.scene_kind, spec.scene_seed)
    kinds = {ROOM_LABELS.index(r.label) for r in scene.rooms}
    first = lab[:8][lab[:8] >= 0]  # the first scene's 8 frames
    assert set(first.tolist()) <= kinds and len(set(first.tolist())) >= 1
    # a block's label is the majority of its pixels' rooms, with at least MIN_PX of them
    px = np.full((64, 64), -1, np.int64)
    px[:4, :4] = 2
    px[0, 0] = 5
    px[4:8, 0:4].flat[:5] = 1  # 5 labelled pixels: too few
    got = block_labels(px, 16)
    assert got[0, 0] == 2 and got[1, 0] == -1 and (got[2:] == -1).all()
    again = gen_room_data("train", 2, 8)
    assert all(np.array_equal(tiny[k], again[k]) for k in tiny)  # deterministic
    back = load_room_data(save_room_data(tmp_path / "r.npz", tiny))
    assert all(np.array_equal(tiny[k], back[k]) for k in tiny)
    with pytest.raises(ValueError, match="only from"):
        gen_room_data("test", 1, 1)


def test_a_few_steps_make_the_loss_fall(tiny: dict[str, np.ndarray]) -> None:
    every = np.arange(len(tiny["lab"]))
    torch.manual_seed(0)  # the initialisation `train_room_net(seed=0)` starts from
    with torch.no_grad():
        before = float(room_loss(RoomNet(TINY), tiny, every, flip=False))
    assert before == pytest.approx(math.log(len(ROOM_LABELS)), rel=0.2)  # about uniform
    rec, meta = train_room_net(tiny, 300, batch=16, lr=1e-2, cfg=TINY, held=tiny)
    assert meta["steps"] == 300 and meta["data"]["frames"] == len(tiny["lab"])
    assert meta["final_loss"] < 0.7 * meta["first_loss"]
    with torch.no_grad():
        after = float(room_loss(rec.net, tiny, every, flip=False))
    assert after < 0.7 * before
    # the 16 frames it learnt (a falling loss, not a held-out figure)
    assert meta["held_out"]["block_accuracy"] > meta["held_out"]["majority_accuracy"] + 0.2
    assert rec.cfg == TINY and not any(p.requires_grad for p in rec.net.parameters())
    with pytest.raises(ValueError, match="no labelled block"):
        train_room_net({**tiny, "lab": np.full_like(tiny["lab"], -1)}, 1, cfg=TINY)


def test_sigterm_saves_the_state_and_resume_goes_on_as_if_never_stopped(
    tiny: dict[str, np.ndarray], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    whole, _ = train_room_net(tiny, 8, batch=8, cfg=TINY)
    state = tmp_path / "room_net.state.safetensors"
    calls = {"n": 0}
    loss = trn.room_loss

    def term_in_step_4(*a: Any, **kw: Any) -> torch.Tensor:
        calls["n"] += 1
        if calls["n"] == 4:  # as `kill` would: the step finishes, then training stops
            os.kill(os.getpid(), signal.SIGTERM)
        return loss(*a, **kw)

    monkeypatch.setattr(trn, "room_loss", term_in_step_4)
    with pytest.raises(KeyboardInterrupt):
        train_room_net(tiny, 8, batch=8, cfg=TINY, state_path=state)
    monkeypatch.undo()
    assert calls["n"] == 4 and state.exists()
    resumed, _ = train_room_net(tiny, 8, batch=8, cfg=TINY, state_path=state, resume=True)
    a, b = whole.net.state_dict(), resumed.net.state_dict()
    assert all(torch.allclose(a[k], b[k], atol=1e-6) for k in a)


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.slow
def test_the_cli_stage_trains_a_loadable_recogniser(tmp_path: Path) -> None:
    shipped = ASSETS / "room_net" / "model.safetensors"
    before = _digest(shipped)
    out, data = tmp_path / "out", tmp_path / "data"
    args = ["--room-scenes", "2", "--room-poses", "8", "--room-held", "1", "--out", str(out)]
    args += ["--data-dir", str(data), "--json"]

    def train(*more: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "sparkd", "train", "room_net", *args, *more],
            cwd=ROOT, capture_output=True, text=True, timeout=120,
        )  # fmt: skip

    bad = train("--room-poses", "0")  # stopped before any work
    assert bad.returncode != 0 and "--room-poses (0) must be >= 1" in bad.stderr
    assert "Traceback" not in bad.stderr and not data.exists()
    run = train("--steps", "3")
    assert run.returncode == 0, run.stderr
    rec = RoomRecogniser.load(str(out / "room_net"))
    assert rec.cfg == RoomNetConfig()
    meta = json.loads((out / "room_net" / "train.json").read_text())
    assert meta["steps"] == 3 and meta["data"]["split"] == "train"
    assert meta["held_out"]["frames"] == 40 and "block_accuracy" in meta["held_out"]
    assert json.loads(run.stdout)["room_net"]["steps"] == 3
    assert sorted(p.name.split("_")[1] for p in data.glob("room_*.npz")) == ["train", "val"]
    again = train("--steps", "5", "--resume")  # cached frames, resumed training state
    assert again.returncode == 0, again.stderr
    assert "reusing" in again.stderr and "resumed at step 3" in again.stderr
    assert _digest(shipped) == before, "--out elsewhere leaves the shipped recogniser alone"
