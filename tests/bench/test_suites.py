"""Suites: every shipped YAML validates, the presets keep their promises, bad input is explained."""

from __future__ import annotations

from pathlib import Path

import pytest

from sparkd.bench.suites import Suite, SuiteError, load_suite, shipped_suites, suite_from_dict

ALL_METHODS = {"stream", "wta", "meanpool", "single", "s1", "pathfollower", "orca"}


def test_shipped_suites_are_the_three_presets() -> None:
    assert {"quick", "standard", "full"} <= set(shipped_suites())


@pytest.mark.parametrize("name", shipped_suites())
def test_every_shipped_suite_validates(name: str) -> None:
    suite = load_suite(name)
    assert isinstance(suite, Suite) and suite.name == name
    assert suite.latency_of("idealized") == "zero"
    assert suite.latency_of("realistic").startswith(("profile:", "measured"))
    assert suite.episode_runs == len(suite.cells) * suite.episodes > 0
    with pytest.raises(AttributeError):
        suite.episodes = 1  # type: ignore[misc]  # frozen


def test_quick_is_small_and_covers_both_tasks_and_modes() -> None:
    q = load_suite("quick")
    assert dict(q.tasks).keys() == {"pointnav", "vln"}
    assert set(q.modes) == {"idealized", "realistic"}
    assert q.latency == "profile:vila8b_rtx4090"
    assert 2 <= q.episodes <= 10  # a smoke run: small, but more than one paired episode
    assert {"stream", "wta", "single"} <= set(q.methods("vln"))
    assert {"s1", "pathfollower"} <= set(q.methods("pointnav"))
    assert q.budget_min is not None and q.budget_min <= 3


def test_standard_is_paired_over_all_methods() -> None:
    s = load_suite("standard")
    assert s.episodes >= 100
    assert {m for _, ms in s.tasks for m in ms} == ALL_METHODS
    assert set(s.modes) == {"idealized", "realistic"}
    assert s.budget_min is not None and s.budget_min <= 90 and s.workers == 2
    full = load_suite("full")
    assert full.episodes > s.episodes


def test_load_by_path(tmp_path: Path) -> None:
    p = tmp_path / "mine.yaml"
    p.write_text(
        "tasks: {pointnav: [pathfollower, orca]}\nmodes: [idealized]\n"
        "latency: measured\nepisodes: 3\n"
    )
    suite = load_suite(p)
    assert suite.name == "mine" and suite.methods("pointnav") == ("pathfollower", "orca")
    assert suite.cells == [
        ("pointnav", "pathfollower", "idealized"),
        ("pointnav", "orca", "idealized"),
    ]


def test_bench_settings_follow_the_suite() -> None:
    s = load_suite("quick")
    bs = s.bench_settings("pointnav")
    assert bs.task == "pointnav" and bs.methods == s.methods("pointnav")
    assert bs.episodes == s.episodes and bs.modes == s.modes and bs.split == s.split


def _base() -> dict[str, object]:
    return {
        "name": "t",
        "tasks": {"vln": ["stream"]},
        "modes": ["realistic"],
        "latency": "profile:vila8b_rtx4090",
        "episodes": 2,
    }


@pytest.mark.parametrize(
    ("patch", "message"),
    [
        ({"tasks": {"vln": ["straem"]}}, "did you mean 'stream'"),
        ({"tasks": {"pointnv": ["s1"]}}, "did you mean 'pointnav'"),
        ({"tasks": {"vln": ["s1"]}}, "cannot run task 'vln'"),
        ({"modes": ["realstic"]}, "did you mean 'realistic'"),
        ({"latency": "zero"}, "must be 'measured', 'measured\\*SCALE' or 'profile:NAME'"),
        ({"latency": "profile:vila8b_rtx409"}, "did you mean 'vila8b_rtx4090'"),
        ({"episodes": 0}, "episodes must be an integer >= 1"),
        ({"split": "tst"}, "did you mean 'test'"),
        ({"episdoes": 3}, "did you mean 'episodes'"),
    ],
)
def test_bad_suites_are_explained(patch: dict[str, object], message: str) -> None:
    with pytest.raises(SuiteError, match=message):
        suite_from_dict({**_base(), **patch})


def test_measured_latency_may_be_scaled() -> None:
    assert suite_from_dict({**_base(), "latency": "measured*1.5"}).latency == "measured*1.5"


def test_unknown_suite_name_suggests_a_shipped_one() -> None:
    with pytest.raises(SuiteError, match="did you mean 'quick'"):
        load_suite("quik")
