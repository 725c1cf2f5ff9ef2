"""What a VLN episode's instruction and start view tell about where the target lies (no model).

.venv/bin/python docs/recipes/2026-12-18h/vln_task_info.py N OFFSET [SPLIT]

For N episodes (seeds OFFSET..): is the target in the start room; in view at the start (the
labels' sense: camera cone ±45°, < 5 m, line of sight); in line of sight within 5 m after a turn
on the spot; does the instruction state a direction, and does it match the first leg of the
geodesic path (the `head` label at the start); does the path pass a door; rooms in the scene.
"""

import json
import math
import sys

import numpy as np

from sparkd.models.reasoning import heading_word
from sparkd.sim.episodes import make_episode
from sparkd.sim.instructions import direction_class, stated_direction
from sparkd.train.data import _bearing, _line_of_sight, find_target

n, offset = int(sys.argv[1]), int(sys.argv[2])
split = sys.argv[3] if len(sys.argv) > 3 else "val"
rows = []
for seed in range(offset, offset + n):
    spec = make_episode("vln", split, seed)
    scene = spec.scene()
    tgt = find_target(spec, scene)
    pose = np.array(spec.start, float)
    xy = pose[:2]
    b = _bearing(pose, tgt.center)
    dist = float(tgt.distance_to(xy))
    stop = float(np.linalg.norm(tgt.center - xy)) - dist + 0.1
    los = _line_of_sight(scene, xy, np.asarray(tgt.center), stop)
    ref = np.asarray(spec.reference_path)
    k = min(
        len(ref) - 1,
        max(1, int(np.searchsorted(np.cumsum(np.r_[0, np.hypot(*np.diff(ref, axis=0).T)]), 1.5))),
    )
    path_b = _bearing(pose, ref[k])
    stated = stated_direction(spec.instruction or "")
    rows.append(
        {
            "seed": seed,
            "same_room": scene.room_at(xy) == tgt.room,
            "in_view": bool(abs(b) < math.pi / 4 and dist < 5.0 and los),
            "los_5m": bool(dist < 5.0 and los),
            "stated": stated,
            "stated_matches_path": stated is not None and stated == direction_class(path_b),
            "head_label": heading_word(path_b, False),
            "door_on_path": any(
                float(np.min(np.hypot(*(ref - np.array(d.center)).T))) < 0.5 for d in scene.doors
            ),
            "rooms": len(scene.rooms),
            "geodesic_m": spec.geodesic_m,
        }
    )
f = lambda key: 100.0 * np.mean([r[key] for r in rows])  # noqa: E731
st = [r for r in rows if r["stated"]]
print(f"{n} {split} VLN episodes from seed {offset}")
print(
    f"target in the start room {f('same_room'):.1f} %; in view at the start {f('in_view'):.1f} %;"
    f" in line of sight < 5 m (after turning on the spot) {f('los_5m'):.1f} %"
)
print(
    f"instruction states a direction {100 * len(st) / n:.1f} %; of those it matches the path's"
    f" first 1.5 m {100 * np.mean([r['stated_matches_path'] for r in st]):.1f} %"
)
print(
    f"path passes a door {f('door_on_path'):.1f} %; rooms per scene median"
    f" {np.median([r['rooms'] for r in rows]):.0f}; geodesic median {np.median([r['geodesic_m'] for r in rows]):.1f} m"
)
print(json.dumps(rows[:3]))
