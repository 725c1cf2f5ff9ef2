"""Episodes: deterministic per seed, JSONL round trip, benchmark statistics, true directions."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sparkd.cli import main as cli_main
from sparkd.sim.config import SimSettings
from sparkd.sim.episode_stats import episode_stats
from sparkd.sim.episodes import EpisodeSpec, make_episodes, read_split_jsonl, write_split_jsonl
from sparkd.sim.instructions import bearing, direction_class, stated_direction
from sparkd.sim.patrols import ENCOUNTERS
from sparkd.sim.scenes import make_scene


@pytest.fixture(scope="module")
def vln100() -> list[EpisodeSpec]:
    return make_episodes("vln", "test", 100)


def test_deterministic_and_seeded_by_split() -> None:
    a = make_episodes("pointnav", "val", 3, seed_offset=5)
    b = make_episodes("pointnav", "val", 3, seed_offset=5)
    assert [e.to_json() for e in a] == [e.to_json() for e in b]
    lo, _ = SimSettings().split_range("val")
    assert [e.seed for e in a] == [lo + 5, lo + 6, lo + 7]
    c = make_episodes("pointnav", "val", 1, seed_offset=6)
    assert c[0].to_json() == a[1].to_json()
    assert a[0].to_json() != a[1].to_json()
    with pytest.raises(ValueError, match="overflows"):
        make_episodes("pointnav", "val", 2, seed_offset=9_999)


def test_jsonl_round_trip(tmp_path: Path, vln100: list[EpisodeSpec]) -> None:
    p = tmp_path / "split.jsonl"
    assert write_split_jsonl(p, vln100[:10]) == 10
    back = read_split_jsonl(p)
    assert [e.to_json() for e in back] == [e.to_json() for e in vln100[:10]]
    assert isinstance(back[0].reference_path, np.ndarray) and back[0].reference_path.shape[1] == 2
    with pytest.raises(ValueError, match="unknown episode fields"):
        EpisodeSpec.from_dict({**vln100[0].to_dict(), "bogus": 1})


def test_pointnav_geometry() -> None:
    s = SimSettings()
    for e in make_episodes("pointnav", "train", 6):
        assert e.instruction is None and e.success_radius == s.success_radius_pointnav
        assert s.geodesic_min_m <= e.geodesic_m <= s.geodesic_max_m
        scene = make_scene(e.scene_kind, e.scene_seed)
        assert scene.is_traversable(np.array(e.start[:2])) and scene.is_traversable(
            np.array(e.goal)
        )
        assert np.allclose(e.reference_path[0], e.start[:2], atol=1e-3)
        assert np.allclose(e.reference_path[-1], e.goal, atol=1e-3)


def test_split_statistics(vln100: list[EpisodeSpec]) -> None:
    st = episode_stats(vln100)
    assert 6.0 <= st["geodesic_m"]["median"] <= 10.0  # type: ignore[index]
    assert st["patrol_length_m"]["median"] >= 12.0  # type: ignore[index]
    assert len(st["templates"]) >= 12  # type: ignore[arg-type]
    assert st["encounters_per_episode_min"] >= 2
    assert set(ENCOUNTERS) <= set(st["patterns"])  # type: ignore[arg-type]
    assert len(st["scene_kinds"]) == 5  # type: ignore[arg-type]
    for role in ("action", "direction", "place", "object"):
        assert len(st["vocabulary"][role]) >= 4, role  # type: ignore[index]


def test_vln_goal_next_to_target_and_directions_true(vln100: list[EpisodeSpec]) -> None:
    checked = 0
    for e in vln100[:40]:
        scene = make_scene(e.scene_kind, e.scene_seed)
        assert e.target_index is not None and e.instruction
        o = scene.objects[e.target_index]
        assert o.label == e.target_object
        assert o.name in e.instruction
        assert float(o.distance_to(np.array(e.goal))) <= 1.0 + 1e-6
        said = stated_direction(e.instruction)
        if said is not None:
            assert said == direction_class(bearing(e.start, o.center)), e.instruction
            checked += 1
    assert checked >= 5


def test_patrol_encounters_relate_to_reference_path(vln100: list[EpisodeSpec]) -> None:
    s = SimSettings()
    for e in vln100[:20]:
        ref = e.reference_path
        n = len(e.pedestrians)
        assert s.ped_min <= n <= s.ped_max
        for p in e.pedestrians:
            dmin = np.min(np.hypot(*(p.waypoints[:, None, :] - ref[None, :, :]).transpose(2, 0, 1)))
            if p.pattern != "background":
                assert dmin < 1.0, (p.pattern, dmin)  # encounters touch the robot's route
            assert np.hypot(*(p.waypoints[0] - ref[0])) >= 1.5  # no one starts on the robot
        frontal = [p for p in e.pedestrians if p.pattern == "frontal"]
        for p in frontal:  # walks the reference path backwards, towards the robot
            near = [int(np.argmin(np.hypot(*(ref - w).T))) for w in p.waypoints[:3]]
            if np.min(np.hypot(*(ref - p.waypoints[0]).T)) < 0.5 and near[0] > 2:
                assert near[2] < near[0], near


def test_cli_stats_and_export(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main(["episodes", "stats", "--task", "pointnav", "--split", "test", "-n", "3"]) == 0
    out = capsys.readouterr().out
    assert "geodesic" in out and "patterns" in out
    path = tmp_path / "e.jsonl"
    assert (
        cli_main(
            ["episodes", "export", "--task", "vln", "--split", "val", "-n", "2", "--out", str(path)]
        )
        == 0
    )
    assert len(read_split_jsonl(path)) == 2
    assert math.isfinite(read_split_jsonl(path)[0].geodesic_m)
