"""The layout prior: labels from the scene's walls, records of real episodes, a falling loss, and
the own map's route paying for the walls the prior predicts."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import torch

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.layout_prior import LayoutNet, LayoutNetConfig, LayoutPrior, pool_max
from sparkd.sim.episodes import make_episodes
from sparkd.sim.geodesic import descend_path, geodesic_field, polyline_length
from sparkd.sim.scenes import make_scene
from sparkd.train.common import load_arrays
from sparkd.train.layout_prior import (
    KNOWN,
    OCC,
    VALID,
    WALL,
    WINDOW,
    _dihedral,
    _loss,
    decode,
    evaluate_layout_prior,
    gen_layout_data,
    train_layout_prior,
    wall_label,
)

TINY = LayoutNetConfig(width=(4, 8, 8, 8))  # the loops' speed, not the shipped size


@pytest.fixture(autouse=True)
def one_thread() -> Iterator[None]:
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


@pytest.fixture(scope="module")
def records(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("layout") / "train.npz"
    n = torch.get_num_threads()
    torch.set_num_threads(1)  # the function-scoped fixture is not yet in force here
    try:
        return gen_layout_data(out, "train", episodes=2, every=10, max_plans=60)
    finally:
        torch.set_num_threads(n)


def test_the_label_is_the_scenes_walls_and_what_lies_outside_it() -> None:
    spec = make_episodes("pointnav", "train", 1)[0]
    scene = make_scene(spec.scene_kind, spec.scene_seed)
    egomap = EgoMap()
    egomap.reset(np.array(spec.start[:2]), np.array(spec.goal))
    lab = wall_label(scene, egomap)
    assert lab.shape == egomap.kept.shape

    h, w = lab.shape
    rows, cols = np.mgrid[0:h, 0:w]
    xy = egomap.origin + (np.stack([cols, rows], -1) + 0.5) * egomap.cfg.resolution
    x, y = xy[..., 0], xy[..., 1]
    bw, bh = scene.width_m, scene.height_m
    outside = (x < -0.1) | (x > bw + 0.1) | (y < -0.1) | (y > bh + 0.1)
    assert outside.any() and lab[outside].all()  # beyond the building: all of it
    traversable = scene.is_traversable(xy)
    assert traversable.sum() > 1000 and not lab[traversable].any()  # the floor: none of it
    # every wall box whose middle lies on the map is labelled there (within a cell)
    checked = 0
    for b in scene.boxes:
        if b.obj != -1 or not b.blocking:
            continue
        c = np.floor(
            (np.array([b.xmin + b.xmax, b.ymin + b.ymax]) / 2 - egomap.origin)
            / egomap.cfg.resolution
        ).astype(int)
        if 1 <= c[0] < w - 1 and 1 <= c[1] < h - 1:
            assert lab[c[1] - 1 : c[1] + 2, c[0] - 1 : c[0] + 2].any()
            checked += 1
    assert checked >= 2


def test_records_of_real_episodes_hold_the_seen_map_and_its_labels(records: Path) -> None:
    data = load_arrays(records)
    r, ep = data["records"], data["episode"]
    assert r.shape[1:] == (WINDOW, WINDOW) and r.dtype == np.uint8 and len(r) >= 4
    assert set(ep.tolist()) == {0, 1}
    valid = (r & VALID) > 0
    known, occ, wall = (r & KNOWN) > 0, (r & OCC) > 0, (r & WALL) > 0
    assert not (known & ~valid).any() and not (occ & ~known).any()
    assert 0.01 < known[valid].mean() < 0.9  # the robot has seen some, not all, of its map
    # what the robot saw occupied lies mostly on true walls (furniture is the rest)
    assert 0.3 < wall[occ].mean() < 1.0
    # the map grows: later records of an episode know more than its first
    first = np.nonzero(ep == 0)[0]
    assert known[first[-1]].sum() > known[first[0]].sum()
    with pytest.raises(ValueError, match="never 'test'"):
        gen_layout_data(records.with_name("t.npz"), "test", episodes=1)


def test_the_eight_symmetries_are_distinct_and_invertible() -> None:
    x = torch.arange(12.0).reshape(1, 3, 4)
    outs = [_dihedral(x, k) for k in range(8)]
    assert len({tuple(o.flatten().tolist()) + tuple(o.shape) for o in outs}) == 8
    assert torch.equal(_dihedral(_dihedral(x, 1), 3), x)


def test_a_few_steps_make_the_loss_fall_and_the_checkpoint_loads(
    records: Path, tmp_path: Path
) -> None:
    data = load_arrays(records)["records"][:, :64, :64]
    x, y, w = decode(data)
    torch.manual_seed(0)
    net = LayoutNet(TINY)
    with torch.no_grad():
        before = float(_loss(net, x, y, w))
    meta = train_layout_prior(
        records, tmp_path / "prior", steps=60, batch=4, lr=3e-2, cfg=TINY, held_out=0.0,
        progress=False,
    )  # fmt: skip
    prior = LayoutPrior.load(tmp_path / "prior")
    with torch.no_grad():
        after = float(_loss(prior.net, x, y, w))
    assert after < 0.9 * before, (before, after)
    assert meta["final_loss"]["final_loss"] < meta["final_loss"]["first_loss"]
    scores = evaluate_layout_prior(prior, load_arrays(records)["records"])
    assert 0.0 < scores["wall_rate"] < 1.0 and scores["unknown_cells"] > 0
    # the probability map covers the own map's cells exactly, odd sizes included
    occ = np.zeros((37, 53), bool)
    p = prior.wall_probability(occ, occ)
    assert p.shape == (37, 53) and ((p >= 0) & (p <= 1)).all()


def test_pooling_keeps_any_marked_cell() -> None:
    m = np.zeros((5, 5), bool)
    m[4, 4] = True
    got = pool_max(m, 2)
    assert got.shape == (3, 3) and got[2, 2] and got.sum() == 1


def test_a_slow_band_sends_the_route_through_its_gap() -> None:
    free = np.ones((60, 60), bool)
    origin, res = np.zeros(2), 0.1
    start, goal = np.array([3.0, 1.0]), np.array([3.0, 5.0])
    plain = geodesic_field(free, origin, res, goal)
    same = geodesic_field(free, origin, res, goal, speed=np.ones((60, 60)))
    assert np.allclose(plain, same, atol=0.02)
    speed = np.ones((60, 60))
    speed[29:32, :] = 0.05  # a band across the way, 20x slower, with a gap at x 5.0..5.5
    speed[29:32, 50:55] = 1.0
    field = geodesic_field(free, origin, res, goal, speed=speed)
    path = descend_path(field, free & (speed > 0.5), origin, res, start, goal, 0.25)
    crossing = path[np.argmin(np.abs(path[:, 1] - 3.05))]
    assert 4.9 < crossing[0] < 5.6  # through the gap, not straight across
    assert polyline_length(path) > 4.5


def test_the_route_pays_for_walls_the_prior_predicts(tmp_path: Path) -> None:
    # a prior that calls one unseen strip wall (a net whose output is fixed by hand)
    net = LayoutNet(TINY)
    prior = LayoutPrior(net)
    cfg = EgoMapConfig(layout_cost=10.0, stretch=False)
    egomap = EgoMap(cfg)
    egomap._prior = prior
    egomap.reset(np.array([0.0, 0.0]), np.array([0.0, 6.0]))

    def strip(occupied: np.ndarray, known: np.ndarray) -> np.ndarray:
        p = np.zeros(occupied.shape, np.float32)
        r = int((3.0 - egomap.origin[1]) / cfg.resolution)
        c = int((2.0 - egomap.origin[0]) / cfg.resolution)
        p[r - 1 : r + 2, :] = 0.95  # a wall across at y = 3 ...
        p[r - 1 : r + 2, c : c + 12] = 0.0  # ... open at x 2.0..3.2
        return p

    prior.wall_probability = strip  # type: ignore[method-assign]
    route = egomap.route(np.array([0.0, 0.0]))
    assert route is not None
    crossing = route[np.argmin(np.abs(route[:, 1] - 3.0))]
    assert 1.8 < crossing[0] < 3.4, crossing  # the way the prior leaves open
    off = EgoMap(EgoMapConfig(stretch=False))
    off.reset(np.array([0.0, 0.0]), np.array([0.0, 6.0]))
    direct = off.route(np.array([0.0, 0.0]))
    assert direct is not None and np.abs(direct[:, 0]).max() < 0.3  # without it: straight
    # what the robot has seen overrides the prior
    assert (egomap.layout_wall_probability()[egomap.known] == 0).all()


def _strip_prior(egomap: EgoMap, gap: tuple[float, float] | None) -> None:
    """A prior (a net whose output is fixed by hand) that calls the unseen strip y = 3 wall,
    open on x in `gap` (None: closed all across)."""
    net = LayoutNet(TINY)
    prior = LayoutPrior(net)
    res = egomap.cfg.resolution

    def strip(occupied: np.ndarray, known: np.ndarray) -> np.ndarray:
        p = np.zeros(occupied.shape, np.float32)
        r = int((3.0 - egomap.origin[1]) / res)
        p[r - 1 : r + 2, :] = 0.95
        if gap is not None:
            c0, c1 = (int((g - egomap.origin[0]) / res) for g in gap)
            p[r - 1 : r + 2, c0:c1] = 0.0
        return p

    prior.wall_probability = strip  # type: ignore[method-assign]
    egomap._prior = prior


START, GOAL = np.array([0.0, 0.0]), np.array([0.0, 6.0])


def _strip_map(gap: tuple[float, float] | None) -> EgoMap:
    """A block-mode own map from START to GOAL with `_strip_prior`'s prior."""
    egomap = EgoMap(EgoMapConfig(layout_block_p=0.5, stretch=False))
    egomap.reset(START, GOAL)
    _strip_prior(egomap, gap)
    return egomap


def test_the_block_mode_goes_round_predicted_walls_and_drops_them_when_they_close_all() -> None:
    egomap = _strip_map((2.0, 3.2))
    assert egomap.layout_blocked().any()
    route = egomap.route(START)
    assert route is not None
    crossing = route[np.argmin(np.abs(route[:, 1] - 3.0))]
    assert 2.0 < crossing[0] < 3.2, crossing  # through the gap the prior leaves
    # a prior that closes every way is dropped: the route is the one without it
    direct = _strip_map(None).route(START)
    assert direct is not None and np.abs(direct[:, 0]).max() < 0.3
    # observed cells are never blocked by the prior
    seen = _strip_map(None)
    seen._kept[:] = -0.1  # every cell seen free
    assert not seen.layout_blocked().any()


def test_the_block_mode_tries_the_kept_layer_before_dropping_the_prior() -> None:
    # a person-high obstacle (fading layer) closes the prior's gap; the kept layer alone with
    # the prior still has the way through the gap, which beats dropping the prior
    egomap = _strip_map((2.0, 3.2))
    cfg = egomap.cfg
    r = int((3.0 - egomap.origin[1]) / cfg.resolution)
    c0, c1 = (int((g - egomap.origin[0]) / cfg.resolution) for g in (1.5, 3.7))
    egomap._fading[r - 2 : r + 3, c0:c1] = cfg.clamp[1]  # someone standing in the gap
    route = egomap.route(START)
    assert route is not None
    crossing = route[np.argmin(np.abs(route[:, 1] - 3.0))]
    assert 1.5 < crossing[0] < 3.7, crossing  # still the gap (through the person), not straight
    off = EgoMap(EgoMapConfig(stretch=False))
    off.reset(START, GOAL)
    off._fading[:] = egomap._fading
    plain = off.route(START)
    assert plain is not None and np.abs(plain[:, 0]).max() < 0.3


def test_the_cli_stage_trains_a_loadable_prior(tmp_path: Path) -> None:
    import json
    import subprocess
    import sys

    from sparkd.models.checkpoint import ASSETS

    root = Path(__file__).resolve().parents[2]
    shipped = ASSETS / "layout_prior" / "model.safetensors"
    before = shipped.read_bytes() if shipped.exists() else None
    out, data = tmp_path / "out", tmp_path / "data"
    args = ["--layout-episodes", "2", "--layout-plans", "60", "--out", str(out)]
    args += ["--data-dir", str(data), "--json", "--threads", "1"]

    def train(*more: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "sparkd", "train", "layout_prior", *args, *more],
            cwd=root, capture_output=True, text=True, timeout=300,
        )  # fmt: skip

    bad = train("--layout-plans", "0")  # stopped before any work
    assert bad.returncode != 0 and "--layout-plans (0) >= 1" in bad.stderr
    assert "Traceback" not in bad.stderr and not data.exists()
    run = train("--steps", "3")
    assert run.returncode == 0, run.stderr
    prior = LayoutPrior.load(out / "layout_prior")
    assert prior.cfg == LayoutNetConfig()
    meta = json.loads((out / "layout_prior" / "train.json").read_text())
    assert meta["steps"] == 3 and meta["records"] > 0 and meta["held_out_records"] > 0
    assert json.loads(run.stdout)["layout_prior"]["steps"] == 3
    again = train("--steps", "5", "--resume")  # cached records, resumed training state
    assert again.returncode == 0, again.stderr
    assert "reusing" in again.stderr and "resumed at step 3" in again.stderr
    after = shipped.read_bytes() if shipped.exists() else None
    assert after == before, "--out elsewhere leaves the shipped prior alone"


def test_the_shipped_prior_reads_unseen_walls_on_val_maps(tmp_path: Path) -> None:
    """Held out: the own maps of two VAL episodes (training saw only train scenes). The shipped
    prior must rank the never-observed wall cells above the open ones and beat the constant
    guess of their wall rate."""
    from sparkd.models.checkpoint import ASSETS

    assert (ASSETS / "layout_prior" / "model.safetensors").exists(), "no shipped layout prior"
    prior = LayoutPrior.load()
    path = gen_layout_data(tmp_path / "val.npz", "val", episodes=3, every=10, max_plans=80)
    scores = evaluate_layout_prior(prior, load_arrays(path)["records"])
    assert scores["auc"] > 0.8, scores
    assert scores["bce"] < 0.8 * scores["bce_constant"], scores
