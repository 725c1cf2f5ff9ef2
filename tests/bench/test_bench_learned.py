"""Learned methods through the daemon's reasoner/planner processes, end to end via `sparkd bench`.

A small slice (1 VLN episode × stream/wta realistic, 1 PointNav episode × s1 and its two ablations) in
subprocesses; every artifact's schema is checked, and a second identical `profile:` run must give
the same summary.json but for its date (lockstep determinism).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

CELL_KEYS = {
    "task", "method", "mode", "latency", "episodes", "SR", "NE", "SPL", "PSC", "Col", "AvgD",
    "lat_avg", "lat_max", "disp_avg", "disp_max", "ci95",
}  # fmt: skip
ROW_KEYS = {
    "task", "method", "mode", "latency", "episode_id", "seed", "version", "SR", "NE", "SPL",
    "PSC", "Col", "AvgD", "lat_avg", "lat_max", "disp_avg", "disp_max", "end_reason",
    "trace_hash", "updates", "wall_s", "sim_time_s",
}  # fmt: skip
LATENCY = "profile:vila8b_rtx4090"


def _bench(out: Path, *args: str) -> dict:  # type: ignore[type-arg]
    cmd = [sys.executable, "-m", "sparkd", "bench", "--out", str(out), "--json", "--no-progress",
           "--latency", LATENCY, "--episodes", "1", *args]  # fmt: skip
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300, check=False)
    assert p.returncode == 0, p.stderr[-3000:]
    return dict(json.loads(p.stdout))


def _check_rows(out: Path, cells: set[tuple[str, str, str]]) -> list[dict]:  # type: ignore[type-arg]
    rows = [json.loads(x) for x in (out / "results.jsonl").read_text().splitlines()]
    assert {(r["task"], r["method"], r["mode"]) for r in rows} == cells
    for r in rows:
        assert set(r) >= ROW_KEYS
        assert r["latency"] == (LATENCY if r["mode"] == "realistic" else "zero")
        assert r["sim_time_s"] > 0 and r["SR"] in (0.0, 100.0)
        assert all(len(u) == 2 and u[0] >= 0 and u[1] >= 0 for u in r["updates"])
    return rows


def test_learned_methods_through_components(tmp_path: Path) -> None:
    vln = tmp_path / "vln"
    summary = _bench(vln, "--task", "vln", "--methods", "stream,wta", "--modes", "realistic")
    rows = _check_rows(vln, {("vln", "stream", "realistic"), ("vln", "wta", "realistic")})
    assert summary == json.loads((vln / "summary.json").read_text())
    assert isinstance(summary["version"], str) and summary["date"]
    for cell in summary["cells"]:
        assert set(cell) >= CELL_KEYS and cell["episodes"] == 1
        for k in ("SR", "SPL"):
            lo, hi = cell["ci95"][k]
            assert lo <= cell[k] <= hi
    # Streaming hands over guidance after the first token; W-t-A only after the last one.
    lat = {r["method"]: r["lat_avg"] for r in rows}
    assert lat["stream"] > 0 and lat["wta"] >= 4 * lat["stream"]
    report = (vln / "report.md").read_text()
    for section in ("# sparkd benchmark report", "## VLN", "Realistic Dynamic Environment",
                    "## Knowledge-transfer ablation", "## Runtime and staleness profile",
                    "## Claims tested on this run"):  # fmt: skip
        assert section in report
    for png in ("radar.png", "staleness.png"):
        assert (vln / png).stat().st_size > 1000

    # Same slice again: identical summary but for the date (profile latency, lockstep clock).
    again = _bench(tmp_path / "vln2", "--task", "vln", "--methods", "stream,wta",
                   "--modes", "realistic")  # fmt: skip
    assert {k: v for k, v in again.items() if k != "date"} == {
        k: v for k, v in summary.items() if k != "date"
    }


def test_s1_and_its_ablations_through_components(tmp_path: Path) -> None:
    """PointNav: the flow planner with the point goal, no VLM, in both modes (its own test, on two
    workers: six planner-bound runs took 228 s on one worker of the 2026-12-18 host, most of one
    test's time-out). Test episode 200001: `s1` reaches its goal in ≈ 21 s of sim time, about
    half of 200000's."""
    pn = tmp_path / "pn"
    _bench(pn, "--task", "pointnav", "--methods", "s1,s1_random,s1_direct",
           "--modes", "idealized,realistic", "--workers", "2", "--seed-offset", "1")  # fmt: skip
    pn_rows = _check_rows(
        pn,
        {
            ("pointnav", m, mode)
            for m in ("s1", "s1_random", "s1_direct")
            for mode in ("idealized", "realistic")
        },
    )
    # The ablations run the same episode with another τ* rule (no critic) or without the
    # own-map route (goal point straight): other trajectories.
    hashes = {(r["method"], r["mode"]): r["trace_hash"] for r in pn_rows}
    assert hashes["s1", "idealized"] != hashes["s1_random", "idealized"]
    assert hashes["s1", "idealized"] != hashes["s1_direct", "idealized"]
    ideal = next(r for r in pn_rows if r["mode"] == "idealized" and r["method"] == "s1")
    assert ideal["lat_max"] == 0.0  # the world is frozen while the planner computes


def test_the_vlm_stop_ends_a_slot_method_episode(tmp_path: Path) -> None:
    """`stream` follows the planner, but the reasoner decides when it has arrived: on test episode
    200000 the shipped VLM answers "stop" near the goal, which ends the episode there (before the
    rule, the robot drove on until its time budget ran out, 638 ticks, and failed)."""
    from sparkd.runtime.simulator import says_stop

    assert says_stop("head ahead . target visible near . the next action is stop")
    assert not says_stop("the next action is turn left 30 degrees")
    assert not says_stop("no action named here")
    out = tmp_path / "stop"
    _bench(out, "--task", "vln", "--methods", "stream", "--modes", "idealized")
    (row,) = _check_rows(out, {("vln", "stream", "idealized")})
    assert row["end_reason"] == "stop" and row["steps"] < 638
    assert row["SR"] == 100.0 and row["NE"] <= 3.0


def test_the_seek_front_end_through_components(tmp_path: Path) -> None:
    """`--front-end seek`: the reasoner process's seeker says every answer, the VLM streams it
    teacher-forced and the planner follows the label bridge's slots. On test episode 200000 it
    reaches the target and its own "stop" ends the episode; the rows name the front-end (and its
    size check), and a rerun into the same --out with the VLM's own answers is refused, not
    mixed."""
    out = tmp_path / "seek"
    _bench(
        out, "--task", "vln", "--methods", "stream", "--modes", "idealized", "--front-end", "seek"
    )
    (row,) = _check_rows(out, {("vln", "stream", "idealized")})
    # the size check is on by default (the room extents are opt-in)
    assert row["reasoner"] == "front_end:seek,seek_size_check"
    assert row["end_reason"] == "stop" and row["SR"] == 100.0 and row["NE"] <= 3.0
    cmd = [sys.executable, "-m", "sparkd", "bench", "--out", str(out), "--no-progress",
           "--episodes", "1", "--task", "vln", "--methods", "stream", "--modes", "idealized"]  # fmt: skip
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300, check=False)
    assert p.returncode == 2 and "front_end:seek" in p.stderr


def _seek_val_rows(tmp_path: Path, offset: int, arms: dict[str, dict[str, str]]) -> dict:  # type: ignore[type-arg]
    """One val VLN episode (`stream`, Idealized, the seek front-end) per arm, each with its own
    environment variables: the arm's row."""
    rows = {}
    for name, env in arms.items():
        cmd = [sys.executable, "-m", "sparkd", "bench", "--out", str(tmp_path / name), "--json",
               "--no-progress", "--episodes", "1", "--split", "val", "--seed-offset", str(offset),
               "--task", "vln", "--methods", "stream", "--modes", "idealized",
               "--front-end", "seek"]  # fmt: skip
        p = subprocess.run(
            cmd, capture_output=True, text=True, timeout=400, check=False, env={**os.environ, **env}
        )
        assert p.returncode == 0, p.stderr[-3000:]
        (rows[name],) = _check_rows(tmp_path / name, {("vln", "stream", "idealized")})
    return rows


def test_the_slot_turn_through_components(tmp_path: Path) -> None:
    """`planner.slot_turn`: the planner process turns in place while the slots' intent is "back"
    or "sharp left / right". On val episode 9741 the seeker's first answers say "sharp left", so
    the same episode is driven differently with the shim on, and its row names the shim."""
    rows = _seek_val_rows(tmp_path, 9741, {"off": {}, "on": {"SPARKD_PLANNER__SLOT_TURN": "true"}})
    assert rows["off"]["planner"] == "fast" and rows["on"]["planner"] == "fast,slot_turn"
    assert rows["on"]["trace_hash"] != rows["off"]["trace_hash"]
    # with the VLM's own answers the shipped probe does not apply: refused before anything runs
    cmd = [sys.executable, "-m", "sparkd", "bench", "--out", str(tmp_path / "vlm"), "--episodes",
           "1", "--no-progress", "--task", "vln", "--methods", "stream", "--modes", "idealized"]  # fmt: skip
    env = {**os.environ, "SPARKD_PLANNER__SLOT_TURN": "true"}
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300, check=False, env=env)
    assert p.returncode != 0 and "needs reasoner.front_end seek" in p.stderr
    assert not (tmp_path / "vlm" / "results.jsonl").exists()


def test_the_slot_recovery_through_components(tmp_path: Path) -> None:
    """`planner.slot_recovery`. Val episode 1764 through the processes (the planner's noise is
    seeded by the row's id, so the path is not the in-process one): the shipped robot drives into
    furniture and ends the episode pressed against it (the world's clearance there is its
    radius). With the option the planner process steps it off, so the same episode is driven
    differently, and its row names the option."""
    on = {"SPARKD_PLANNER__SLOT_RECOVERY": "true"}
    rows = _seek_val_rows(tmp_path, 1764, {"off": {}, "on": on})
    assert rows["off"]["planner"] == "fast" and rows["on"]["planner"] == "fast,slot_recovery"
    assert rows["on"]["trace_hash"] != rows["off"]["trace_hash"]


def test_the_slot_walker_memory_through_components(tmp_path: Path) -> None:
    """`planner.slot_walker_memory`: the planner process keeps slot plans clear of the walkers
    its camera saw, re-picking τ* along its own way. On val episode 1960 a walker comes at the
    robot in its first seconds, so the same episode is driven differently with the memory, and
    its row names it."""
    on = {"SPARKD_PLANNER__SLOT_WALKER_MEMORY": "true"}
    rows = _seek_val_rows(tmp_path, 1960, {"off": {}, "on": on})
    assert rows["off"]["planner"] == "fast" and rows["on"]["planner"] == "fast,slot_walker_memory"
    assert rows["on"]["trace_hash"] != rows["off"]["trace_hash"]


def test_the_walker_memory_through_components(tmp_path: Path) -> None:
    """`planner.walker_memory` (on by default): the planner process tracks the walkers its camera
    saw and re-picks τ* among the flow's own candidates when τ* runs into one's prediction. On
    val PointNav episode 8064 a walker crosses the robot's way, so the same episode is driven
    differently without the memory (both reach the goal), and the rows say which ran."""
    rows = {}
    for name, env in {"off": {"SPARKD_PLANNER__WALKER_MEMORY": "false"}, "on": {}}.items():
        cmd = [sys.executable, "-m", "sparkd", "bench", "--out", str(tmp_path / name), "--json",
               "--no-progress", "--episodes", "1", "--split", "val", "--seed-offset", "8064",
               "--task", "pointnav", "--methods", "s1", "--modes", "idealized"]  # fmt: skip
        p = subprocess.run(
            cmd, capture_output=True, text=True, timeout=300, check=False, env={**os.environ, **env}
        )
        assert p.returncode == 0, p.stderr[-3000:]
        (rows[name],) = _check_rows(tmp_path / name, {("pointnav", "s1", "idealized")})
    assert rows["off"]["planner"] == "fast,wall_lines"
    assert rows["on"]["planner"] == "fast,wall_lines,walker_memory"
    assert rows["on"]["trace_hash"] != rows["off"]["trace_hash"]
    assert rows["off"]["SR"] == rows["on"]["SR"] == 100.0


@pytest.mark.parametrize(
    ("options", "tags"),
    [
        (("SEEK_ROOM_EXTENTS",), "seek_room_extents"),
        (("SEEK_ROOM_NET", "SEEK_ROOM_EXTENTS"), "seek_room_net,seek_room_extents"),
        (("SEEK_ROOM_EXTENTS", "SEEK_EXTENTS_HOLD"), "seek_room_extents,seek_extents_hold"),
        (("SEEK_ROUTE_MEMORY", "SEEK_WALL_LINES"), "seek_route_memory,seek_wall_lines"),
        (
            ("SEEK_FRONTIER_GAIN=0.5", "SEEK_FRONTIER_HOLD_M=2"),
            "seek_frontier_gain:0.5,seek_frontier_hold_m:2",
        ),
    ],
)
def test_the_seekers_options_through_components(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, options: tuple[str, ...], tags: str
) -> None:
    """The seeker's opt-in options reach the reasoner process: `reasoner.seek_room_extents` (it
    loads the shipped room recogniser, read per room of the own map), that with
    `reasoner.seek_room_net` (one recogniser shared), with `reasoner.seek_extents_hold` (the
    veto held, not refuted), `reasoner.seek_route_memory` with
    `reasoner.seek_wall_lines`, `reasoner.seek_frontier_gain` with `reasoner.seek_frontier_hold_m`.
    Test episode 200000 names the lobby; with each the seeker still reaches the red couch and
    stops, and the rows name the options."""
    for option in options:
        name, _, value = option.partition("=")
        monkeypatch.setenv(f"SPARKD_REASONER__{name}", value or "true")
    out = tmp_path / "seek"
    _bench(
        out, "--task", "vln", "--methods", "stream", "--modes", "idealized", "--front-end", "seek"
    )
    (row,) = _check_rows(out, {("vln", "stream", "idealized")})
    assert row["reasoner"] == ",".join(["front_end:seek", "seek_size_check"] + [tags] * bool(tags))
    assert row["end_reason"] == "stop" and row["SR"] == 100.0 and row["NE"] <= 3.0
