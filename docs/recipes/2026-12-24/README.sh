#!/usr/bin/env bash
# Session of 2026-12-24 00:41 UTC: a learned prior over the unseen room layout for s1's route.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24; mkdir -p $V

# 00:42 UTC, a bound (a diagnostic; nothing is chosen on it): how much of the walls bound of
# 2026-12-23c (+16.7 on val 8060..8179) is only the building's extent? s1's own map starts with
# the cells outside the scene marked occupied, nothing inside.
$py docs/recipes/2026-12-23/pn_fullmap.py 120 8060 $V/val_8060_s1_outside.json variant=fast part=outside
$py docs/recipes/2026-12-14/paired_test.py s1=docs/results/f3_val/2026-12-23c/val_8060_s1.json \
  out=$V/val_8060_s1_outside.json \
  walls=docs/results/f3_val/2026-12-23c/val_8060_s1_walls_a.json,docs/results/f3_val/2026-12-23c/val_8060_s1_walls_b.json \
  --pairs out-s1 walls-out
# 01:00 UTC read: outside 57.5 % [48.3, 66.7] (s1 55.0, walls 71.7); out − s1 +2.5 [−2.5, +7.5];
# walls − out +14.2 [+6.7, +21.7]. The extent is worth little; the interior walls are the bound.

# Layout-prior data (00:44–01:19 UTC): the shipped s1 (fast planner, no prior) on TRAIN PointNav
# episodes, its own map recorded every 30 plans (`sparkd.train.layout_prior.gen_layout_data`),
# in chunks of 25 episodes on two processes, stopped by hand at 01:19. The chunks that finished:
# 12 x 25 = 300 train episodes, 1870 records (294 episodes gave at least one).
D=data/layout; mkdir -p $D
for off in 1000 1025 1050 1075 1100 1150 1200 1250 1300 1350 1400 1450; do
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

# The prior (01:19 UTC): LayoutNet width (8, 24, 48, 64) (243 721 parameters), 2000 steps x 32
# crops of 80 x 80 cells (16 m), AdamW 3e-3, warm-up + cosine, one thread; the last tenth of the
# episodes (by seed) held out. The config was fixed before training, by speed only.
$py -c "import torch, glob, json; torch.set_num_threads(1)
from pathlib import Path
from sparkd.train.layout_prior import train_layout_prior
m = train_layout_prior(sorted(glob.glob('$D/train_*.npz')), 'sparkd/assets/layout_prior', steps=2000,
    batch=32, lr=3e-3, crop=80, state_path=Path('$D/prior.state.safetensors'), progress=True)
print(json.dumps(m))"
# held-out maps for the prior's own scores (a report, nothing chosen on it): 20 VAL PointNav
# episodes 9800..9819 (fresh), recorded the same way
$py -c "import torch; torch.set_num_threads(1)
from sparkd.train.layout_prior import gen_layout_data
gen_layout_data('$D/val_9800.npz', 'val', 20, 9800, 30)"
$py -c "import json
from sparkd.models.layout_prior import LayoutPrior
from sparkd.train.common import load_arrays
from sparkd.train.layout_prior import evaluate_layout_prior
print(json.dumps(evaluate_layout_prior(LayoutPrior.load(), load_arrays('$D/val_9800.npz')['records'])))"

# The declared comparison (rule above): the prior arm on the same 240 val episodes
$py docs/recipes/2026-12-24/pn_layout.py 120 8180 $V/val_8180_layout10.json val layout=10
$py docs/recipes/2026-12-24/pn_layout.py 120 8300 $V/val_8300_layout10.json val layout=10
$py docs/recipes/2026-12-14/paired_test.py base=$V/val_8180_base.json,$V/val_8300_base.json \
  layout=$V/val_8180_layout10.json,$V/val_8300_layout10.json --pairs layout-base
# 01:55 UTC read: base 67.9 % [62.1, 73.8], Col 17.9; layout 67.9 % [61.7, 73.8], Col 16.7;
# ΔSR +0.0 [−5.8, +5.8], ΔCol −1.2 [−5.8, +2.9] (per block: 8180 64.2 → 67.5, 8300 71.7 → 68.3).
# The rule is not met (neither CI excludes 0): the prior stays off (opt-in), no test shot for it.
# Its pictures (held-out val maps) show why: it has learned the building's extent, which the bound
# of 00:42 says is worth +2.5, and draws the interior walls only faintly.

# A second prior, declared at 01:55 UTC before it is trained: the same data and net, trained so
# the interior walls count: the target is "wall within one 0.2 m cell" (dilate=1) and the
# never-observed cells outside the building (the label's blobs that survive a 5 x 5 opening)
# weigh 0.3 instead of 1. Rule, the same as above, on FRESH val PointNav 8420..8659 (240 paired;
# PointNav val then used through 8659), layout_cost = 10: ΔSR >= 0, ΔCol <= 0 and the 95 % paired
# CI of ΔSR or ΔCol excludes 0 in the better direction. Only then the new default and one test
# shot on 200000..200199, reported whatever it says. Block 8180..8419 is not used again for it.
$py -c "import torch, glob, json; torch.set_num_threads(1)
from pathlib import Path
from sparkd.train.layout_prior import train_layout_prior
m = train_layout_prior(sorted(glob.glob('$D/train_*.npz')), '$D/prior_b', steps=2000, batch=32,
    lr=3e-3, crop=80, dilate=1, outside_weight=0.3, state_path=Path('$D/prior_b.state.safetensors'),
    progress=True)
print(json.dumps(m))"
$py docs/recipes/2026-12-24/pn_layout.py 120 8420 $V/val_8420_base.json val
$py docs/recipes/2026-12-24/pn_layout.py 120 8540 $V/val_8540_base.json val
$py docs/recipes/2026-12-24/pn_layout.py 120 8420 $V/val_8420_layoutb.json val layout=10 ckpt=$D/prior_b
$py docs/recipes/2026-12-24/pn_layout.py 120 8540 $V/val_8540_layoutb.json val layout=10 ckpt=$D/prior_b
$py docs/recipes/2026-12-14/paired_test.py base=$V/val_8420_base.json,$V/val_8540_base.json \
  layoutb=$V/val_8420_layoutb.json,$V/val_8540_layoutb.json --pairs layoutb-base
# 02:16 UTC, scores on the held-out val maps (a report): never-observed cells, and inside the
# building only (`interior_auc`: interior walls against floor)
$py -c "import json
from sparkd.models.layout_prior import LayoutPrior
from sparkd.train.common import load_arrays
from sparkd.train.layout_prior import evaluate_layout_prior
r = load_arrays('$D/val_9800.npz')['records']
print('a', json.dumps(evaluate_layout_prior(LayoutPrior.load(), r, 0)))
print('b', json.dumps(evaluate_layout_prior(LayoutPrior.load('$D/prior_b'), r, 0)))"
# a: bce 0.321 (constant 0.610), auc 0.919, interior_auc 0.610; b: bce 0.345, auc 0.913,
# interior_auc 0.730 (against its own dilated target: bce 0.342 vs 0.576, auc 0.916)
# 02:31 UTC read (the second prior, 240 paired): base 66.7 % [60.4, 72.5], Col 19.2; prior b
# 64.2 % [57.9, 70.4], Col 20.8; ΔSR −2.5 [−8.8, +3.3], ΔCol +1.7 [−3.3, +6.7] (8420: 65.8 →
# 61.7, 8540: 67.5 → 66.7). The rule is not met: it stays off, no test shot. Ends (stop /
# timeout / contact), base → prior: first block 159/38/43 → 161/39/40, second 158/36/46 →
# 153/37/50. Neither prior changes the timeouts, the exploration failures it was built for.
# PointNav val is now used through 8659 (fresh from 8660); 9800..9819 hold the prior's val maps.

# 02:32 UTC, a bound (a diagnostic; nothing is chosen on it): a PERFECT layout prior through the
# same route cost (layout_cost 10, p = 0.9 on the true walls and outside, 0 elsewhere), on the
# block of the walls bound (val 8060..8179, 120, the same episodes). doors=open: it knows the
# doors; doors=closed: it knows every wall line but not where its door is, the most a prior of the
# layout's rules could know.
$py docs/recipes/2026-12-24/pn_oracle_prior.py 120 8060 $V/val_8060_oracle_doors_open.json doors=open
$py docs/recipes/2026-12-24/pn_oracle_prior.py 120 8060 $V/val_8060_oracle_doors_closed.json doors=closed
$py docs/recipes/2026-12-14/paired_test.py s1=docs/results/f3_val/2026-12-23c/val_8060_s1.json \
  open=$V/val_8060_oracle_doors_open.json closed=$V/val_8060_oracle_doors_closed.json \
  --pairs open-s1 closed-s1 open-closed
# 02:44 UTC read: s1 55.0 %; open 59.2 % [50.0, 68.3], Col 23.3; closed 63.3 % [54.2, 71.7],
# Col 25.0. open − s1 +4.2 [−5.0, +12.5]; closed − s1 +8.3 [+0.8, +15.9]; open − closed −4.2
# [−12.5, +4.2]. Ends (stop/timeout/contact): s1 66/21/33, open 68/24/28, closed 75/15/30.
# Through this cost even a perfect prior wins a third to a half of the hard walls bound (+16.7):
# at cost 10 a wall band (~0.7 m with the inflation) costs ~7 m, so a door farther than that
# loses to crossing an unseen wall.

# 02:45 UTC, two more diagnostics (nothing is chosen on them; the cost stays a declared
# parameter): the perfect prior (doors open) at cost 50, same block; and the first learned prior
# at cost 50 on val 8180..8299, a second look at a block already used for it (not a decision).
$py docs/recipes/2026-12-24/pn_oracle_prior.py 120 8060 $V/val_8060_oracle_doors_open_c50.json doors=open cost=50
$py docs/recipes/2026-12-24/pn_layout.py 120 8180 $V/val_8180_layout50.json val layout=50
# 03:07 UTC read: perfect prior, doors open, cost 50: 60.8 %, Col 21.7 (stop/timeout/contact
# 71/23/26); − s1 +5.8 [−2.5, +14.2], − cost 10 +1.7 [−3.3, +6.7]. The learned first prior at cost
# 50 on 8180..8299: 65.0 % (base 64.2, cost 10 67.5), Col 20.8 (base 16.7); − base +0.8 [−8.3,
# +9.2], ΔCol +4.2 [−1.7, +10.0]; timeouts 25 → 17, contacts 20 → 25. A cost that acts like a
# wall does not reach the hard walls bound even with the true walls (+5.8 against +16.7), and
# the timeouts of the perfect soft prior stay at the shipped level (23 vs 21): the hard map acts
# through more than the route's cost (not yet separated).
