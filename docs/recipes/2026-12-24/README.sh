#!/usr/bin/env bash
# Session of 2026-12-24 00:41 UTC: a learned prior over the unseen room layout for s1's route.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24; mkdir -p $V

# 00:42 UTC, a bound (a diagnostic; nothing is chosen on it): how much of the walls bound of
# 2026-12-23c (+16.7 on val 8060..8179) is only the building's extent? s1's own map starts with
# the cells outside the scene marked occupied, nothing inside.
$py docs/recipes/2026-12-24/pn_fullmap.py 120 8060 $V/val_8060_s1_outside.json variant=fast part=outside
$py docs/recipes/2026-12-14/paired_test.py s1=docs/results/f3_val/2026-12-23c/val_8060_s1.json \
  out=$V/val_8060_s1_outside.json \
  walls=docs/results/f3_val/2026-12-23c/val_8060_s1_walls_a.json,docs/results/f3_val/2026-12-23c/val_8060_s1_walls_b.json \
  --pairs out-s1 walls-out
# 01:00 UTC read: outside 57.5 % [48.3, 66.7] (s1 55.0, walls 71.7); out − s1 +2.5 [−2.5, +7.5];
# walls − out +14.2 [+6.7, +21.7]. The extent is worth little; the interior walls are the bound.

# Layout-prior data: the shipped s1 (fast planner, no prior) on TRAIN PointNav episodes, its own
# map recorded every 30 plans (`sparkd.train.layout_prior.gen_layout_data`), chunks of 25
# episodes, two processes (offsets 1000, 1050, ... and 1025, 1075, ...), stopped by hand.
D=data/layout; mkdir -p $D
for off in $(seq 1000 25 1275); do
  $py -c "import torch; torch.set_num_threads(1)
from sparkd.train.layout_prior import gen_layout_data
gen_layout_data('$D/train_$off.npz', 'train', 25, $off, 30)"
done

# Rule, written at 01:05 UTC before any arm with the prior ran: on fresh val PointNav 8180..8419
# (240 paired episodes; PointNav val is then used through 8419), arms: the shipped s1 (layout=0)
# and s1 with the learned layout prior at layout_cost = 10 (fixed now, not tuned; the checkpoint
# is the one training below writes, judged before val only by its held-out train records). The
# prior becomes the default only if ΔSR >= 0, ΔCol <= 0 and the 95 % paired CI of ΔSR or of ΔCol
# excludes 0 in the better direction. Only then one test shot on 200000..200199 with the new
# default, reported whatever it says. Otherwise it stays off and no test seeds are used for it.
$py docs/recipes/2026-12-24/pn_layout.py 120 8180 $V/val_8180_base.json val
$py docs/recipes/2026-12-24/pn_layout.py 120 8300 $V/val_8300_base.json val
