"""python docs/recipes/2026-12-21/label_agreement.py OUT.json [MIN_PX]

From `pixel_seek.py`'s per-plan log (`states`): how the reasoning labels' geometric "target
visible" agrees with the camera's pixels on the visited states, and why they disagree.
"""

import json
import sys

import numpy as np

with open(sys.argv[1]) as fh:
    d = json.load(fh)
min_px = int(sys.argv[2]) if len(sys.argv) > 2 else 6
s = np.array(d["states"], dtype=np.float64)
px, geo, dist, bdeg, los = s[:, 1], s[:, 2] > 0, s[:, 3], s[:, 4], s[:, 5] > 0
pv = px >= min_px
n = len(s)
print(f"{n} plans of {len(np.unique(s[:, 0]))} episodes ({d['percept']} run); pixel-visible (>= {min_px} px) "
      f"{pv.mean():.3f}, geometric-visible {geo.mean():.3f}")  # fmt: skip
print(
    f"both {np.mean(pv & geo):.3f}; geometric only {np.mean(geo & ~pv):.3f}; pixels only {np.mean(pv & ~geo):.3f}"
)
g_only = geo & ~pv
print(
    f"  geometric says visible, < {min_px} px: {int(g_only.sum())} plans, of them 0 px {int((g_only & (px == 0)).sum())}"
)
p_only = pv & ~geo
for name, m in (
    ("farther than 5 m", p_only & (dist >= 5.0)),
    ("centre outside the ±45° cone (< 5 m)", p_only & (dist < 5.0) & (bdeg >= 45.0)),
    ("grid line of sight blocked (< 5 m, in cone)", p_only & (dist < 5.0) & (bdeg < 45.0) & ~los),
):
    print(f"  pixels show it, geometric says not, {name}: {int(m.sum())}")
if pv.any():
    print(f"geometric precision against pixels {np.mean(pv[geo]) if geo.any() else float('nan'):.3f}, "
          f"recall {np.mean(geo[pv]):.3f}")  # fmt: skip
