"""python docs/recipes/2026-12-21d/identity_stop.py N OFFSET OUT [SPLIT]

The seek front-end (`vln_eval.py seek`) with a stop that asks for the object's identity over the
approach, not one sure frame: while the robot has a target estimate, every frame in which the
estimate lies in the camera's view (|bearing| < 40°) within VIEW_M is a view of it, and the
detector's P(visible) on that frame is kept. Within ARRIVE_M of the estimate the robot stops only
if, besides the sure detection of the last RECENT_S (the shipped rule), the mean P(visible) of the
last LAST views is at least MEAN_P over at least MIN_VIEWS views. With fewer views it waits up to
WAIT_S after arriving; otherwise the estimate is refuted, as now. A look-alike (a teal desk for the
teal cabinet) is sure in one frame of ten; the target in most. Constants fixed before the run.
A val diagnostic, not shipped.
"""

import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import torch

import sparkd.models.seeker as sk
from sparkd.models.bridge import LatentBridge
from sparkd.models.checkpoint import asset_dir
from sparkd.models.detector import TargetDetector
from sparkd.models.planner import FlowPlanner
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_vln

VIEW_DEG, VIEW_M = 40.0, 3.5
LAST, MIN_VIEWS, MEAN_P, WAIT_S = 10, 5, 0.6, 1.0


class IdentitySeeker(sk.Seeker):
    def __init__(self, *a, **kw) -> None:  # type: ignore[no-untyped-def]
        super().__init__(*a, **kw)
        self.views: list[float] = []
        self.view_est: np.ndarray | None = None
        self.arrived: float | None = None
        self.gated = 0  # stops the identity rule refused

    def _decide(self, pose, depth, t) -> None:  # type: ignore[no-untyped-def]
        ev = self.evidence
        xy, score = ev.best()
        est = self.est
        if est is not None and ev.at(est) >= sk.GO and (
            float(np.hypot(*(xy - est))) <= sk.MOVE_M or score < ev.at(est) + sk.MOVE_GAIN
        ):
            xy, score = est, ev.at(est)
        if score >= sk.GO:
            if self.route is None:
                self.route = sk.EgoMap(sk.EgoMapConfig())
                self.route.reset(pose[:2], xy)
            elif est is not None and float(np.hypot(*(xy - est))) > 1e-6:
                self.route.set_goal(xy)
            self.est = est = xy
        elif self.route is not None:
            self.est = est = self.route = None
        if est is None or self.view_est is None or float(np.hypot(*(est - self.view_est))) > sk.MOVE_M:
            self.views, self.view_est, self.arrived = [], est, None  # a new object to judge
        if est is not None:
            v = est - pose[:2]
            b = math.atan2(v[1], v[0]) - float(pose[2])
            b = (b + math.pi) % (2 * math.pi) - math.pi
            if abs(b) < math.radians(VIEW_DEG) and float(np.hypot(*v)) < VIEW_M:
                self.views.append(self.seen[0])
        if self.route is not None and est is not None:
            self.route.update(depth, pose, t)
            if float(np.hypot(*(pose[:2] - est))) < sk.ARRIVE_M:
                self.arrived = t if self.arrived is None else self.arrived
                last = self.views[-LAST:]
                enough = len(last) >= MIN_VIEWS
                sure = t - self.last_sure <= sk.RECENT_S
                if sure and enough and float(np.mean(last)) >= MEAN_P:
                    self.stop = True
                    return
                if (not enough) and t - self.arrived <= WAIT_S:
                    pass  # look a little longer before judging
                else:
                    if sure:
                        self.gated += 1
                    ev.refute(est)
                    self.refuted += 1
                    self.est = est = self.route = None
                    self.views, self.view_est, self.arrived = [], None, None
            else:
                self.arrived = None
        if self.route is None or est is None:
            wp = self.explorer.waypoint(pose, self.head)
        elif float(np.hypot(*(pose[:2] - est))) < sk.DIRECT_M:
            wp = est
        else:
            wp = self.route.waypoint(pose)
        self.wp = np.asarray(wp, np.float64)


if __name__ == "__main__":
    torch.set_num_threads(1)
    n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
    split = sys.argv[4] if len(sys.argv) > 4 else "val"
    sk.Seeker = IdentitySeeker  # run_vln makes its seeker from this module attribute
    reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
    bridge, det = LatentBridge.load(str(asset_dir("bridge_label"))), TargetDetector.load()
    rows: dict[str, list] = {}
    t0 = time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        r, _ = run_vln(spec, reasoner, bridge, planner, detector=det)
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 2), r.end_reason]
        print(episode_line(off + i, r), f"({time.monotonic() - t0:.0f} s)", flush=True)
        meta = dict(mode="stream, front_end seek, identity stop", split=split, view_deg=VIEW_DEG, view_m=VIEW_M,
                    last=LAST, min_views=MIN_VIEWS, mean_p=MEAN_P, wait_s=WAIT_S, eval_s=round(time.monotonic() - t0, 1),
                    columns=["success", "collision", "NE (m)", "end_reason"])  # fmt: skip
        out.write_text(json.dumps(dict(**meta, rows=rows)))
    s = np.array([v[0] for v in rows.values()], float)
    print(f"identity stop: SR {100 * s.mean():.1f} over {len(s)}")
