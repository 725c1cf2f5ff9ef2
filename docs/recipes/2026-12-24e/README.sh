#!/usr/bin/env bash
# Session of 2026-12-24 11:31 UTC. Commands in the order they ran; each declaration or rule was
# written here, with the time `date` printed, before the run it governs. Val only unless said.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24e
T=docs/results/f3_test/2026-12-24e
mkdir -p $V $T

# 11:33 UTC, a diagnostic on USED val 8060..8179 (the block of the privileged bounds of
# 2026-12-23c / 2026-12-24b; nothing chosen on it): the wall-lines rule's own SR there, against
# the perfect doors-closed wall-line bound (+12.5 on these episodes). Result: shipped 55.0 ->
# lines 65.0 (+10.0 [+1.7, +18.3]), Col 27.5 -> 24.2: the rule gets most of the perfect lines'
# worth on this block, so the lines' accuracy is not what is left.
for off in 8060 8120; do
  $py docs/recipes/2026-12-24/pn_layout.py 60 $off $V/val_${off}_lines.json val layout=10 block=0.5 source=wall_lines > $V/val_${off}_lines.log &
done; wait

# 11:41 UTC, built: `WatchConfig(escape_stand=False)`; with `escape_headings=()` the walker
# watch only re-picks among the flow's own unvetoed candidates (no standing, no fan of escapes).
# A screen on the same USED episodes: lines + that re-pick with a 2 s memory of the walkers seen
# (keep_s = 2.0, the seen-teacher bound's memory, fixed before the screen). Result against the
# lines alone: SR 65.0 -> 68.3 (+3.3 [-5.0, +11.7]), Col 24.2 -> 16.7 (-7.5 [-14.2, -0.8]),
# timeouts 14 -> 20. A screen on used episodes, not a decision.
for off in 8060 8120; do
  $py docs/recipes/2026-12-24e/pn_memory.py 60 $off $V/val_${off}_mem.json val lines=1 memory=1 > $V/val_${off}_mem.log &
done; wait

# 11:51 UTC, DECLARED before either arm runs. PointNav s1 (the shipped stack, fast planner).
# Arm B = the wall lines (block 0.5, cost 10) + the walker memory re-pick (keep 2 s, flow
# candidates only); arm A = shipped. Fresh PointNav val 9390..9629, 240 paired (no session has
# used them). Rule (as every one since 2026-12-23): met iff ΔSR >= 0, ΔCol <= 0, and one of the
# two paired 95 % CIs excludes 0 in the better direction. Met: arm B becomes s1's default (in
# `sparkd` and the daemon's planner) and ONE test shot of arm B on 200000..200199, paired with
# the shipped test rows of 2026-12-23b (docs/results/f3_test/2026-12-23b/test_s1_fast.json,
# 67.0 %). Not met: both stay opt-in, no test shot.
for off in 9390 9510; do
  $py docs/recipes/2026-12-24e/pn_memory.py 120 $off $V/val_${off}_base.json val > $V/val_${off}_base.log &
  $py docs/recipes/2026-12-24e/pn_memory.py 120 $off $V/val_${off}_mem.json val lines=1 memory=1 > $V/val_${off}_mem.log &
done; wait
python3 docs/recipes/2026-12-24e/pair.py $V/val_9390_base.json,$V/val_9510_base.json $V/val_9390_mem.json,$V/val_9510_mem.json
# Result (12:26 UTC), fresh val 9390..9629, 240 paired, B - A:
#   SR 66.2 -> 70.0, +3.8 [-2.9, +10.4]; Col 17.5 -> 12.9, -4.6 [-9.2, +0.0]
#   (the Col CI's upper end is exactly 0.0: 3.3 % of the bootstrap means are >= 0);
#   ends stop / timeout / contact 155 / 43 / 42 -> 168 / 41 / 31; flips 36 up, 27 down.
# NOT MET: ΔSR >= 0 and ΔCol <= 0 hold, but neither CI excludes 0 (the Col one ends on it).
# No default changed, no test shot on this evidence.

# 12:26 UTC, DECLARED before either arm runs: a confirmation of the same arms on fresh val
# 9630..9869 (240 paired; no decision used them; 9800..9819 served only as held-out maps for the
# learned layout prior of 2026-12-24, which neither arm uses). Met iff (1) the rule above holds on
# 9630..9869 alone AND (2) over both fresh blocks pooled (9390..9869, 480 paired) ΔSR >= 0,
# ΔCol <= 0 and one of the two CIs excludes 0 in the better direction. (2) is added because this
# is the candidate's second look. Met: the same consequence as above (the default, one test shot
# paired with test_s1_fast.json). Not met: both stay opt-in, no test shot, and this line stops.
for off in 9630 9750; do
  $py docs/recipes/2026-12-24e/pn_memory.py 120 $off $V/val_${off}_base.json val > $V/val_${off}_base.log &
  $py docs/recipes/2026-12-24e/pn_memory.py 120 $off $V/val_${off}_mem.json val lines=1 memory=1 > $V/val_${off}_mem.log &
done; wait
python3 docs/recipes/2026-12-24e/pair.py $V/val_9630_base.json,$V/val_9750_base.json $V/val_9630_mem.json,$V/val_9750_mem.json
python3 docs/recipes/2026-12-24e/pair.py $V/val_9390_base.json,$V/val_9510_base.json,$V/val_9630_base.json,$V/val_9750_base.json $V/val_9390_mem.json,$V/val_9510_mem.json,$V/val_9630_mem.json,$V/val_9750_mem.json
# Result (12:55 UTC): (1) 9630..9869 alone: SR 65.0 -> 65.4, +0.4 [-6.2, +7.1]; Col 19.2 -> 12.5,
# -6.7 [-12.1, -1.7]; ends 154 / 40 / 46 -> 155 / 55 / 30; flips 34 up, 33 down. (2) pooled
# 9390..9869 (480 paired): SR 65.6 -> 67.7, +2.1 [-2.5, +6.7]; Col 18.3 -> 12.7, -5.6 [-9.2, -2.3].
# MET (both). Consequence as declared: the lines + walker memory become s1's default, and ONE
# test shot of arm B on 200000..200199, paired with docs/results/f3_test/2026-12-23b/test_s1_fast.json.
for off in 0 50 100 150; do
  $py docs/recipes/2026-12-24e/pn_memory.py 50 $off $T/test_s1_mem_${off}.json test lines=1 memory=1 > $T/test_s1_mem_${off}.log &
done; wait
python3 docs/recipes/2026-12-24e/pair.py docs/results/f3_test/2026-12-23b/test_s1_fast.json $T/test_s1_mem_0.json,$T/test_s1_mem_50.json,$T/test_s1_mem_100.json,$T/test_s1_mem_150.json
# Result (13:08 UTC), test 200000..200199, 200 paired with the shipped s1 of 2026-12-23b:
#   SR 67.0 -> 73.5 [67.5, 79.5], +6.5 [-0.5, +13.5]; Col 16.5 -> 11.5 [7.5, 16.0], -5.0 [-10.0, +0.0];
#   ends stop / timeout / contact 132 / 35 / 33 -> 145 / 32 / 23; flips 33 up, 20 down.
# The default changed as declared (planner.layout_source: wall_lines, layout_block_p 0.5,
# layout_cost 10, walker_memory true).

# 13:09 UTC, two measurements of the new default, no choice attached:
# (a) the critic against a random candidate on the same test episodes (the F3 item "τ* by the
#     critic lowers collisions"), the new stack with select=random;
for off in 0 100; do
  $py docs/recipes/2026-12-24e/pn_memory.py 100 $off $T/test_s1_mem_random_${off}.json test lines=1 memory=1 select=random > $T/test_s1_mem_random_${off}.log &
done
# (b) the standard suite's s1 cells through the daemon's processes with the new default (the
#     oracles' rows are those of docs/results/standard_pointnav_fast, unchanged by it).
sparkd bench --suite standard --task pointnav --methods s1 --workers 2 --out docs/results/standard_pointnav_walls
wait
python3 docs/recipes/2026-12-24e/pair.py $T/test_s1_mem_random_0.json,$T/test_s1_mem_random_100.json $T/test_s1_mem_0.json,$T/test_s1_mem_50.json,$T/test_s1_mem_100.json,$T/test_s1_mem_150.json
# Results (13:43 UTC): (a) critic vs random, the new stack, 200 paired test episodes: SR 73.5 vs
# 73.5 (+0.0 [-7.0, +7.0]); Col 11.5 vs 15.5 (critic - random -4.0 [-9.5, +1.5]). The walker
# memory's re-pick still uses the critic's veto in the random arm, so that arm is not free of the
# critic. (b) standard suite s1 through the processes: Idealized 67.0 [58, 75], Realistic 71.0
# [62, 80] (paired with standard_pointnav_fast's s1: +9.0 [+0.0, +18.0], +7.0 [-3.0, +17.0]).
