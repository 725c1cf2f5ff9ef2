"""The privileged map of `pn_privmap.py` / `privmap_timeouts.py` (diagnostics only): an `EgoMap`
whose kept layer starts with the scene's true walls and furniture. Set `scene_now[:] = [scene]`
before each episode."""

from typing import Any

import numpy as np

from sparkd.models.egomap import EgoMap

scene_now: list[Any] = []


class PaintedMap(EgoMap):
    def reset(self, start_xy: np.ndarray, goal_xy: np.ndarray) -> None:
        super().reset(start_xy, goal_xy)
        sc = scene_now[0]
        ys, xs = np.asarray(sc.occupancy).nonzero()
        pts = np.asarray(sc.origin) + (np.stack([xs, ys], 1) + 0.5) * float(sc.resolution)
        self._add(pts, 3.0, self._kept)
