#!/usr/bin/env bash
# Session of 2026-12-23 22:00 UTC: the straight-wall prior again, now under the fast planner.
#
# The straight-wall prior (`EgoMapConfig.wall_prior_m = 2`, seen wall runs >= 1 m) was measured at
# 17:16 UTC with the wide planner, the default then: +3.3 [-2.1, +8.8] SR, -2.9 [-7.5, +1.7] Col on
# val 7340..7579 (240 paired). The rule was not met and it stayed off. Since then the default
# planner is the fast one, so the old arms no longer describe the shipped stack. This is a new
# look on FRESH val seeds with the shipped (fast) planner. It does not pool with the old blocks.
#
# Rule, written at 22:02 UTC before either arm ran: on fresh val PointNav 7820..8059 (240 paired
# episodes, the shipped s1 stack with the fast planner), the wall prior becomes the default only
# if ΔSR >= 0, ΔCol <= 0 and the 95 % paired CI of ΔSR or of ΔCol excludes 0 in the better
# direction. Only then one test shot on 200000..200199 with both arms at that commit, reported
# whatever it says. Otherwise it stays off and no test seeds are used for it.
set -euo pipefail
py=.venv/bin/python
$py docs/recipes/2026-12-23/pn_paced.py 240 7820 docs/results/f3_val/2026-12-23c/val_7820_base.json val variant=fast
$py docs/recipes/2026-12-23/pn_paced.py 240 7820 docs/results/f3_val/2026-12-23c/val_7820_wall2.json val variant=fast wall=2
$py docs/recipes/2026-12-14/paired_test.py base=docs/results/f3_val/2026-12-23c/val_7820_base.json \
  wall=docs/results/f3_val/2026-12-23c/val_7820_wall2.json --pairs wall-base

# 22:26 UTC, declared before it runs, a measurement with no choice attached: VLN `stream` with the
# seek front-end and the fast planner on test 200100..200199, the half of the F3 test block that
# 2026-12-23b did not run (its 200000..200099 gave 30.0 %), so that the F3 VLN figure rests on 200
# test episodes. Reported whatever it says; nothing is chosen on it.
R=docs/results/f3_test/2026-12-23c; mkdir -p $R
PLANNER=fast $py docs/recipes/2026-12-22c/vln_eval.py seek 50 100 $R/test_vln_seek_fast_100.json test > $R/test_vln_seek_fast_100.log &
PLANNER=fast $py docs/recipes/2026-12-22c/vln_eval.py seek 50 150 $R/test_vln_seek_fast_150.json test > $R/test_vln_seek_fast_150.log
wait
# 22:29 UTC read (the wall prior, 240 paired): base (fast) 65.4 % [59.6, 71.2], Col 20.0; wall 62.1 %
# [55.8, 67.9], Col 20.0; ΔSR −3.3 [−8.8, +2.1], ΔCol +0.0 [−4.6, +4.6]. The rule is not met; the
# wall prior stays off. No test shot. (Its first look, with the wide planner, was +3.3: noise.)

# 22:30 UTC, a bound (a diagnostic; nothing is chosen on it). How much of s1's contact rate
# would remain for a planner that knows the true map but only the walkers its own camera shows?
# The privileged expert (the teacher) with every walker, with only the walkers seen in the current
# frame, and with those seen in the last 2 s (moved on at their last seen velocity), on fresh val
# PointNav 8060..8179 (120 episodes, fresh; PointNav val now used through 8179).
$py docs/recipes/2026-12-23c/pn_seen_expert.py 120 8060 docs/results/f3_val/2026-12-23c/val_8060_expert_all.json val people=all
$py docs/recipes/2026-12-23c/pn_seen_expert.py 120 8060 docs/results/f3_val/2026-12-23c/val_8060_expert_seen0.json val people=seen memory=0
$py docs/recipes/2026-12-23c/pn_seen_expert.py 120 8060 docs/results/f3_val/2026-12-23c/val_8060_expert_seen2.json val people=seen memory=2
$py docs/recipes/2026-12-14/paired_test.py all=docs/results/f3_val/2026-12-23c/val_8060_expert_all.json \
  seen0=docs/results/f3_val/2026-12-23c/val_8060_expert_seen0.json seen2=docs/results/f3_val/2026-12-23c/val_8060_expert_seen2.json --pairs seen0-all seen2-all
# 22:44 UTC read (120 episodes, the same for the three arms): every walker SR 86.7 % [80.8, 92.5],
# Col 9.2; seen now SR 75.0, Col 24.2 (−11.7 [−20.0, −4.2], Col +15.0 [+8.3, +22.5]); seen in the
# last 2 s SR 78.3, Col 20.0 (−8.3 [−16.7, +0.0], Col +10.8 [+4.2, +18.3]). A walker is known in
# 41 % / 55 % of the plans. The teacher, limited to the walkers the robot's camera shows, touches
# people as often as s1 does (s1 on the fresh val block above: Col 20.0).

# 22:45 UTC: the standard suite's PointNav half with the shipped planner (fast, compute-ahead), so
# that a committed PointNav table is made by what ships. Test 200000..200099, as the committed
# one. A report; nothing is chosen on it.
.venv/bin/sparkd bench --suite standard --task pointnav --out docs/results/standard_pointnav_fast
# 22:55 UTC read (VLN, test 200100..200199): 28.0 % and 32.0 % on the two halves, 30.0 % [21, 39],
# Col 15.0. With 2026-12-23b's 200000..200099 (30.0 %): 200 test episodes, stream with the seek
# front-end and the fast planner, SR 30.0 % [23.5, 36.5], Col 14.0 % [9.5, 19.0]; ends 110 stop /
# 62 timeout / 28 contact (10 000 resamples, seed 0).

# 22:56 UTC, the same bound's other half on the same 120 episodes (a diagnostic, nothing chosen):
# the shipped s1 (fast planner) and s1 whose own map starts with the true walls and furniture.
$py docs/recipes/2026-12-23/pn_paced.py 120 8060 docs/results/f3_val/2026-12-23c/val_8060_s1.json val variant=fast
$py docs/recipes/2026-12-23/pn_fullmap.py 120 8060 docs/results/f3_val/2026-12-23c/val_8060_s1_fullmap.json variant=fast
$py docs/recipes/2026-12-14/paired_test.py all=docs/results/f3_val/2026-12-23c/val_8060_expert_all.json \
  seen2=docs/results/f3_val/2026-12-23c/val_8060_expert_seen2.json \
  full=docs/results/f3_val/2026-12-23c/val_8060_s1_fullmap.json s1=docs/results/f3_val/2026-12-23c/val_8060_s1.json \
  --pairs full-s1 seen2-full all-seen2
# 23:16 UTC read (the same 120 episodes): s1 55.0 % [46.7, 64.2], Col 27.5 (ends: 33 contacts, 21
# timeouts); s1 with the true map 75.0 % [67.5, 82.5], Col 18.3 (22, 8). True map − s1: +20.0
# [+11.7, +28.3], Col −9.2 [−16.7, −1.7]. The seen-walker expert (2 s) − s1 with the true map:
# +3.3 [−5.8, +12.5], Col +1.7 [−6.7, +10.0]; the expert with every walker − seen (2 s): +8.3
# [+0.0, +16.7], Col −10.8 [−17.5, −4.2].

# 23:18 UTC, a diagnostic declared before it runs (nothing is chosen on it): of the true map's
# +20.0 on 8060..8179, how much do the walls alone give (the layout a learned prior over unseen
# space would have to predict), without the furniture? pn_fullmap.py part=walls, in two halves.
$py docs/recipes/2026-12-23/pn_fullmap.py 60 8060 docs/results/f3_val/2026-12-23c/val_8060_s1_walls_a.json variant=fast part=walls &
$py docs/recipes/2026-12-23/pn_fullmap.py 60 8120 docs/results/f3_val/2026-12-23c/val_8060_s1_walls_b.json variant=fast part=walls
wait
$py docs/recipes/2026-12-14/paired_test.py s1=docs/results/f3_val/2026-12-23c/val_8060_s1.json \
  walls=docs/results/f3_val/2026-12-23c/val_8060_s1_walls_a.json,docs/results/f3_val/2026-12-23c/val_8060_s1_walls_b.json \
  full=docs/results/f3_val/2026-12-23c/val_8060_s1_fullmap.json --pairs walls-s1 full-walls
# 23:42 UTC read (120): s1 with the walls only 71.7 % [63.3, 79.2], Col 20.8 (25 contacts, 9
# timeouts); walls − s1 +16.7 [+9.2, +24.2], Col −6.7 [−12.5, −0.8]; full map − walls +3.3 [−2.5,
# +9.2]. Most of the true map's worth to s1 on this block is the building's walls.
