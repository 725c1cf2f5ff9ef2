"""Benchmark figures (matplotlib, Agg): the paper's four-panel radar chart and staleness histograms.

`write_figures(out_dir, summary, rows)` writes `radar.png` (VLN / PointNav × Idealized /
Realistic; axes SR, SPL, PSC, 100 − Col, AvgD and NE, one polygon per method, raw values
annotated) and `staleness.png` (per-update latency and pedestrian displacement per method, from the
rows' `updates` samples when present, else from the per-episode averages). Figures are built on
`matplotlib.figure.Figure` with the Agg canvas, never through pyplot's global figure registry, so
this is safe in worker processes and tests. Top-down trajectory pictures live in `plots.py`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sparkd.bench.report import METHOD_ORDER, cells_from

PANELS = (
    ("vln", "idealized", "(a) VLN · Idealized"),
    ("vln", "realistic", "(b) VLN · Realistic"),
    ("pointnav", "idealized", "(c) PointNav · Idealized"),
    ("pointnav", "realistic", "(d) PointNav · Realistic"),
)
# (label, metric, transform to the drawn value before normalisation)
AXES = ("SR", "SPL", "PSC", "100−Col", "AvgD", "NE⁻¹")
COLORS = {
    "stream": "#466EB4",
    "wta": "#E6A000",
    "meanpool": "#9467BD",
    "single": "#2CA02C",
    "s1": "#17BECF",
    "s1_random": "#9EDAE5",
    "s1_direct": "#AEC7E8",
    "pathfollower": "#7F7F7F",
    "orca": "#BCBD22",
    "expert": "#8C564B",
}


def _val(cell: Mapping[str, Any], key: str) -> float:
    v = cell.get(key)
    return math.nan if v is None else float(v)


def radar_values(
    cells: Mapping[tuple[str, str, str], Mapping[str, Any]],
) -> dict[tuple[str, str, str], tuple[np.ndarray, list[float]]]:
    """Per cell: (normalised axis values in [0, 1] (6,), raw values (6,)).

    SR, SPL, PSC and 100 − Col are percentages → /100; AvgD is scaled by the largest AvgD of the
    run and NE inverted as 1 − NE / largest NE, so the scales are shared by all four panels.
    """
    avgd_max = max([_val(c, "AvgD") for c in cells.values() if _val(c, "AvgD") > 0] or [1.0])
    ne_max = max([_val(c, "NE") for c in cells.values() if _val(c, "NE") > 0] or [1.0])
    out = {}
    for key, c in cells.items():
        raw = [
            _val(c, "SR"),
            _val(c, "SPL"),
            _val(c, "PSC"),
            100.0 - _val(c, "Col"),
            _val(c, "AvgD"),
            _val(c, "NE"),
        ]
        norm = np.array(
            [raw[0] / 100, raw[1] / 100, raw[2] / 100, raw[3] / 100, raw[4] / avgd_max,
             1.0 - raw[5] / ne_max]
        )  # fmt: skip
        out[key] = (np.clip(np.nan_to_num(norm, nan=0.0), 0.0, 1.0), raw)
    return out


def _ordered(methods: set[str]) -> list[str]:
    return [m for m in METHOD_ORDER if m in methods] + sorted(methods - set(METHOD_ORDER))


def radar_figure(cells: Mapping[tuple[str, str, str], Mapping[str, Any]], path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    values = radar_values(cells)
    fig = Figure(figsize=(12, 11), dpi=110)
    FigureCanvasAgg(fig)
    angles = np.linspace(0, 2 * np.pi, len(AXES), endpoint=False)  # (6,)
    closed = np.append(angles, angles[0])
    for i, (task, mode, title) in enumerate(PANELS):
        ax = fig.add_subplot(2, 2, i + 1, projection="polar")
        ax.set_title(title, pad=18, fontsize=12, fontweight="bold")
        ax.set_xticks(angles, AXES)
        ax.set_ylim(0, 1.05)
        ax.set_yticks([0.25, 0.5, 0.75, 1.0], ["", "", "", ""])
        methods = _ordered({m for (t, m, md) in cells if t == task and md == mode})
        if not methods:
            ax.text(0, 0, "not in this run", ha="center", va="center", color="gray")
            continue
        for m in methods:
            norm, raw = values[(task, m, mode)]
            color = COLORS.get(m, "#333333")
            ax.plot(closed, np.append(norm, norm[0]), color=color, lw=1.8, label=m)
            ax.fill(closed, np.append(norm, norm[0]), color=color, alpha=0.10)
            for a, r, v in zip(angles, norm, raw, strict=True):
                if math.isfinite(v):
                    ax.annotate(f"{v:.1f}", (a, r), fontsize=6.5, color=color,
                                xytext=(2, 2), textcoords="offset points")  # fmt: skip
        ax.legend(loc="upper right", bbox_to_anchor=(1.28, 1.12), fontsize=8, frameon=False)
    fig.suptitle(
        "sparkd benchmark: larger polygon = better (AvgD scaled by run max, NE inverted)",
        fontsize=11,
    )
    fig.savefig(path)
    return path


def staleness_samples(
    rows: Sequence[Mapping[str, Any]],
) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray, str]]:
    """(task, method) → (latencies (K,), displacements (K,), source) over the realistic rows.

    Source is "per update" when rows carry `updates` ([[lat_s, disp_m], ...]), else "per episode"
    (each episode's lat_avg / disp_avg). Methods with no non-zero sample are left out.
    """
    acc: dict[tuple[str, str], tuple[list[float], list[float], set[str]]] = {}
    for r in rows:
        if r.get("mode") != "realistic":
            continue
        lat, disp, src = acc.setdefault((str(r["task"]), str(r["method"])), ([], [], set()))
        ups = r.get("updates")
        if ups:
            arr = np.asarray(ups, dtype=np.float64).reshape(-1, 2)  # (K, 2)
            lat += arr[:, 0].tolist()
            disp += arr[:, 1].tolist()
            src.add("per update")
        elif r.get("lat_avg") is not None:
            lat.append(float(r["lat_avg"]))
            disp.append(float(r.get("disp_avg") or 0.0))
            src.add("per episode")
    out = {}
    for key, (lat, disp, src) in acc.items():
        la, da = np.asarray(lat), np.asarray(disp)
        if la.size and np.any(la > 0):
            out[key] = (la, da, " + ".join(sorted(src)))
    return out


def staleness_figure(rows: Sequence[Mapping[str, Any]], path: Path) -> Path | None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    samples = staleness_samples(rows)
    if not samples:
        return None
    tasks = [t for t in ("vln", "pointnav") if any(k[0] == t for k in samples)]
    fig = Figure(figsize=(11, 3.6 * len(tasks)), dpi=110)
    FigureCanvasAgg(fig)
    for i, task in enumerate(tasks):
        methods = _ordered({m for t, m in samples if t == task})
        for j, (idx, name, unit) in enumerate(((0, "latency", "s"), (1, "displacement", "m"))):
            ax = fig.add_subplot(len(tasks), 2, 2 * i + j + 1)
            top = max(float(samples[(task, m)][idx].max()) for m in methods)
            bins = np.linspace(0.0, max(top, 1e-6) * 1.05, 31)
            for m in methods:
                x = samples[(task, m)][idx]
                ax.hist(x, bins=bins, histtype="step", lw=1.6, color=COLORS.get(m, "#333"),
                        label=f"{m} (avg {x.mean():.3f}, max {x.max():.3f}, n={x.size})")  # fmt: skip
            src = ", ".join(sorted({samples[(task, m)][2] for m in methods}))
            ax.set_title(f"{task} · realistic: {name} ({src})", fontsize=10)
            ax.set_xlabel(f"{name} ({unit})")
            ax.set_ylabel("count")
            ax.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    return path


def write_figures(
    out_dir: Path, summary: Mapping[str, Any], rows: Sequence[Mapping[str, Any]]
) -> list[Path]:
    """Write the radar chart and the staleness histograms into `out_dir`; returns the PNGs written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    cells = cells_from(summary, rows)
    written = []
    if cells:
        written.append(radar_figure(cells, out_dir / "radar.png"))
    hist = staleness_figure(rows, out_dir / "staleness.png")
    if hist is not None:
        written.append(hist)
    return written
