"""python docs/recipes/2026-12-15/pn_diag.py N OFFSET OUTDIR [SPLIT] [FIELD=VALUE ...]

s1 (own-map route, critic veto, in-process `run_pointnav`, idealized; by default as shipped
before 2026-12-15: no people fallback, no stall recovery) on VAL episodes, recording per plan
the pose and the privileged geodesic to the goal. Prints one JSON line per episode (outcome,
best geodesic and when, path length, route searches / unreachable, stuck time, budget) and
writes them to OUTDIR/diag_OFFSET.json; for every failed episode OUTDIR/ep_<i>.png: the scene,
the robot's own map at the end (kept layer blue, fading layer orange), the executed path
coloured by time, the pedestrians at the end (red x) and the last route (magenta).
FIELD=VALUE: `EgoMapConfig` fields (floats; people_fallback=1). Env: ONLY=i,j,... (just these
episodes, all plotted); RECOVER=W,P,H,V,C (the stall recovery, `RecoveryConfig` fields in
order). Diagnostics only.
"""

import json
import sys
from pathlib import Path

import numpy as np
import torch

import sparkd.train.evaluate as ev
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes

torch.set_num_threads(1)
n, off, outdir = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
rest = sys.argv[4:]
split = rest.pop(0) if rest and "=" not in rest[0] else "val"
kw = {k: (v == "1" if k == "people_fallback" else float(v))
      for k, v in (a.split("=", 1) for a in rest)}  # fmt: skip
kw.setdefault("people_fallback", False)  # the map before this session (the logged baseline)
cfg = EgoMapConfig(**kw)
outdir.mkdir(parents=True, exist_ok=True)
maps: list[EgoMap] = []


class RecordingMap(EgoMap):
    def __init__(self, cfg: EgoMapConfig | None = None) -> None:
        super().__init__(cfg)
        maps.append(self)
        self.wps: list[list[float]] = []

    def waypoint(self, pose: np.ndarray) -> np.ndarray:
        wp = super().waypoint(pose)
        self.wps.append([float(wp[0]), float(wp[1])])
        return wp


ev.EgoMap = RecordingMap  # type: ignore[misc]
planner = FlowPlanner.load()
specs = make_episodes("pointnav", split, n, seed_offset=off)
rec_env = __import__("os").environ.get("RECOVER")  # W,P,H,V,C (RecoveryConfig fields in order)
recovery = RecoveryConfig(*[float(v) for v in rec_env.split(",")]) if rec_env else None
only = {int(x) for x in __import__("os").environ.get("ONLY", "").split(",") if x}
rows = []
for i, spec in enumerate(specs):
    if only and off + i not in only:
        continue
    series: list[list[float]] = []
    worlds = []

    def hook(world, obs, res, tick):  # type: ignore[no-untyped-def]
        if not worlds:
            worlds.append(world)
        p = world.pose
        series.append([world.time, float(p[0]), float(p[1]), float(p[2]),
                       world.geodesic_from(p[:2])])  # fmt: skip
        return None

    r = ev.run_pointnav(spec, planner, route=cfg, on_plan=hook, recovery=recovery)
    em, world = maps[-1], worlds[0]
    s = np.asarray(series)
    g0 = float(spec.geodesic_m)
    best = float(s[:, 4].min())
    t_best = float(s[int(s[:, 4].argmin()), 0])
    tr = world.trace()
    path_len = float(np.hypot(*np.diff(tr.robot_xy, axis=0).T).sum())
    row = dict(i=off + i, success=r.success, collision=r.collision, end=r.end_reason,
               geo0=round(g0, 2), geo_end=round(r.geodesic_end, 2), geo_best=round(best, 2),
               t_best=round(t_best, 1), t_end=round(float(world.time), 1),
               path=round(path_len, 1), replans=em.replans, unreachable=em.unreachable,
               stuck_s=r.stuck_s, budget_s=round(world.max_steps * world.dt, 1))  # fmt: skip
    rows.append(row)
    print(json.dumps(row), flush=True)
    if not r.success or only:
        from sparkd.bench.plots import _pyplot

        plt = _pyplot()
        sc = world.scene
        h, w = sc.occupancy.shape
        ox, oy, res = float(sc.origin[0]), float(sc.origin[1]), float(sc.resolution)
        fig, ax = plt.subplots(figsize=(7, 7 * h / max(w, 1) + 0.6), dpi=100)
        ax.imshow(~sc.occupancy, cmap="gray", origin="lower",
                  extent=(ox, ox + w * res, oy, oy + h * res), vmin=-0.6, vmax=1.0)  # fmt: skip
        kh, kw = em.kept.shape
        eo, er = em._origin, em.cfg.resolution
        over = np.zeros((kh, kw, 4))
        over[em.kept] = (0, 0.3, 1, 0.6)
        over[em.fading & ~em.kept] = (1, 0.5, 0, 0.6)
        ax.imshow(over, origin="lower", extent=(eo[0], eo[0] + kw * er, eo[1], eo[1] + kh * er))
        for o in sc.objects:
            ax.text(o.center[0], o.center[1], o.name, fontsize=5, ha="center")
        xy = tr.robot_xy
        ax.scatter(xy[:, 0], xy[:, 1], c=np.arange(len(xy)), cmap="viridis", s=3)
        if tr.ped_xy.size:
            ax.scatter(tr.ped_xy[-1, :, 0], tr.ped_xy[-1, :, 1], c="red", s=25, marker="x")
        route = em.route(xy[-1])
        if route is not None:
            ax.plot(route[:, 0], route[:, 1], "m-", lw=1)
        ax.plot(*spec.goal, "rv", ms=10)
        ax.set_xlim(ox, ox + w * res)
        ax.set_ylim(oy, oy + h * res)
        ax.set_title(f"{off + i} {r.end_reason} geo0 {g0:.1f} best {best:.1f}@{t_best:.0f}s "
                     f"end {r.geodesic_end:.1f} path {path_len:.0f}", fontsize=8)  # fmt: skip
        fig.savefig(outdir / f"ep_{off + i}.png", bbox_inches="tight")
        plt.close(fig)
(outdir / f"diag_{off}.json").write_text(json.dumps(rows, indent=1))
