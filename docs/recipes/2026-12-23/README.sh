#!/usr/bin/env bash
# Session of 2026-12-23 16:10 UTC: the critic judges the candidates as they will be executed.
#
# Since 2026-12-18 a PointNav τ* is executed 1.3× faster along its own path (`point_pace`,
# `retime`), but the critic scored the candidates at the flow's own timing (pace 1): a candidate
# that passes behind a walker at 1.0× may meet it at 1.3×. `PlannerConfig.score_paced` makes the
# critic score the retimed candidates instead. Nothing is trained.
#
# Rule, written before either arm was read: on fresh val PointNav 7340..7459 (120 paired
# episodes, the shipped s1 stack), `score_paced` becomes the default only if ΔSR ≥ 0, ΔCol ≤ 0 and
# the 95 % paired CI of ΔSR or of ΔCol excludes 0 (in the better direction). Only then one test
# shot on 200000..200199, both arms at this commit, reported whatever it says.
set -euo pipefail
py=.venv/bin/python
# val, the two arms (run side by side, ~17 min on the 2 cores)
$py docs/recipes/2026-12-23/pn_paced.py 120 7340 runs/paced/val_7340_paced0.json val paced=0
$py docs/recipes/2026-12-23/pn_paced.py 120 7340 runs/paced/val_7340_paced1.json val paced=1
# paired CIs
$py docs/recipes/2026-12-14/paired_test.py base=runs/paced/val_7340_paced0.json \
  paced=runs/paced/val_7340_paced1.json --pairs paced-base
# 16:39 UTC, the first block read: ΔSR +3.3 [−2.5, +9.2], ΔCol −1.7 [−6.7, +2.5] (120 paired):
# the rule is not met (neither CI excludes 0). Written before the second block is run: one more
# fresh block, val 7460..7579, the same two arms; the same rule applied to the 240 pooled paired
# episodes decides. No further block after that, whatever it says.
$py docs/recipes/2026-12-23/pn_paced.py 120 7460 runs/paced/val_7460_paced0.json val paced=0
$py docs/recipes/2026-12-23/pn_paced.py 120 7460 runs/paced/val_7460_paced1.json val paced=1
$py docs/recipes/2026-12-14/paired_test.py \
  base=runs/paced/val_7340_paced0.json,runs/paced/val_7460_paced0.json \
  paced=runs/paced/val_7340_paced1.json,runs/paced/val_7460_paced1.json --pairs paced-base
# 16:49 UTC, both blocks read: pooled ΔSR +0.4 [−4.6, +5.0], ΔCol −0.4 [−4.6, +3.8] (240 paired):
# the rule is not met; score_paced stays off (opt-in). No test shot.

# A privileged bound: the own map starts with the scene's true walls and furniture (pn_fullmap.py),
# the same 240 val episodes; paired with the base arms above.
$py docs/recipes/2026-12-23/pn_fullmap.py 120 7340 runs/paced/val_7340_fullmap.json
$py docs/recipes/2026-12-23/pn_fullmap.py 120 7460 runs/paced/val_7460_fullmap.json
$py docs/recipes/2026-12-14/paired_test.py \
  base=runs/paced/val_7340_paced0.json,runs/paced/val_7460_paced0.json \
  full=runs/paced/val_7340_fullmap.json,runs/paced/val_7460_fullmap.json --pairs full-base
# 16:58 UTC read: +7.9 [+2.5, +13.8] SR (62.5 -> 70.4 %), timeouts 40 -> 18, contacts 50 -> 54.

# A straight-wall prior on the own map (`EgoMapConfig.wall_prior_m = 2`, runs >= 1 m; both
# values fixed before any run). Rule, written before the arm is read: on the same 240 val
# episodes, against the base arms above, it becomes the default only if ΔSR >= 0, ΔCol <= 0 and
# the 95 % paired CI of ΔSR or of ΔCol excludes 0 in the better direction; then one test shot on
# 200000..200199 (both arms at that commit). Otherwise it stays off.
$py docs/recipes/2026-12-23/pn_paced.py 120 7340 runs/paced/val_7340_wall2.json val wall=2
$py docs/recipes/2026-12-23/pn_paced.py 120 7460 runs/paced/val_7460_wall2.json val wall=2
$py docs/recipes/2026-12-14/paired_test.py \
  base=runs/paced/val_7340_paced0.json,runs/paced/val_7460_paced0.json \
  wall=runs/paced/val_7340_wall2.json,runs/paced/val_7460_wall2.json --pairs wall-base
# 17:16 UTC read: ΔSR +3.3 [−2.1, +8.8], ΔCol −2.9 [−7.5, +1.7] (240 paired; timeouts 40 -> 39):
# the rule is not met; the wall prior stays off (opt-in). No test shot.

# A final-approach turn (pn_approach.py: within 1.5 m of the goal and > 45° off, turn in place
# until within 15°; all three values fixed before any run), from a val trace (7479) of a robot
# orbiting a goal abeam at ~1 m. Rule, written before the arm is read: the same as for the wall
# prior, on the same 240 val episodes against the same base arms; then one test shot if it holds.
$py docs/recipes/2026-12-23/pn_approach.py 120 7340 runs/paced/val_7340_approach.json
$py docs/recipes/2026-12-23/pn_approach.py 120 7460 runs/paced/val_7460_approach.json
$py docs/recipes/2026-12-14/paired_test.py \
  base=runs/paced/val_7340_paced0.json,runs/paced/val_7460_paced0.json \
  approach=runs/paced/val_7340_approach.json,runs/paced/val_7460_approach.json --pairs approach-base
# 17:32 UTC read: ΔSR +1.2 [−0.4, +3.3] (4 up, 1 down), ΔCol −0.4 [−1.2, +0.0] (240 paired): the
# rule is not met; nothing shipped. One of the down flips (7342) is a goal 1.5 m away behind a
# wall: the turn faced the wall again and again. pn_approach.py los=1 (only with a clear line to
# the goal on the own map) is the fix; it was not run, since it was found on these episodes and
# would have to be chosen on fresh val.

# 17:57 UTC, declared before the run: the final-approach turn with the line-of-sight condition
# (los=1), on FRESH val 7580..7699 (120 paired, both arms new). Same rule. This session has no
# time left for a test shot: whatever it says, nothing is shipped now; a later session takes it
# from here (and needs a second fresh block or a test shot before shipping).
$py docs/recipes/2026-12-23/pn_paced.py 120 7580 runs/paced/val_7580_base.json
$py docs/recipes/2026-12-23/pn_approach.py 120 7580 runs/paced/val_7580_approach_los.json val los=1
$py docs/recipes/2026-12-14/paired_test.py base=runs/paced/val_7580_base.json \
  approach=runs/paced/val_7580_approach_los.json --pairs approach-base
# 18:03 UTC read: identical outcomes in all 120 (ΔSR +0.0 [+0.0, +0.0]; 14 episodes had a turn,
# none changed its end). The shipped s1 there: 58.3 %, Col 20.8. Not a lever; nothing shipped.

# 18:22 UTC: more paired evidence on the fast planner for s1 (information for a later choice of
# the default; nothing is shipped this session whatever it says): fresh val 7700..7819, both arms.
$py docs/recipes/2026-12-23/pn_paced.py 120 7700 runs/paced/val_7700_default.json
$py docs/recipes/2026-12-23/pn_paced.py 120 7700 runs/paced/val_7700_fast.json val variant=fast
$py docs/recipes/2026-12-14/paired_test.py base=runs/paced/val_7700_default.json \
  fast=runs/paced/val_7700_fast.json --pairs fast-base
# 18:37 UTC read: default 66.7 % (Col 17.5), fast 71.7 % (Col 15.0): ΔSR +5.0 [−2.5, +12.5], ΔCol
# −2.5 [−8.3, +2.5]. With the earlier paired runs (val 2026-12-18 −0.8 [−8.3, +7.5], test −3.0
# [−13, +7]) the fast planner is within noise of the default on PointNav. Nothing shipped.
