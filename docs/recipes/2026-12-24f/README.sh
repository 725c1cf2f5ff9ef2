#!/usr/bin/env bash
# Session of 2026-12-24 14:13 UTC. Commands in the order they ran; each declaration or rule was
# written here, with the time `date` printed, before the run it governs.
set -euo pipefail
py=.venv/bin/python
P=docs/results/f3_train/2026-12-24f
V=docs/results/f3_val/2026-12-24f
T=docs/results/f3_test/2026-12-24f
mkdir -p $P $V $T

# 14:25 UTC, a screen on the TRAIN split (VLN train episodes 0..99; rules may be tuned there).
# What the VLN timeouts lack is where to look (docs/models.md 2026-12-24d); with perfect
# perception the shipped nearest-frontier search itself tops out near 36-41 % (2026-12-18h).
# explore_proxy.py: perfect perception and stop, a route follower at 0.5 m/s in place of the
# flow planner, four frontier rules (shipped; `hold` 2 m; `gain` 0.5 m per m of a frontier's
# length, capped at 3 m; both). Constants fixed before the screen ran, not tuned after it.
for r in shipped hold gain hold_gain; do
  $py docs/recipes/2026-12-24f/explore_proxy.py $r 100 0 $P/$r.json train > $P/$r.log
done
# 14:52 UTC read (100 train episodes, paired with `shipped`; success is the proxy's, 12 % shipped):
#   gain      SR +2 [-4, +8]   target seen +6 [-3, +15]  (seen 25 -> 31 %)
#   hold      SR +5 [-1, +11]  seen +1 [-7, +9]          (4 episodes short: 96 ran)
#   hold_gain SR +4 [-3, +11]  seen +4 [-4, +12]
# None is significant; all point the same way. hold_gain is taken as the one candidate (it is
# positive on both counts). Built in sparkd: Explorer(gain=, hold_m=), Seeker(explore_gain=,
# explore_hold_m=), config reasoner.seek_frontier_gain / reasoner.seek_frontier_hold_m (default
# 0: off), rows tagged seek_frontier_gain:G,seek_frontier_hold_m:M.

# Reproduction check, 14:37 UTC: the current code with the shipped options gives the committed
# episode lines of the shipped arms on val 1960, 1962 (2026-12-24d val_1960_shipped.log) and
# 2160 (val_2160_pace10.log), to the printed NE.
#   PLANNER=fast $py docs/recipes/2026-12-24f/vln_eval.py seek 1 1960 /tmp/rep/a.json val

# 14:53 UTC, DECLARED before the arm runs. VLN `stream` with the seek front-end (shipped stack,
# fast planner). Arm B = FRONTIER_GAIN=0.5 FRONTIER_HOLD=2 (the hold_gain rule above). Arm A =
# the shipped arms already committed on val 1960..2279 (320 episodes: 2026-12-24d
# val_1960_shipped, val_2060_shipped, val_2160_pace10, val_2220_pace10; the code reproduces them,
# above). Those episodes were used for two earlier choices (slot recovery, slot pace; neither met,
# neither kept), not for this rule, which was screened on train only. Rule (as every one since
# 2026-12-23): met iff ΔSR >= 0, ΔCol <= 0, and one of the two paired 95 % CIs excludes 0 in the
# better direction. Met: the two settings become the seek front-end's default and ONE test shot
# of arm B on 200000..200199, paired with the shipped test logs of 2026-12-23c
# (docs/results/f3_test/2026-12-23c/test_vln_seek_fast_*.log, 30.0 %). Not met: they stay
# opt-in, no test shot.
for off in 1960 2040 2120 2200; do
  FRONTIER_GAIN=0.5 FRONTIER_HOLD=2 PLANNER=fast $py docs/recipes/2026-12-24f/vln_eval.py seek 80 $off $V/val_${off}_hold_gain.json val > $V/val_${off}_hold_gain.log &
done
wait
# 15:00 UTC: the four processes were stopped after 45 episodes (before any outcome was read;
# a wrong estimate of their speed) and the rest of the same 320 restarted from where each had
# got to (the runs are deterministic; the declaration is unchanged):
for r in "1974 66" "2053 67" "2130 70" "2208 72"; do
  set -- $r
  FRONTIER_GAIN=0.5 FRONTIER_HOLD=2 PLANNER=fast $py docs/recipes/2026-12-24f/vln_eval.py seek $2 $1 $V/val_${1}_hold_gain.json val > $V/val_${1}_hold_gain.log &
done
wait
$py docs/recipes/2026-12-22/paired_logs.py \
  <(cat docs/results/f3_val/2026-12-24d/val_{1960,2060}_shipped.log docs/results/f3_val/2026-12-24d/val_{2160,2220}_pace10.log) \
  <(cat $V/*.log)
# 15:48 UTC read (320 paired): shipped SR 34.4, Col 13.4 (ends stop/timeout/contact 145/132/43);
# hold_gain SR 32.2, Col 15.3 (142/129/49). ΔSR -2.2 [-6.6, +2.2], ΔCol +1.9 [-1.6, +5.3];
# 22 up, 29 down. NOT MET: both settings stay opt-in (default 0), no test shot. 235 of the 320
# outcomes are the same; 18 timeouts became successes and 17 successes timeouts: the train
# screen's gain did not carry over to the closed loop.

# 15:53 UTC, DECLARED before the arms run: a MEASUREMENT with no choice attached. The F3 items
# "s1 SR >= 70 %" and "τ* by the critic lowers collisions against a random candidate" rest on
# 200 test episodes (200000..200199: 73.5 %; Col 11.5 vs 15.5, -4.0 [-9.5, +1.5]). Both arms of
# the shipped s1 (wall lines + walker memory; critic, and select=random) run on 200 test
# episodes never used, 200200..200399, and are reported alone and pooled with the first 200
# (400 paired), whatever they show. Nothing is changed on them.
for off in 200 300; do
  $py docs/recipes/2026-12-24e/pn_memory.py 100 $off $T/test_s1_mem_${off}.json test lines=1 memory=1 > $T/test_s1_mem_${off}.log &
  $py docs/recipes/2026-12-24e/pn_memory.py 100 $off $T/test_s1_mem_random_${off}.json test lines=1 memory=1 select=random > $T/test_s1_mem_random_${off}.log &
done
wait
# 16:33 UTC, declared before it runs (a measurement, no choice): the pathfollower on the same
# 200 new test episodes, for the F3 item "a lower collision rate than the pathfollower on the
# same episodes".
$py docs/recipes/2026-12-24f/pf_test.py 200 200 $T/test_pathfollower_200.json
python3 docs/recipes/2026-12-24e/pair.py $T/test_s1_mem_random_200.json,$T/test_s1_mem_random_300.json $T/test_s1_mem_200.json,$T/test_s1_mem_300.json
python3 docs/recipes/2026-12-24e/pair.py $T/test_pathfollower_200.json $T/test_s1_mem_200.json,$T/test_s1_mem_300.json
E=docs/results/f3_test/2026-12-24e
python3 docs/recipes/2026-12-24e/pair.py $E/test_s1_mem_random_0.json,$E/test_s1_mem_random_100.json,$T/test_s1_mem_random_200.json,$T/test_s1_mem_random_300.json \
  $E/test_s1_mem_0.json,$E/test_s1_mem_50.json,$E/test_s1_mem_100.json,$E/test_s1_mem_150.json,$T/test_s1_mem_200.json,$T/test_s1_mem_300.json
# Results (16:34 UTC), reported as declared:
#   new test 200200..200399: s1 SR 69.0 [62.5, 75.0], Col 16.5 [11.5, 21.5]; random arm SR 66.5,
#   Col 20.5; critic - random Col -4.0 [-10.0, +2.0], SR +2.5 [-5.0, +10.0]; pathfollower SR 52.0,
#   Col 47.5 (s1 - pathfollower Col -31.0 [-38.0, -23.5]).
#   pooled 400 (200000..200399): s1 SR 71.2 [66.8, 75.8], Col 14.0 [10.8, 17.5]; critic - random
#   Col -4.0 [-8.2, +0.2], SR +1.2 [-4.0, +6.2].
