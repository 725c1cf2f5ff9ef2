"""Figures: radar chart and staleness histograms are written as real PNGs from bench rows."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sparkd.bench.figures import radar_values, staleness_samples, write_figures
from sparkd.bench.report import cells_from

PNG = b"\x89PNG\r\n\x1a\n"


def _rows() -> list[dict[str, object]]:
    rows: list[dict[str, object]] = []
    for task, methods in (("vln", ("stream", "wta")), ("pointnav", ("s1", "pathfollower"))):
        for mode in ("idealized", "realistic"):
            for m in methods:
                for i in range(4):
                    lat = 0.0 if mode == "idealized" or m == "pathfollower" else 0.2 + 0.1 * i
                    row: dict[str, object] = {
                        "task": task, "method": m, "mode": mode, "seed": i,
                        "episode_id": f"{task}-{i}", "latency": "zero",
                        "SR": 100.0 * (i % 2), "NE": 1.0 + i, "SPL": 80.0 * (i % 2),
                        "PSC": 90.0, "Col": 25.0 * (i == 0), "AvgD": 2.0 + i,
                        "lat_avg": lat, "lat_max": lat, "disp_avg": lat / 4, "disp_max": lat / 2,
                    }  # fmt: skip
                    if m == "stream" and mode == "realistic":
                        row["updates"] = [[lat, lat / 4]] * 3  # per-update samples
                    rows.append(row)
    return rows


def test_write_figures_makes_pngs(tmp_path: Path) -> None:
    paths = write_figures(tmp_path, {"version": "0.1.0", "cells": []}, _rows())
    assert [p.name for p in paths] == ["radar.png", "staleness.png"]
    for p in paths:
        data = p.read_bytes()
        assert data.startswith(PNG) and len(data) > 20_000


def test_radar_normalisation() -> None:
    vals = radar_values(cells_from({"cells": []}, _rows()))
    norm, raw = vals[("vln", "stream", "idealized")]
    assert norm.shape == (6,) and np.all((norm >= 0) & (norm <= 1))
    assert raw[0] == 50.0 and raw[3] == 100.0 - 6.25  # SR and 100 − Col
    # AvgD of 3.5 over a run max of 3.5 → 1; NE 2.5 over max 2.5 inverted → 0.
    assert norm[4] == 1.0 and norm[5] == 0.0


def test_staleness_prefers_per_update_samples() -> None:
    s = staleness_samples(_rows())
    lat, disp, src = s[("vln", "stream")]
    assert src == "per update" and lat.size == 12 and np.allclose(disp, lat / 4)
    assert s[("vln", "wta")][2] == "per episode" and s[("vln", "wta")][0].size == 4
    assert ("pointnav", "pathfollower") not in s  # no guidance updates at all


def test_no_realistic_rows_gives_radar_only(tmp_path: Path) -> None:
    rows = [r for r in _rows() if r["mode"] == "idealized"]
    assert [p.name for p in write_figures(tmp_path, {"cells": []}, rows)] == ["radar.png"]
