#!/usr/bin/env bash
# Session of 2026-12-25 07:51 UTC. Commands in the order they ran; each "DECLARED" block was
# written with the time `date` printed and committed before the run it governs.
set -euo pipefail
py=.venv/bin/python
T=docs/results/f3_test/2026-12-25

# 07:56 UTC, a bug in the ablation (8b94183). `s1_random` is labelled "random candidate, no
# critic", but since the walker memory became s1's default (2026-12-24 11:31 UTC) its re-pick,
# when the random tau* runs into a tracked walker, chose among the candidates the CRITIC had not
# vetoed (`WalkerWatch.choose`: scores >= safe_threshold), about 30 re-picks an episode. So the
# 600-episode figure of 2026-12-24g (critic - random Col -3.2 [-6.5, +0.2]) compared the critic
# with a random pick that still had the critic's veto whenever a walker was near. Fixed: with
# select="random" the re-pick considers every candidate (scores=None); the s1 arm is unchanged.
#
# 07:56 UTC, DECLARED before any run: a MEASUREMENT with no choice attached. Both arms of the
# shipped s1 (the critic; select=random, now free of the critic) on 400 PointNav test episodes
# never used, 200600..200999, idealized, paired. The F3 item "choosing tau* by the critic lowers
# collisions compared with choosing a random candidate (same run)" is read from this block
# alone: critic - random Col with a 95 % paired bootstrap CI (pair.py, 10 000 resamples, seed
# 0); met if the CI lies below 0. This figure is final whatever it says: no extension, and
# nothing is changed on it. The old 600 are not rerun.
for off in 600 800; do
  $py docs/recipes/2026-12-24e/pn_memory.py 200 $off $T/test_s1_${off}.json test lines=1 memory=1 > $T/test_s1_${off}.log &
  $py docs/recipes/2026-12-24e/pn_memory.py 200 $off $T/test_s1_random_${off}.json test lines=1 memory=1 select=random > $T/test_s1_random_${off}.log &
done
wait
$py docs/recipes/2026-12-24e/pair.py $T/test_s1_random_600.json,$T/test_s1_random_800.json $T/test_s1_600.json,$T/test_s1_800.json
# 09:04 UTC read (400 paired, fresh test 200600..200999; host shared with the diagnostic below):
#   s1 (critic)  SR 71.5 [67.0, 75.8]  Col 13.0 [9.8, 16.2]  ends stop/timeout/contact 284/64/52
#   s1_random    SR 70.5 [66.2, 75.0]  Col 16.0 [12.5, 19.8]  ends 280/56/64
#   critic - random: Col -3.0 [-7.0, +0.8], SR +1.0 [-4.0, +6.0] (55 up, 51 down).
# NOT MET: the CI includes 0. Final, as declared. With the critic gone from its re-pick, the
# random arm's memory finds more dangers (13559 + 13271 against 12135 + 11675) and re-picks
# more (16231 re-picks, 41 an episode, against 13145, 33): the walker memory, not the critic, keeps tau* off the
# walkers in both arms. (Before the memory, 2026-12-23b: -9.5 [-15.5, -3.5] on 200000..200199.)

# 08:02 UTC, a DIAGNOSTIC (used val seeds; no choice attached): would the seek front-end's VLN
# timeouts succeed with more time? budget_diag.py runs the shipped stream + seek chain (as
# vln_list.py) with twice each episode's budget and reads off the outcome under x1, x1.25, x1.5
# and x2. Episodes: the first 120 of the 217 acting episodes of val 3600..4079 (they name a room
# in READ_KINDS; used by the 06:00 UTC confirmation of 2026-12-24i), whose shipped arm ran at
# 4f9870b this morning: the x1 reading is checked against those logs line by line. (On 2280 the
# 2026-12-24h log, 8.96 m, differs from today's code, 7.33 m, with or without the wrapper: code
# drift since that run; 3604 of this morning's log matches.)
V=docs/results/f3_val/2026-12-25
head -120 docs/results/f3_val/2026-12-24i/acting_3600.txt > $V/budget_eps.txt
sed -n 1,60p $V/budget_eps.txt > $V/budget_eps_0.txt; sed -n 61,120p $V/budget_eps.txt > $V/budget_eps_1.txt
cat docs/results/f3_val/2026-12-24i/val_3600_shipped_{0,1}.log > /tmp/ship3600.log
for k in 0 1; do
  EPISODES=$V/budget_eps_$k.txt PLANNER=fast LOG=/tmp/ship3600.log $py docs/recipes/2026-12-25/budget_diag.py seek $V/budget_3600_$k.json val > $V/budget_3600_$k.log &
done
wait
# 09:10 UTC read (120 episodes; the x1 reading equals this morning's shipped logs on all 120,
# success, contact and end reason alike):
#   budget x1 31.7 % (38) | x1.25 32.5 % (39) | x1.5 35.8 % (43) | x2 35.8 % (43)
#   ends at x1: 55 stops (36 right), 42 timeouts (2 within 3 m), 23 contacts; at x2: 67 stops
#   (42 right), 25 timeouts (1 within 3 m), 28 contacts.
#   The 40 failed timeouts at x1, given twice the time: 6 successes, 6 wrong stops, 5 contacts,
#   23 still out of time. So time is not the lever: even a free doubling wins +4.2 points, and
#   more than half of the lost searches do not find the target in twice the time.

# 09:10 UTC, DECLARED before any run: the slot walker memory's second look (the first, 16:56 UTC
# on 2026-12-24 over val 1960..2279: dSR +1.9 [-2.8, +6.6], dCol -3.1 [-6.9, +0.6], not met).
# VLN `stream` with the seek front-end, shipped stack, fast planner, on FRESH val 4080..4319
# (240 episodes, never used): arm A the shipped stack, arm B the same with SLOT_WALKERS=1
# (`planner.slot_walker_memory`), both run now at this commit. Rule, as for every second look:
# met iff (1) on this block alone dSR >= 0, dCol <= 0, and one of the two paired 95 % CIs
# excludes 0 in the better direction, AND (2) the same over this block and the first pooled
# (560 paired). Met: `planner.slot_walker_memory` becomes the default, and its one test shot is
# both arms on VLN test episodes never used, 200200..200399 (the next session, if this one has
# no time left). Not met: it stays opt-in, no test shot.
for off in 4080 4200; do
  PLANNER=fast $py docs/recipes/2026-12-24g/vln_eval.py seek 120 $off $V/val_${off}_shipped.json val > $V/val_${off}_shipped.log &
  SLOT_WALKERS=1 PLANNER=fast $py docs/recipes/2026-12-24g/vln_eval.py seek 120 $off $V/val_${off}_walkers.json val > $V/val_${off}_walkers.log &
done
wait
# 09:52 UTC: the four arm processes paused (SIGSTOP) while the fresh-clone CI ran on the two
# cores, then resumed (SIGCONT); the runs are driven by the simulated clock, so a pause changes
# no episode. Nothing was read from either arm.
# 10:30 UTC: the four arm processes stopped (SIGTERM) when the session's time ran out: arm A
# has 205 of the 240 episodes (4080..: 103, 4200..: 102), arm B 201 (96, 105). NOT READ. The next
# session runs only the missing episodes into new logs beside these (each episode is seeded by
# its own index) and reads both arms together under the rule above:
#   V=docs/results/f3_val/2026-12-25
#   python docs/recipes/2026-12-22/paired_logs.py <(cat $V/val_{4080,4200}_shipped*.log) <(cat $V/val_{4080,4200}_walkers*.log)
#   and pooled with the first look: A += 2026-12-24d val_{1960,2060}_shipped.log, val_{2160,2220}_pace10.log;
#   B += 2026-12-24g val_{1960,2040,2120,2200}_walkers.log.
# 10:48 UTC (the next session), the missing episodes of both arms run into new logs beside the
# stopped ones, at 982f641 (no code change since the arms started), each list written by
# comparing a log's first column with its range:
#   arm A: rest_4080_shipped.txt (17: 4183..4199), rest_4200_shipped.txt (18: 4302..4319)
#   arm B: rest_4080_walkers.txt (24: 4176..4199), rest_4200_walkers.txt (15: 4305..4319)
for off in 4080 4200; do
  EPISODES=$V/rest_${off}_shipped.txt PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_${off}_shipped_rest.json val > $V/val_${off}_shipped_rest.log &
  EPISODES=$V/rest_${off}_walkers.txt SLOT_WALKERS=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_${off}_walkers_rest.json val > $V/val_${off}_walkers_rest.log &
done
wait
# 11:01 UTC read (240 paired each arm; the first look's 320 reproduce +1.9 [-2.8, +6.6] / -3.1 [-6.9, +0.6]):
cat $V/val_{4080,4200}_shipped*.log > /tmp/A.log; cat $V/val_{4080,4200}_walkers*.log > /tmp/B.log
$py docs/recipes/2026-12-22/paired_logs.py /tmp/A.log /tmp/B.log
#   block:  SR A 30.0  B 25.4  B-A -4.6 [-9.6, +0.0]; Col A 12.5  B 12.1  B-A -0.4 [-4.2, +3.3]; 12 up, 23 down
#   pooled (560): SR A 32.5  B 31.6  B-A -0.9 [-4.3, +2.3]; Col A 13.0  B 11.1  B-A -2.0 [-4.6, +0.7]
# NOT MET (the block's dSR is below 0, and neither CI excludes 0 in the better direction).
# `planner.slot_walker_memory` stays opt-in (off by default); no test shot.
