"""`sparkd bench` end to end in a subprocess: results.jsonl, summary.json, and resuming."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from sparkd.models.checkpoint import ASSETS

CELL_KEYS = {
    "task", "method", "mode", "latency", "episodes", "SR", "NE", "SPL", "PSC", "Col", "AvgD",
    "lat_avg", "lat_max", "disp_avg", "disp_max", "ci95",
}  # fmt: skip


def _bench(
    out: Path, *extra: str, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, "-m", "sparkd", "bench", "--task", "pointnav", "--split", "val",
           "--methods", "pathfollower,orca", "--episodes", "3", "--out", str(out), "--json",
           "--no-progress", *extra]  # fmt: skip
    return subprocess.run(cmd, capture_output=True, text=True, timeout=240, check=False, env=env)


@pytest.mark.slow
def test_bench_writes_results_and_resumes(tmp_path: Path) -> None:
    out = tmp_path / "run"
    p = _bench(out)
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    rows = [json.loads(x) for x in (out / "results.jsonl").read_text().splitlines()]
    assert len(rows) == 6
    assert {(r["method"], r["mode"]) for r in rows} == {
        ("pathfollower", "idealized"),
        ("orca", "idealized"),
    }
    assert len({r["episode_id"] for r in rows}) == 3
    assert summary == json.loads((out / "summary.json").read_text())
    assert isinstance(summary["version"], str)
    for cell in summary["cells"]:
        assert set(cell) >= CELL_KEYS
        assert cell["episodes"] == 3 and cell["latency"] == "zero" and cell["mode"] == "idealized"
        assert 0 <= cell["SR"] <= 100 and 0 <= cell["Col"] <= 100
        lo, hi = cell["ci95"]["SR"]
        assert lo <= cell["SR"]
        assert cell["SR"] <= hi

    # A rerun finds every row done: nothing appended, same summary.
    again = _bench(out)
    assert again.returncode == 0, again.stderr
    assert len((out / "results.jsonl").read_text().splitlines()) == 6
    assert json.loads(again.stdout)["cells"] == summary["cells"]

    # Asking for one more episode runs only that one.
    more = _bench(out, "--episodes", "4")
    assert more.returncode == 0, more.stderr
    assert len((out / "results.jsonl").read_text().splitlines()) == 8


def test_bench_rejects_unknown_method(tmp_path: Path) -> None:
    cmd = [sys.executable, "-m", "sparkd", "bench", "--methods", "pathfolower", "--episodes", "1",
           "--out", str(tmp_path), "--no-progress"]  # fmt: skip
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)
    assert p.returncode == 2 and "did you mean 'pathfollower'" in p.stderr


def test_a_rerun_with_another_planner_is_refused_not_mixed(tmp_path: Path) -> None:
    out = tmp_path / "run"
    p = _bench(out, "--episodes", "1")
    assert p.returncode == 0, p.stderr
    before = (out / "results.jsonl").read_text()
    # the default point route runs the wall lines and the walker memory (tagged: pointnav rows)
    assert {json.loads(x)["planner"] for x in before.splitlines()} == {
        "fast,wall_lines,walker_memory"
    }
    env = {**os.environ, "SPARKD_PLANNER__VARIANT": "wide"}
    again = _bench(out, "--episodes", "2", env=env)
    assert again.returncode == 2 and "use another --out" in again.stderr
    assert (out / "results.jsonl").read_text() == before  # nothing appended
    # likewise another reasoner checkpoint (the rows record it as well)
    assert {json.loads(x)["reasoner"] for x in before.splitlines()} == {"shipped"}
    env = {**os.environ, "SPARKD_REASONER__BRIDGE_CHECKPOINT": str(ASSETS / "bridge")}
    again = _bench(out, "--episodes", "2", env=env)
    assert again.returncode == 2 and "reasoner" in again.stderr
    assert (out / "results.jsonl").read_text() == before


def test_rows_of_the_wide_planner_under_its_old_name_resume_as_wide(tmp_path: Path) -> None:
    """Rows written before 2026-12-23 say planner "default" for the wide planner (and its point
    route had no layout prior and no walker memory): a rerun with that planner resumes them,
    one with the now default stack is refused."""
    out = tmp_path / "run"
    wide = {
        **os.environ,
        "SPARKD_PLANNER__VARIANT": "wide",
        "SPARKD_PLANNER__LAYOUT_COST": "0",
        "SPARKD_PLANNER__LAYOUT_BLOCK_P": "null",
        "SPARKD_PLANNER__WALKER_MEMORY": "false",
    }
    p = _bench(out, "--episodes", "1", env=wide)
    assert p.returncode == 0, p.stderr
    results = out / "results.jsonl"
    rows = [json.loads(x) for x in results.read_text().splitlines()]
    assert {r["planner"] for r in rows} == {"wide"}
    results.write_text("".join(json.dumps({**r, "planner": "default"}) + "\n" for r in rows))
    refused = _bench(out, "--episodes", "2")
    assert refused.returncode == 2 and "use another --out" in refused.stderr
    resumed = _bench(out, "--episodes", "2", env=wide)
    assert resumed.returncode == 0, resumed.stderr
    assert len(results.read_text().splitlines()) == 2 * len(rows)


def test_the_rows_name_what_the_point_route_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    """`models_in_use(task)`: the layout prior and the walker memory change only the point
    route, so PointNav rows name them and VLN rows do not (and the other way round for the slot
    goals' walker memory); a learned prior is named as such."""
    from sparkd.bench.runner import models_in_use

    for name in [k for k in os.environ if k.startswith("SPARKD_PLANNER__")]:
        monkeypatch.delenv(name)
    assert models_in_use("pointnav")["planner"] == "fast,wall_lines,walker_memory"
    assert models_in_use("vln")["planner"] == "fast"
    monkeypatch.setenv("SPARKD_PLANNER__LAYOUT_SOURCE", "learned")
    assert models_in_use("pointnav")["planner"] == "fast,layout_prior,walker_memory"
    monkeypatch.setenv("SPARKD_PLANNER__LAYOUT_COST", "0")
    monkeypatch.setenv("SPARKD_PLANNER__LAYOUT_BLOCK_P", "null")
    monkeypatch.setenv("SPARKD_PLANNER__WALKER_MEMORY", "false")
    assert models_in_use("pointnav")["planner"] == "fast"
    monkeypatch.setenv("SPARKD_PLANNER__ROUTE", "false")  # no route: nothing of it runs
    monkeypatch.setenv("SPARKD_PLANNER__WALKER_MEMORY", "true")
    assert models_in_use("pointnav")["planner"] == "fast"
    # the slot goals' walker memory changes only slot plans: VLN rows name it, PointNav rows not
    monkeypatch.setenv("SPARKD_PLANNER__SLOT_WALKER_MEMORY", "true")
    assert models_in_use("vln")["planner"] == "fast,slot_walker_memory"
    assert models_in_use("pointnav")["planner"] == "fast"
