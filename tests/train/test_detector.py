"""Detector training: labels from pixels, a falling loss, exact resume, the shipped detector, CLI."""

from __future__ import annotations

import hashlib
import json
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

import sparkd.train.detector as td
from sparkd.models.checkpoint import ASSETS
from sparkd.models.detector import DetectorConfig, DetectorNet, TargetDetector
from sparkd.sim.episodes import make_episodes
from sparkd.sim.scenes import make_scene
from sparkd.train.detector import (
    block_labels,
    evaluate_detector,
    gen_detector_data,
    head_bins,
    load_detector_data,
    nearest_depth,
    save_detector_data,
    train_detector,
)

ROOT = Path(__file__).resolve().parents[2]
CFG = DetectorConfig()
TINY = DetectorConfig(width=(8, 16, 16, 24), query_dim=8)  # the loops' speed, not the shipped size


@pytest.fixture(autouse=True)
def one_thread() -> Iterator[None]:
    """One torch thread, as `sparkd train` runs: two oversubscribe a busy 2-core box (the loss
    test took 70 s instead of 4 s here while other jobs ran)."""
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


@pytest.fixture(scope="module")
def tiny() -> dict[str, np.ndarray]:
    return gen_detector_data("train", 2, 8)


def _label(data: dict[str, np.ndarray], i: int) -> str:
    return f"{CFG.colors[data['color'][i]]} {CFG.names[data['name'][i]]}"


def test_labels_follow_the_pixel_mask(tiny: dict[str, np.ndarray], tmp_path: Path) -> None:
    n = len(tiny["vis"])
    assert n % 8 == 0 and n >= 8 and tiny["rgb"].shape == (n, 64, 64, 3)
    pixels = np.unpackbits(tiny["mask"], axis=1)[:, : 64 * 64].reshape(n, 64, 64).astype(bool)
    assert (pixels.sum(axis=(1, 2)) == tiny["px"]).all()
    assert (tiny["vis"] == (tiny["px"] >= CFG.min_px)).all()
    assert tiny["vis"].any() and not tiny["vis"].all()
    assert (tiny["px"][tiny["vis"]] >= CFG.min_px).all()
    blocks = block_labels(tiny["mask"], CFG)  # (n, 16, 16)
    for i in range(n):  # a block is the target's iff >= min_block_px of its 16 pixels are
        for r, c in ((r, c) for r in range(16) for c in range(16)):
            own = pixels[i, 4 * r : 4 * r + 4, 4 * c : 4 * c + 4].sum() >= CFG.min_block_px
            assert blocks[i, r, c] == own
        cols = pixels[i].sum(0)  # (64,) target pixels per column
        assert (tiny["bins"][i] == (cols.reshape(16, 4).sum(1) >= 2)).all()
    assert (head_bins(tiny["bins"]) == tiny["bins"].reshape(n, 8, 2).any(-1)).all()
    # the masked pixels are surfaces of the queried objects: real depth, and scene labels
    assert (tiny["depth"][pixels] > 0).all()
    spec = make_episodes("vln", "train", 1)[0]
    labels = {o.label for o in make_scene(spec.scene_kind, spec.scene_seed).objects}
    assert all(_label(tiny, int(i)) in labels for i in np.flatnonzero(tiny["vis"][:8]))
    # deterministic, and the .npz round trip keeps every array
    again = gen_detector_data("train", 2, 8)
    assert all(np.array_equal(tiny[k], again[k]) for k in tiny)
    back = load_detector_data(save_detector_data(tmp_path / "d.npz", tiny))
    assert back.keys() == tiny.keys() and all(np.array_equal(tiny[k], back[k]) for k in tiny)
    with pytest.raises(ValueError, match="test"):
        gen_detector_data("test", 1, 1)


def test_hard_queries_are_near_misses() -> None:
    plain = gen_detector_data("train", 1, 40)
    hard = gen_detector_data("train", 1, 40, hard=0.5)
    spec = make_episodes("vln", "train", 1)[0]
    labels = {o.label for o in make_scene(spec.scene_kind, spec.scene_seed).objects}
    absent = [(_label(d, i) not in labels) for d in (plain, hard) for i in range(40)]
    # the near misses are mostly labels the scene lacks (an orange couch for the orange bench)
    assert sum(absent[40:]) > sum(absent[:40])


def test_a_few_steps_make_the_loss_fall(tiny: dict[str, np.ndarray]) -> None:
    every = np.arange(len(tiny["vis"]))
    torch.manual_seed(0)  # the initialisation `train_detector(seed=0)` starts from
    with torch.no_grad():
        before = float(td.detector_loss(DetectorNet(TINY), tiny, every, flip=False))
    det, meta = train_detector(tiny, 60, batch=16, lr=3e-3, cfg=TINY, held=tiny)
    assert meta["steps"] == 60 and meta["data"]["samples"] == len(tiny["vis"])
    # the mean of the last 15 batches' losses vs the first 15, and the whole set before / after
    assert meta["final_loss"] < 0.7 * meta["first_loss"]
    with torch.no_grad():
        after = float(td.detector_loss(det.net, tiny, every, flip=False))
    assert after < 0.7 * before
    assert det.cfg == TINY and not any(p.requires_grad for p in det.net.parameters())
    assert set(meta["held_out"]) >= {"visible_precision", "blocks_recall", "true_detections"}


def test_sigterm_saves_the_state_and_resume_goes_on_as_if_never_stopped(
    tiny: dict[str, np.ndarray], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    whole, _ = train_detector(tiny, 8, batch=8, cfg=TINY)
    state = tmp_path / "detector.state.safetensors"
    calls = {"n": 0}
    loss = td.detector_loss

    def term_in_step_4(*a: Any, **kw: Any) -> torch.Tensor:
        calls["n"] += 1
        if calls["n"] == 4:  # as `kill` would: the step finishes, then training stops
            os.kill(os.getpid(), signal.SIGTERM)
        return loss(*a, **kw)

    monkeypatch.setattr(td, "detector_loss", term_in_step_4)
    with pytest.raises(KeyboardInterrupt):
        train_detector(tiny, 8, batch=8, cfg=TINY, state_path=state)
    monkeypatch.undo()
    assert calls["n"] == 4 and state.exists()
    resumed, meta = train_detector(tiny, 8, batch=8, cfg=TINY, state_path=state, resume=True)
    assert meta["resumed_at"] == 4
    a, b = whole.net.state_dict(), resumed.net.state_dict()
    assert all(torch.allclose(a[k], b[k], atol=1e-6) for k in a)


def test_fine_tuning_trains_a_copy_of_the_given_detector(tiny: dict[str, np.ndarray]) -> None:
    shipped = TargetDetector.load()
    before = {k: v.clone() for k, v in shipped.net.state_dict().items()}
    tuned, meta = train_detector(tiny, 2, batch=8, init=shipped)
    assert meta["init"] == "given" and tuned.cfg == shipped.cfg
    after = shipped.net.state_dict()
    assert all(torch.equal(before[k], after[k]) for k in before)
    new = tuned.net.state_dict()
    assert not all(torch.equal(before[k], new[k]) for k in before)


def test_the_height_channel_reads_each_objects_top() -> None:
    """The fifth input is each pixel's height above the floor: an object's highest pixel is
    its top (within a pixel's height at its depth), and clipped depth reads 0."""
    from sparkd.models.detector import HEIGHT_MAX_M, height_channel

    spec = make_episodes("vln", "train", 1)[0]
    scene = make_scene(spec.scene_kind, spec.scene_seed)
    ren = scene.renderer()
    cells = scene.cell_to_world(np.argwhere(scene.traversable))
    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(12):
        pose = np.array([*cells[rng.integers(len(cells))], rng.uniform(-np.pi, np.pi)])
        _, depth, ids = ren.render_with_ids(pose, np.zeros((0, 2)), 0.3, 64, 64, 90.0)
        z = height_channel(depth[None], 1.0, 90.0)[0] * HEIGHT_MAX_M
        assert (z[depth >= 4.999] == 0).all() and z.min() >= 0
        for i in np.unique(ids[ids >= 0]):
            m = ids == i
            d = float(np.median(depth[m]))
            o = scene.objects[int(i)]
            # the top is in view: the object is nearer than where the frame's top row cuts it
            floor = o.name not in ("tv", "whiteboard")  # wall-mounted: `height` is its extent
            if floor and m.sum() >= 20 and d < 4.0 and o.height - 1.0 < 0.9 * d:
                assert abs(float(z[m].max()) - o.height) <= 2.5 * d / 32 + 0.02, o.label
                checked += 1
    assert checked >= 5


def test_with_height_channel_starts_as_the_detector_it_copies(
    tiny: dict[str, np.ndarray],
) -> None:
    shipped = TargetDetector.load()
    assert not shipped.cfg.height
    wide = td.with_height_channel(shipped)
    assert wide.cfg.height and wide.net.convs[0].in_channels == 5
    i = int(np.argmax(tiny["px"]))
    label = _label(tiny, i)
    a = shipped.detect(tiny["rgb"][i], tiny["depth"][i], shipped.query(label))
    b = wide.detect(tiny["rgb"][i], tiny["depth"][i], wide.query(label))
    assert a.visible == pytest.approx(b.visible, abs=1e-6)
    np.testing.assert_allclose(a.blocks, b.blocks, atol=1e-6)
    tuned, _ = train_detector(tiny, 3, batch=8, init=wide, lr=1e-2)
    assert tuned.net.convs[0].weight[:, 4].abs().sum() > 0  # the new input is trained
    with pytest.raises(ValueError, match="already"):
        td.with_height_channel(wide)


def test_the_shipped_detector_sees_a_target_in_plain_view() -> None:
    det = TargetDetector.load()
    assert det.cfg.colors == CFG.colors and det.cfg.names == CFG.names
    d = gen_detector_data("val", 1, 24, seed_offset=9000)  # a val scene, never a train one
    blocks = block_labels(d["mask"], CFG)
    near = [
        i
        for i in np.flatnonzero(d["px"] >= 200)
        if nearest_depth(d["depth"][i].astype(np.float32), blocks[i], CFG) < 2.0
    ]
    assert near, "the val scene's frames should hold a big, near target"
    i = max(near, key=lambda j: int(d["px"][j]))
    label = _label(d, int(i))
    seen = det.detect(d["rgb"][i], d["depth"][i], det.query(label))
    assert seen.visible > 0.5 and seen.color == label.split()[0]
    top = np.unravel_index(int(np.argmax(seen.blocks)), seen.blocks.shape)
    assert blocks[i][top], "its most likely block is one of the target's"
    spec = make_episodes("vln", "val", 1, seed_offset=9000)[0]
    scene_labels = {o.label for o in make_scene(spec.scene_kind, spec.scene_seed).objects}
    name = label.split()[1]
    absent = next(f"{c} {name}" for c in CFG.colors if f"{c} {name}" not in scene_labels)
    assert det.detect(d["rgb"][i], d["depth"][i], det.query(absent)).visible < 0.5
    scores = evaluate_detector(det, d)
    assert scores["visible_precision"] > 0.8 and scores["visible_recall"] > 0.8


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.slow
def test_the_cli_stage_trains_a_loadable_detector(tmp_path: Path) -> None:
    shipped = ASSETS / "detector" / "model.safetensors"
    before = _digest(shipped)
    out, data = tmp_path / "out", tmp_path / "data"
    args = ["--det-scenes", "2", "--det-poses", "8", "--det-held", "1", "--out", str(out)]
    args += ["--data-dir", str(data), "--json"]

    def train(*more: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "sparkd", "train", "detector", *args, *more],
            cwd=ROOT, capture_output=True, text=True, timeout=120,
        )  # fmt: skip

    bad = train("--det-poses", "0")  # stopped before any work
    assert bad.returncode != 0 and "--det-poses (0) must be >= 1" in bad.stderr
    assert "Traceback" not in bad.stderr and not data.exists()
    run = train("--steps", "3")
    assert run.returncode == 0, run.stderr
    det = TargetDetector.load(str(out / "detector"))
    assert det.cfg == CFG
    meta = json.loads((out / "detector" / "train.json").read_text())
    assert meta["steps"] == 3 and meta["data"]["split"] == "train"
    assert meta["held_out"]["samples"] == 50 and "visible_recall" in meta["held_out"]
    assert json.loads(run.stdout)["detector"]["steps"] == 3
    assert sorted(p.name.split("_")[1] for p in data.glob("detector_*.npz")) == ["train", "val"]
    again = train("--steps", "5", "--resume")  # cached frames, resumed training state
    assert again.returncode == 0, again.stderr
    assert "reusing" in again.stderr and "resumed at step 3" in again.stderr
    assert json.loads((out / "detector" / "train.json").read_text())["steps"] == 5
    assert _digest(shipped) == before, "--out elsewhere leaves the shipped detector alone"
    tall = train("--steps", "2", "--det-height", "--out", str(tmp_path / "tall"))
    assert tall.returncode == 0, tall.stderr
    assert TargetDetector.load(str(tmp_path / "tall" / "detector")).cfg.height
