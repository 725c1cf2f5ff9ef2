"""`report.md`: the benchmark's results in tables shaped like the paper's, and its claims tested.

Tables: VLN and PointNav (Idealized and Realistic blocks; SR/SPL with 95 % bootstrap CIs;
privileged oracles marked †), the transfer ablation (wta vs stream) and the bridge ablation
(meanpool vs stream) in the Realistic mode, and the runtime/staleness profile. Each is followed by
the paper's own numbers from `paper_tables.json`, labelled as not comparable (another world, model
and GPU). The claims section restates the paper's claims as paired comparisons on the episodes this
run shares between cells and says, from the paired bootstrap CI, whether each one holds here.
Methods or cells absent from the run are left out. Pure function of (summary, rows): no clock.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sparkd.bench.metrics import aggregate, bootstrap_ci

try:
    from sparkd.bench.metrics import paired_bootstrap_diff
except ImportError:  # pragma: no cover - older metrics module
    paired_bootstrap_diff = None  # type: ignore[assignment]

log = logging.getLogger(__name__)

METHOD_ORDER = (
    "stream",
    "wta",
    "meanpool",
    "single",
    "s1",
    "s1_random",
    "s1_direct",
    "pathfollower",
    "orca",
    "expert",
)
METHOD_LABEL = {
    "stream": "stream (SPARK-VLN, token-wise streaming)",
    "wta": "wta (Wait-then-Act)",
    "meanpool": "meanpool (Mean-Pool bridge)",
    "single": "single (reason-then-act)",
    "s1": "s1 (flow planner, point goal along its own-map route, stall recovery)",
    "s1_random": "s1_random (s1 ablation: random candidate, no critic)",
    "s1_direct": "s1_direct (s1 ablation: goal point straight, no map)",
    "pathfollower": "pathfollower † (oracle)",
    "orca": "orca † (oracle)",
    "expert": "expert † (oracle)",
}
PRIVILEGED = frozenset({"pathfollower", "orca", "expert"})
MODE_TITLE = {
    "idealized": "Idealized Dynamic Environment (world frozen while models compute)",
    "realistic": "Realistic Dynamic Environment (world moves while models compute)",
}
TABLE_KEYS = ("SR", "NE", "SPL", "PSC", "Col", "AvgD")
RUNTIME_KEYS = ("lat_avg", "lat_max", "disp_avg", "disp_max")
Key = tuple[str, str, str]  # (task, method, mode)

PAPER_LABEL = "paper (their world: Isaac scenes, VILA-8B, RTX 4090) — not comparable"
REPO_ROOT = Path(__file__).resolve().parents[2]
# The shared reference copy first; the one shipped in configs/bench/ works from a fresh clone.
PAPER_TABLES = (
    REPO_ROOT.parent / "shared" / "reference" / "paper_tables.json",
    REPO_ROOT / "configs" / "bench" / "paper_tables.json",
)
# Our method → the paper's row naming the same system.
PAPER_MAIN_NAME = {
    "vln": {"stream": "SPARK-VLN"},
    "pointnav": {"s1": "Ours-S1", "pathfollower": "PathFollower (oracle)", "orca": "ORCA (oracle)"},
}
PAPER_RUNTIME_NAME = {"stream": "SPARK-VLN (Stream)", "wta": "SPARK-VLN (W-t-A)"}


def load_paper_tables(path: Path | None = None) -> dict[str, Any] | None:
    """The paper's numbers: `path` if given (must exist), else the first known copy, else None."""
    if path is not None:
        if not Path(path).is_file():
            raise FileNotFoundError(f"paper tables {str(path)!r} do not exist")
        candidates: Sequence[Path] = (Path(path),)
    else:
        candidates = PAPER_TABLES
    for p in candidates:
        if p.is_file():
            try:
                return dict(json.loads(p.read_text(encoding="utf-8")))
            except json.JSONDecodeError as exc:
                raise ValueError(f"paper tables {str(p)!r} are not valid JSON: {exc}") from None
    log.warning("paper_tables.json not found in %s", [str(p) for p in candidates])
    return None


def paper_main(paper: Mapping[str, Any] | None, task: str, names: bool = False) -> dict:
    """{mode: {row: metrics}}: every paper row (`names`) or only rows we have a method for."""
    table = dict((paper or {}).get(task, {}))
    if names:
        return table
    back = {v: k for k, v in PAPER_MAIN_NAME.get(task, {}).items()}
    return {md: {back[n]: v for n, v in rows.items() if n in back} for md, rows in table.items()}


def paper_ablation(paper: Mapping[str, Any] | None) -> dict:
    return dict((paper or {}).get("ablation_realistic", {}))


def paper_runtime(paper: Mapping[str, Any] | None, names: bool = False) -> dict:
    table = dict((paper or {}).get("runtime_profile", {}))
    if names:
        return table
    return {m: table[n] for m, n in PAPER_RUNTIME_NAME.items() if n in table}


def _f(x: Any) -> float:
    return float("nan") if x is None else float(x)


def _ordered(methods: set[str]) -> list[str]:
    return [m for m in METHOD_ORDER if m in methods] + sorted(methods - set(METHOD_ORDER))


def _nd(key: str) -> int:
    """Decimals per metric, as the paper prints them."""
    return 1 if key in ("PSC", "Col") else 3 if key in RUNTIME_KEYS else 2


def _fmt(x: Any, nd: int = 2) -> str:
    return "–" if x is None or not math.isfinite(float(x)) else f"{float(x):.{nd}f}"


def _fmt_ci(x: Any, ci: Sequence[Any] | None, nd: int = 2) -> str:
    if ci is None or len(ci) != 2 or ci[0] is None or not math.isfinite(_f(ci[0])):
        return _fmt(x, nd)
    return f"{_fmt(x, nd)} [{_fmt(ci[0], 1)}, {_fmt(ci[1], 1)}]"


def _table(headers: Sequence[str], body: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    return lines + ["| " + " | ".join(r) + " |" for r in body]


# ---------------------------------------------------------------- data: cells and episodes


def episodes_by_cell(rows: Sequence[Mapping[str, Any]]) -> dict[Key, dict[str, dict[str, Any]]]:
    """(task, method, mode) → {episode key → row}; a later row for the same episode wins."""
    out: dict[Key, dict[str, dict[str, Any]]] = {}
    for r in rows:
        key = (str(r.get("task")), str(r.get("method")), str(r.get("mode")))
        ep = str(r.get("episode_id", r.get("seed")))
        out.setdefault(key, {})[ep] = dict(r)
    return out


def cells_from(summary: Mapping[str, Any], rows: Sequence[Mapping[str, Any]]) -> dict[Key, dict]:
    """Summary cells as given, plus cells recomputed from rows for any the summary lacks."""
    cells: dict[Key, dict[str, Any]] = {}
    for c in summary.get("cells", []):
        cells[(c["task"], c["method"], c["mode"])] = dict(c)
    for key, eps in episodes_by_cell(rows).items():
        if key in cells or not eps:
            continue
        vals = [
            {k: _f(v) if k in TABLE_KEYS + RUNTIME_KEYS else v for k, v in r.items()}
            for r in eps.values()
        ]
        agg = aggregate(vals)
        first = next(iter(eps.values()))
        cells[key] = {
            "task": key[0], "method": key[1], "mode": key[2],
            "latency": first.get("latency", "zero" if key[2] == "idealized" else "?"),
            "episodes": len(eps),
            **{k: agg[k] for k in TABLE_KEYS + RUNTIME_KEYS},
            "ci95": {k: list(bootstrap_ci([_f(r.get(k)) for r in eps.values()]))
                     for k in ("SR", "SPL")},
        }  # fmt: skip
    return cells


# ---------------------------------------------------------------- paired statistics


def _paired_diff(a: Sequence[float], b: Sequence[float], n: int = 2000) -> dict[str, float]:
    if paired_bootstrap_diff is not None:
        return paired_bootstrap_diff(a, b, n=n, seed=0)
    d = np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64)
    d = d[~np.isnan(d)]
    if d.size == 0:
        return {"diff": math.nan, "lo": math.nan, "hi": math.nan}
    means = d[np.random.default_rng(0).integers(0, d.size, size=(n, d.size))].mean(axis=1)
    lo, hi = np.quantile(means, [0.025, 0.975])
    return {"diff": float(d.mean()), "lo": float(lo), "hi": float(hi)}


def paired_bootstrap_ratio(
    a: Sequence[float], b: Sequence[float], n: int = 2000, seed: int = 0
) -> dict[str, float]:
    """mean(a) / mean(b) over shared episodes, with a paired percentile bootstrap 95 % CI."""
    xa, xb = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    ok = ~(np.isnan(xa) | np.isnan(xb))
    xa, xb = xa[ok], xb[ok]
    if xa.size == 0 or xb.mean() <= 0:
        return {"ratio": math.nan, "lo": math.nan, "hi": math.nan}
    idx = np.random.default_rng(seed).integers(0, xa.size, size=(n, xa.size))  # (n, N)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = xa[idx].mean(axis=1) / xb[idx].mean(axis=1)
    ratios = ratios[np.isfinite(ratios)]
    lo, hi = np.quantile(ratios, [0.025, 0.975]) if ratios.size else (math.nan, math.nan)
    return {"ratio": float(xa.mean() / xb.mean()), "lo": float(lo), "hi": float(hi)}


def _pairs(eps: dict[Key, dict[str, dict]], ka: Key, kb: Key, metric: str) -> tuple[list, list]:
    a, b = eps.get(ka, {}), eps.get(kb, {})
    common = sorted(set(a) & set(b))
    return [_f(a[e].get(metric)) for e in common], [_f(b[e].get(metric)) for e in common]


def _verdict(lo: float, hi: float, null: float, n: int) -> str:
    if n == 0 or not (math.isfinite(lo) and math.isfinite(hi)):
        return "not tested (no shared episodes, or nothing to measure)"
    if lo > null:
        return f"**holds** (95 % CI above {null:g})"
    if hi < null:
        return f"**does not hold** — reversed (95 % CI below {null:g})"
    return f"**does not hold** at 95 % (CI includes {null:g})"


def claims(eps: dict[Key, dict[str, dict]], paper: Mapping[str, Any] | None) -> list[dict]:
    """The paper's claims as paired tests on this run. Each: claim, n, estimate, lo, hi, verdict."""
    out: list[dict[str, Any]] = []
    pa = paper_ablation(paper)
    for metric in ("SR", "SPL"):
        for other, table, names in (
            ("wta", "transfer", ("Stream", "W-t-A")),
            ("meanpool", "bridge", ("Cross-Attn", "Mean-Pool")),
        ):
            ka, kb = ("vln", "stream", "realistic"), ("vln", other, "realistic")
            if ka not in eps or kb not in eps:
                continue
            a, b = _pairs(eps, ka, kb, metric)
            d = _paired_diff(a, b)
            p = pa.get(table, {})
            pv = (p[names[0]][metric] - p[names[1]][metric]) if names[0] in p else None
            out.append({"claim": f"VLN Realistic: stream − {other} {metric} > 0", "n": len(a),
                        "estimate": d["diff"], "lo": d["lo"], "hi": d["hi"], "paper": pv,
                        "verdict": _verdict(d["lo"], d["hi"], 0.0, len(a))})  # fmt: skip
    main = {t: paper_main(paper, t) for t in ("vln", "pointnav")}
    for task, method, _ in sorted(k for k in eps if k[2] == "idealized"):
        ki, kr = (task, method, "idealized"), (task, method, "realistic")
        if kr not in eps:
            continue
        a, b = _pairs(eps, ki, kr, "SR")
        d = _paired_diff(a, b)
        pm = main[task]
        pv = (pm["idealized"][method]["SR"] - pm["realistic"][method]["SR"]
              if method in pm.get("idealized", {}) and method in pm.get("realistic", {}) else None)  # fmt: skip
        out.append({"claim": f"{task}: {method} SR Idealized − Realistic > 0 (staleness hurts)",
                    "n": len(a), "estimate": d["diff"], "lo": d["lo"], "hi": d["hi"],
                    "paper": pv, "verdict": _verdict(d["lo"], d["hi"], 0.0, len(a))})  # fmt: skip
    rt = paper_runtime(paper)
    for metric in ("lat_avg", "disp_avg"):
        ka, kb = ("vln", "wta", "realistic"), ("vln", "stream", "realistic")
        if ka not in eps or kb not in eps:
            continue
        a, b = _pairs(eps, ka, kb, metric)
        r = paired_bootstrap_ratio(a, b)
        pv = rt["wta"][metric] / rt["stream"][metric] if "wta" in rt and "stream" in rt else None
        out.append({"claim": f"VLN Realistic: {metric} ratio wta / stream > 1", "n": len(a),
                    "estimate": r["ratio"], "lo": r["lo"], "hi": r["hi"], "paper": pv,
                    "ratio": True, "verdict": _verdict(r["lo"], r["hi"], 1.0, len(a))})  # fmt: skip
    return out + acceptance_claims(eps, paper)


def _threshold_verdict(
    est: float, lo: float, hi: float, threshold: float, above: bool, n: int
) -> str:
    """A claim `x ≥ threshold` (above) or `x ≤ threshold`: holds when the whole 95 % CI does."""
    if n == 0 or not all(math.isfinite(v) for v in (est, lo, hi)):
        return "not tested (no shared episodes, or nothing to measure)"
    side = "≥" if above else "≤"
    if (lo >= threshold) if above else (hi <= threshold):
        return f"**holds** (95 % CI {side} {threshold:g})"
    if (est >= threshold) if above else (est <= threshold):
        return f"**does not hold** at 95 % (estimate {side} {threshold:g}, CI crosses it)"
    return f"**does not hold** (estimate on the wrong side of {threshold:g})"


def _drop_pairs(eps: dict[Key, dict[str, dict]], a: str, b: str) -> tuple[list, list]:
    """Per-episode SR drops Idealized − Realistic of VLN methods a and b, on episodes all four
    cells share."""
    cells = [eps.get(("vln", m, md), {}) for m in (a, b) for md in ("idealized", "realistic")]
    common = sorted(set.intersection(*(set(c) for c in cells))) if all(cells) else []
    ai, ar, bi, br = cells
    da = [_f(ai[e].get("SR")) - _f(ar[e].get("SR")) for e in common]
    db = [_f(bi[e].get("SR")) - _f(br[e].get("SR")) for e in common]
    return da, db


def acceptance_claims(
    eps: dict[Key, dict[str, dict]], paper: Mapping[str, Any] | None = None
) -> list[dict]:
    """The benchmark issue's acceptance claims with their thresholds (docs/benchmark.md):
    stream − wta SR ≥ 5 points in Realistic with its CI above 0; stream's displacement per update
    ≤ 0.3× wta's; wta / stream latency per update ≥ 4×; `single` loses the most SR from Idealized
    to Realistic (its drop minus every other VLN method's drop, paired, above 0)."""
    out: list[dict[str, Any]] = []
    transfer = paper_ablation(paper).get("transfer", {})
    p_sr = (transfer["Stream"]["SR"] - transfer["W-t-A"]["SR"]
            if "Stream" in transfer and "W-t-A" in transfer else None)  # fmt: skip
    rt = paper_runtime(paper)
    p_rt = {m: rt["stream"][m] / rt["wta"][m] for m in ("lat_avg", "disp_avg")} if (
        "wta" in rt and "stream" in rt) else {}  # fmt: skip
    ks, kw = ("vln", "stream", "realistic"), ("vln", "wta", "realistic")
    if ks in eps and kw in eps:
        a, b = _pairs(eps, ks, kw, "SR")
        d = _paired_diff(a, b)
        ok = len(a) > 0 and math.isfinite(d["lo"]) and d["diff"] >= 5.0 and d["lo"] > 0.0
        verdict = (_verdict(d["lo"], d["hi"], 0.0, len(a)) if not ok
                   else "**holds** (≥ 5 points, 95 % CI above 0)")  # fmt: skip
        if not ok and len(a) and d["lo"] > 0.0:
            verdict = "**does not hold** (CI above 0 but the estimate is under 5 points)"
        out.append({"claim": "VLN Realistic: stream − wta SR ≥ 5 points, CI above 0", "n": len(a),
                    "estimate": d["diff"], "lo": d["lo"], "hi": d["hi"], "paper": p_sr,
                    "verdict": verdict})  # fmt: skip
        for metric, num, den, thr, above, text in (
            ("disp_avg", ks, kw, 0.3, False, "disp_avg stream / wta ≤ 0.3"),
            ("lat_avg", kw, ks, 4.0, True, "lat_avg wta / stream ≥ 4"),
        ):
            x, y = _pairs(eps, num, den, metric)
            r = paired_bootstrap_ratio(x, y)
            pv = p_rt.get(metric)
            pv = None if pv is None else (pv if num == ks else 1.0 / pv)
            out.append({"claim": f"VLN Realistic: {text}", "n": len(x), "estimate": r["ratio"],
                        "lo": r["lo"], "hi": r["hi"], "paper": pv, "ratio": True,
                        "verdict": _threshold_verdict(r["ratio"], r["lo"], r["hi"], thr, above,
                                                      len(x))})  # fmt: skip
    others = sorted(m for (t, m, md) in eps if t == "vln" and md == "idealized" and m != "single")
    if ("vln", "single", "idealized") in eps and ("vln", "single", "realistic") in eps:
        for m in others:
            a, b = _drop_pairs(eps, "single", m)
            if not a:
                continue
            d = _paired_diff(a, b)
            out.append({"claim": f"VLN: single's SR drop (Idealized − Realistic) > {m}'s",
                        "n": len(a), "estimate": d["diff"], "lo": d["lo"], "hi": d["hi"],
                        "paper": None, "verdict": _verdict(d["lo"], d["hi"], 0.0, len(a))})  # fmt: skip
    return out


# ---------------------------------------------------------------- markdown sections


def _header(summary: Mapping[str, Any], cells: dict[Key, dict], rows: Sequence[Mapping]) -> list:
    lat: dict[str, set[str]] = {}
    for (_, _, mode), c in cells.items():
        lat.setdefault(mode, set()).add(str(c.get("latency")))
    splits = {str(c["split"]) for c in cells.values() if c.get("split")} or {
        str(r["split"]) for r in rows if r.get("split")
    }
    seeds = [int(r["seed"]) for r in rows if r.get("seed") is not None]
    seed_txt = f"{min(seeds)}–{max(seeds)} ({len(set(seeds))} distinct)" if seeds else "–"
    if not seeds:
        ranges = [c["seeds"] for c in cells.values() if c.get("seeds")]
        seed_txt = f"{min(r[0] for r in ranges)}–{max(r[1] for r in ranges)}" if ranges else "–"
    n_eps = sorted({int(c.get("episodes", 0)) for c in cells.values()})
    return [
        "# sparkd benchmark report",
        "",
        f"* version: {summary.get('version', '?')}",
        f"* suite: {summary.get('suite') or '– (ad-hoc run)'}",
        f"* split: {', '.join(sorted(splits)) or '–'}; episode seeds: {seed_txt}",
        "* latency model per mode: "
        + ("; ".join(f"{m} = {', '.join(sorted(v))}" for m, v in sorted(lat.items())) or "–"),
        f"* episodes per cell: {', '.join(map(str, n_eps)) or '–'} "
        f"({len(rows)} episode rows; methods of a task share episode seeds, so comparisons are paired)",
        f"* date: {summary.get('date') or summary.get('created') or 'not recorded in summary.json'}",
        "",
        "SR, SPL, PSC, Col in %, NE and AvgD in m, Lat in s, Disp in m. `x [lo, hi]` = mean with "
        "95 % percentile bootstrap CI over episodes. † = privileged oracle (map and true pedestrian "
        "state; the paper's gray rows, not a competitor).",
        "",
    ]


def _main_rows(cells: dict[Key, dict], task: str, mode: str, keys: Sequence[str]) -> list:
    present = {m for (t, m, md) in cells if t == task and md == mode}
    body = []
    for m in _ordered(present):
        c = cells[(task, m, mode)]
        ci = c.get("ci95", {})
        label = METHOD_LABEL.get(m, m)
        if c.get("privileged", m in PRIVILEGED):
            label = f"*{label}*"
        vals = [_fmt_ci(c.get(k), ci.get(k)) if k in ("SR", "SPL") else
                _fmt(c.get(k), _nd(k)) for k in keys]  # fmt: skip
        body.append([label, str(c.get("latency", "?")), str(c.get("episodes", "?")), *vals])
    return body


def _paper_block(title: str, table: Mapping[str, Mapping[str, Any]], keys: Sequence[str]) -> list:
    if not table:
        return []
    body = [[name, *(_fmt(v.get(k), _nd(k)) for k in keys)] for name, v in table.items()]
    return ["", f"<sub>{title} — {PAPER_LABEL}</sub>", "", *_table(["paper method", *keys], body)]


def _main_section(cells: dict[Key, dict], task: str, paper: Mapping | None) -> list:
    if not any(t == task for t, _, _ in cells):
        return []
    title = "VLN" if task == "vln" else "PointNav (point-goal social navigation)"
    keys = TABLE_KEYS if task == "vln" else ("SR", "NE", "SPL", "PSC", "Col", "AvgD")
    out = [f"## {title}", ""]
    pm = paper_main(paper, task, names=True)
    for mode in ("idealized", "realistic"):
        body = _main_rows(cells, task, mode, keys)
        if not body:
            continue
        out += [f"### {MODE_TITLE[mode]}", ""]
        out += _table(["method", "latency", "N", *keys], body)
        out += _paper_block(f"{title}, {mode}", pm.get(mode, {}), keys)
        out.append("")
    return out


def _ablation_section(cells, eps, name: str, other: str, paper: Mapping | None) -> list:
    ka, kb = ("vln", "stream", "realistic"), ("vln", other, "realistic")
    if ka not in cells or kb not in cells:
        return []
    title = {"wta": "Knowledge-transfer ablation (Realistic, VLN): wta vs stream",
             "meanpool": "Bridge ablation (Realistic, VLN): meanpool vs stream (cross-attention)"}[other]  # fmt: skip
    body = _main_rows({k: cells[k] for k in (kb, ka)}, "vln", "realistic", TABLE_KEYS)
    delta = ["Δ stream − " + other, "", ""]
    for k in TABLE_KEYS:
        a, b = _pairs(eps, ka, kb, k)
        d = _paired_diff(a, b)
        delta.append(f"{_fmt(d['diff'])} [{_fmt(d['lo'])}, {_fmt(d['hi'])}]" if a else "–")
    out = [f"## {title}", "", *_table(["method", "latency", "N", *TABLE_KEYS], [*body, delta])]
    out += ["", "Δ row: paired mean difference over shared episodes with paired bootstrap 95 % CI."]
    out += _paper_block(title, paper_ablation(paper).get(name, {}), TABLE_KEYS)
    return [*out, ""]


def _runtime_section(cells: dict[Key, dict], paper: Mapping | None) -> list:
    modes = {md for _, _, md in cells}
    mode = "realistic" if "realistic" in modes else "idealized"
    body = []
    for task in ("vln", "pointnav"):
        for m in _ordered({mm for (t, mm, md) in cells if t == task and md == mode}):
            c = cells[(task, m, mode)]
            body.append([task, METHOD_LABEL.get(m, m), str(c.get("latency", "?")),
                         *(_fmt(c.get(k), 3) for k in RUNTIME_KEYS)])  # fmt: skip
    if not body:
        return []
    out = [f"## Runtime and staleness profile ({mode})", ""]
    out += _table(["task", "method", "latency", "Lat avg", "Lat max", "Disp avg", "Disp max"], body)
    out += ["", "Lat = observation → guidance latency per guidance update; Disp = pedestrian "
            "displacement during it. Avg is the mean of per-episode means; Max the worst update. "
            "0 means the method had no guidance updates (oracles) or the latency model is `zero`."]  # fmt: skip
    rt = paper_runtime(paper, names=True)
    out += _paper_block("Runtime profile", rt, RUNTIME_KEYS)
    return [*out, ""]


def _claims_section(found: list[dict]) -> list:
    out = ["## Claims tested on this run", ""]
    if not found:
        return [*out, "No pair of cells needed for a claim is in this run.", ""]
    body = []
    for c in found:
        nd = 2
        est = f"{_fmt(c['estimate'], nd)}{'×' if c.get('ratio') else ''}"
        ci = f"[{_fmt(c['lo'], nd)}, {_fmt(c['hi'], nd)}]"
        paper = "–" if c["paper"] is None else f"{c['paper']:.2f}{'×' if c.get('ratio') else ''}"
        body.append([c["claim"], str(c["n"]), est, ci, paper, c["verdict"]])
    out += _table(["claim", "paired episodes", "this run", "95 % CI", "paper", "verdict"], body)
    out += ["", "A claim holds only when its paired bootstrap 95 % CI excludes the null (0 for a "
            "difference, 1 for a ratio) or, for a claim with a threshold (≥ 5 points, ≤ 0.3×, "
            "≥ 4×), when the whole CI is on the claimed side of it; the paper column is the same "
            f"quantity from the paper's tables ({PAPER_LABEL})."]  # fmt: skip
    return [*out, ""]


def render_report(
    summary: Mapping[str, Any], rows: Sequence[Mapping[str, Any]], paper: Mapping[str, Any] | None
) -> str:
    cells = cells_from(summary, rows)
    eps = episodes_by_cell(rows)
    lines = _header(summary, cells, rows)
    lines += _main_section(cells, "vln", paper)
    lines += _main_section(cells, "pointnav", paper)
    lines += _ablation_section(cells, eps, "transfer", "wta", paper)
    lines += _ablation_section(cells, eps, "bridge", "meanpool", paper)
    lines += _runtime_section(cells, paper)
    lines += _claims_section(claims(eps, paper))
    if paper is None:
        lines += [
            "_The paper's tables (paper_tables.json) were not found; no paper numbers shown._"
        ]
    return "\n".join(lines).rstrip() + "\n"


def write_report(
    out_dir: Path,
    summary: dict[str, Any],
    rows: list[dict[str, Any]],
    paper_tables_path: Path | None = None,
) -> Path:
    """Write `out_dir/report.md` from summary.json and results.jsonl rows; returns its path."""
    paper = load_paper_tables(paper_tables_path)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "report.md"
    path.write_text(render_report(summary, rows, paper), encoding="utf-8")
    return path
