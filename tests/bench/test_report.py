"""report.md: paper-shaped tables from summary + rows, paper numbers beside, claims tested honestly."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from sparkd.bench.report import (
    PAPER_LABEL,
    claims,
    episodes_by_cell,
    load_paper_tables,
    paired_bootstrap_ratio,
    write_report,
)

REPO = Path(__file__).resolve().parents[2]
SHIPPED_PAPER = REPO / "configs" / "bench" / "paper_tables.json"

# Per-method success probability and per-update latency (s) of the synthetic run.
VLN = {"stream": (0.7, 0.18), "wta": (0.3, 0.79), "meanpool": (0.7, 0.18), "single": (0.2, 0.8)}
POINTNAV = {"s1": (0.6, 0.02), "pathfollower": (0.8, 0.0), "orca": (0.5, 0.0)}


def synthetic_rows(n: int = 40, seed: int = 0) -> list[dict[str, Any]]:
    """Paired episodes: one uniform draw per (episode, mode) shared by every method."""
    rng = np.random.default_rng(seed)
    rows = []
    for task, methods in (("vln", VLN), ("pointnav", POINTNAV)):
        for mode in ("idealized", "realistic"):
            u = rng.random(n)
            for m, (p, lat) in methods.items():
                p_eff = p if mode == "idealized" else p - (0.25 if m in ("wta", "single") else 0.05)
                for i in range(n):
                    ok = u[i] < p_eff
                    real = mode == "realistic"
                    rows.append({
                        "task": task, "method": m, "mode": mode, "seed": 200_000 + i,
                        "episode_id": f"{task}-test-{200_000 + i}", "split": "test",
                        "latency": "profile:vila8b_rtx4090" if real else "zero",
                        "SR": 100.0 * ok, "NE": 0.5 if ok else 4.0, "SPL": 90.0 * ok,
                        "PSC": 95.0, "Col": 0.0, "AvgD": None if i == 0 else 3.0,
                        "lat_avg": lat if real else 0.0, "lat_max": 1.5 * lat if real else 0.0,
                        "disp_avg": 0.3 * lat if real else 0.0, "disp_max": lat if real else 0.0,
                        "version": "0.1.0",
                    })  # fmt: skip
    return rows


def summary_of(rows: list[dict[str, Any]]) -> dict[str, Any]:
    return {"version": "0.1.0", "suite": "synthetic", "date": "2026-01-02", "cells": []}


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> str:
    out = tmp_path_factory.mktemp("bench")
    rows = synthetic_rows()
    path = write_report(out, summary_of(rows), rows, SHIPPED_PAPER)
    assert path == out / "report.md"
    return path.read_text(encoding="utf-8")


def test_header_states_protocol(report: str) -> None:
    assert "version: 0.1.0" in report and "suite: synthetic" in report
    assert "date: 2026-01-02" in report and "split: test" in report
    assert "idealized = zero" in report and "realistic = profile:vila8b_rtx4090" in report
    assert "200000–200039 (40 distinct)" in report


def test_tables_shaped_like_the_paper(report: str) -> None:
    for title in ("## VLN", "## PointNav", "Knowledge-transfer ablation", "Bridge ablation",
                  "## Runtime and staleness profile (realistic)", "## Claims tested"):  # fmt: skip
        assert title in report
    assert report.count("### Idealized Dynamic Environment") == 2
    assert report.count("### Realistic Dynamic Environment") == 2
    assert "| SR | NE | SPL | PSC | Col | AvgD |" in report
    assert "*pathfollower † (oracle)*" in report and "*orca † (oracle)*" in report
    # stream's realistic SR with its CI: 0.65 success probability on 40 episodes.
    line = next(ln for ln in report.splitlines() if ln.startswith("| stream (SPARK-VLN")
                and "profile:" in ln)  # fmt: skip
    sr = line.split("|")[4].strip()
    assert sr.count("[") == 1 and 40.0 < float(sr.split()[0]) < 90.0


def test_paper_numbers_beside_and_labelled(report: str) -> None:
    assert report.count(PAPER_LABEL) >= 6
    assert "| SPARK-VLN | 34.80 | 6.21 | 28.68 | 93.9 | 29.3 | 5.13 |" in report
    assert "| W-t-A | 24.80 |" in report and "| Mean-Pool | 25.20 |" in report
    assert "| SPARK-VLN (Stream) | 0.185 | 1.030 | 0.050 | 0.694 |" in report


def test_claims_hold_or_not_honestly(report: str) -> None:
    eps = episodes_by_cell(synthetic_rows())
    found = {c["claim"]: c for c in claims(eps, load_paper_tables(SHIPPED_PAPER))}
    wta = found["VLN Realistic: stream − wta SR > 0"]
    assert wta["n"] == 40 and wta["lo"] > 0 and wta["verdict"].startswith("**holds**")
    assert wta["paper"] == pytest.approx(10.0)
    # meanpool behaves exactly like stream here: the claim must not be reported as holding.
    mp = found["VLN Realistic: stream − meanpool SR > 0"]
    assert mp["estimate"] == 0.0 and "does not hold" in mp["verdict"]
    lat = found["VLN Realistic: lat_avg ratio wta / stream > 1"]
    assert lat["estimate"] == pytest.approx(0.79 / 0.18) and "holds" in lat["verdict"]
    assert lat["paper"] == pytest.approx(0.788 / 0.185)
    drop = found["vln: wta SR Idealized − Realistic > 0 (staleness hurts)"]
    assert drop["estimate"] > 0 and drop["n"] == 40
    # Oracles had no guidance updates: the degradation claim is tested, ratios are not.
    assert "pointnav: pathfollower SR Idealized − Realistic > 0 (staleness hurts)" in found
    assert "| VLN Realistic: stream − wta SR > 0 | 40 |" in report


def test_missing_methods_are_omitted(tmp_path: Path) -> None:
    rows = [r for r in synthetic_rows(12) if r["method"] in ("pathfollower", "orca")]
    text = write_report(
        tmp_path, {"version": "0.1.0", "cells": []}, rows, SHIPPED_PAPER
    ).read_text()
    assert "## PointNav" in text and "## VLN" not in text
    assert "ablation" not in text and "stream (SPARK-VLN" not in text
    assert "date: not recorded" in text


def test_summary_cells_win_over_rows(tmp_path: Path) -> None:
    cell = {"task": "pointnav", "method": "orca", "mode": "idealized", "latency": "zero",
            "episodes": 7, "SR": 12.5, "NE": 1.0, "SPL": 11.0, "PSC": 90.0, "Col": 5.0,
            "AvgD": 2.0, "lat_avg": 0.0, "lat_max": 0.0, "disp_avg": 0.0, "disp_max": 0.0,
            "ci95": {"SR": [1.0, 30.0], "SPL": [0.5, 28.0]}, "privileged": True}  # fmt: skip
    text = write_report(tmp_path, {"version": "9", "cells": [cell]}, [], None).read_text()
    assert "| *orca † (oracle)* | zero | 7 | 12.50 [1.0, 30.0] | 1.00 | 11.00 [0.5, 28.0] |" in text


def test_paper_tables_lookup(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match=r"nowhere\.json"):
        load_paper_tables(tmp_path / "nowhere.json")
    copy = tmp_path / "p.json"
    shutil.copy(SHIPPED_PAPER, copy)
    assert load_paper_tables(copy) == json.loads(SHIPPED_PAPER.read_text())
    assert load_paper_tables(None) is not None  # shared copy or the shipped one


def test_paired_ratio() -> None:
    r = paired_bootstrap_ratio([2.0, 4.0, 6.0], [1.0, 2.0, 3.0])
    assert r["ratio"] == pytest.approx(2.0) and r["lo"] == pytest.approx(2.0)
    assert np.isnan(paired_bootstrap_ratio([1.0], [0.0])["ratio"])


def test_acceptance_claims_use_their_thresholds() -> None:
    eps = episodes_by_cell(synthetic_rows())
    found = {c["claim"]: c for c in claims(eps, load_paper_tables(SHIPPED_PAPER))}
    sr = found["VLN Realistic: stream − wta SR ≥ 5 points, CI above 0"]
    assert sr["estimate"] >= 5.0 and sr["lo"] > 0 and sr["verdict"].startswith("**holds**")
    # Displacement is 0.3 × latency for every method, so stream / wta = 0.18 / 0.79 ≈ 0.23 ≤ 0.3.
    disp = found["VLN Realistic: disp_avg stream / wta ≤ 0.3"]
    assert disp["estimate"] == pytest.approx(0.18 / 0.79) and "holds" in disp["verdict"]
    # wta / stream latency 0.79 / 0.18 ≈ 4.39: every episode has the same value, so the CI is a
    # point and the claim holds; 4.39 is not ≥ 5, which a tighter threshold would catch.
    lat = found["VLN Realistic: lat_avg wta / stream ≥ 4"]
    assert lat["estimate"] == pytest.approx(0.79 / 0.18) and lat["verdict"].startswith("**holds")
    assert lat["paper"] == pytest.approx(0.788 / 0.185)
    assert disp["paper"] == pytest.approx(0.050 / 0.213) and sr["paper"] == pytest.approx(10.0)
    # single loses its 20 points, wta 25, stream and meanpool 5: single's drop exceeds stream's
    # and meanpool's but not wta's — reported as not holding against wta.
    assert found["VLN: single's SR drop (Idealized − Realistic) > stream's"]["lo"] > 0
    vs_wta = found["VLN: single's SR drop (Idealized − Realistic) > wta's"]
    assert vs_wta["estimate"] < 0 and "does not hold" in vs_wta["verdict"]


def test_threshold_claims_fail_when_the_run_falls_short() -> None:
    rows = synthetic_rows()
    for r in rows:  # stream's latency (and displacement) half of wta's: ratio 2, not ≥ 4
        if r["method"] == "stream" and r["mode"] == "realistic":
            r["lat_avg"], r["disp_avg"] = 0.395, 0.1185
    found = {c["claim"]: c for c in claims(episodes_by_cell(rows), None)}
    lat = found["VLN Realistic: lat_avg wta / stream ≥ 4"]
    assert lat["estimate"] == pytest.approx(2.0) and "wrong side" in lat["verdict"]
    disp = found["VLN Realistic: disp_avg stream / wta ≤ 0.3"]
    assert disp["estimate"] == pytest.approx(0.5) and "does not hold" in disp["verdict"]
