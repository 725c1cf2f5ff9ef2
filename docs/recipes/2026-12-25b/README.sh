#!/usr/bin/env bash
# Session of 2026-12-25 13:38 UTC. Commands in the order they ran; each "DECLARED" block was
# written with the time `date` printed and committed before the run it governs.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-25b
T=docs/results/f3_test/2026-12-25b
mkdir -p $V $T

# 13:40 UTC, a PARITY BUG in the in-process VLN loop. The daemon's planner process gives the
# motion-aware critic (shipped since 2026-12-16) the depth frame 0.5 s ago and the odometry since
# for EVERY goal (`sparkd/runtime/planner.py`: history.previous / push before planner.plan), and
# `run_pointnav` does too; `run_vln` never did, so in every in-process VLN run the critic saw
# "nothing moved" (the current depth as the previous frame, zero odometry). Fixed in
# `sparkd.train.evaluate.run_vln` (`critic_motion=True`, the default; False reproduces the old
# loop: val 4080 and 4081 give this morning's lines exactly, 7.68 timeout / 19.37 stop; with the
# fix 7.34 timeout / 3.70 stop). `run_vln(select="random")` added: the critic's ablation for
# slot goals, as `s1_random` is for PointNav.
#
# 13:48 UTC, DECLARED before any run: A CHOICE ON VAL. Whether slot goals keep the motion frame.
# VLN `stream` + seek front-end, shipped stack (PLANNER=fast), on FRESH val 4320..4479 (160
# episodes, never used): arm M = the daemon's behaviour (CRITIC_MOTION=1, now run_vln's default),
# arm S = the old loop (CRITIC_MOTION=0). M is what ships; it is replaced by S (the planner
# process would then drop the frame for slot goals) only if S - M has dSR >= 0, dCol <= 0 and
# one paired 95 % CI excluding 0 in S's favour (the rule for changing a default). Nothing else is
# read from these runs for a choice.
for off in 4320 4400; do
  CRITIC_MOTION=1 PLANNER=fast $py docs/recipes/2026-12-25b/vln_eval.py seek 80 $off $V/val_${off}_motion.json val > $V/val_${off}_motion.log &
  CRITIC_MOTION=0 PLANNER=fast $py docs/recipes/2026-12-25b/vln_eval.py seek 80 $off $V/val_${off}_still.json val > $V/val_${off}_still.log &
done
wait
cat $V/val_{4320,4400}_motion.log > /tmp/m.log; cat $V/val_{4320,4400}_still.log > /tmp/s.log
$py docs/recipes/2026-12-22/paired_logs.py /tmp/m.log /tmp/s.log
# 14:28 UTC read (160 paired, fresh val 4320..4479; A = M, the motion frame; B = S, the old loop):
#   SR: M 28.8  S 25.0  S-M -3.8 [-10.0, +1.9]     Col: M 12.5  S 17.5  S-M +5.0 [-1.2, +11.2]
#   flips 9 up, 15 down; ends M stop/timeout/contact 86/54/20, S 75/57/28.
# The rule for S is not met (S is worse on both counts, neither significant): M stays, the
# daemon's behaviour, and is run_vln's default.

# 14:28 UTC, DECLARED before any run: MEASUREMENTS with no choice attached, on VLN TEST episodes
# never used, 200200..200399 (200), paired, idealized, in-process run_vln at this commit:
#   arm A = the shipped stack (stream + seek front-end, PLANNER=fast, the critic with its motion
#           frame, as the daemon runs it);
#   arm B = the same with SELECT=random (tau* a random candidate: the critic's ablation; the
#           critic's scores are then used by nothing, the walker memory being off for slots).
# Read: (1) the F3 item "VLN stream SR >= 40 %": A's SR with its 95 % bootstrap CI, reported
# beside the 28.5 % [22.5, 34.5] of 200000..200199 (old loop); (2) the F3 item "choosing tau* by
# the critic lowers collisions compared with a random candidate (same run)" for slot goals:
# A - B Col with its 95 % paired bootstrap CI (paired_logs.py), met for VLN iff the CI lies below
# 0. The PointNav figure of 2026-12-25 07:56 (-3.0 [-7.0, +0.8]) stays final for s1. Both
# figures are final whatever they say: no extension, nothing changed on them.
# (14:38 UTC: the first launch passed OFFSET 200200 and stopped at once, "offset 200200 + n 100
# overflows": OFFSET counts from the split's first seed, so test 200200..200399 is OFFSET 200 and
# 300, and the logs' first column is that index. Relaunched at 14:39 UTC, nothing else changed.)
for off in 200 300; do
  PLANNER=fast $py docs/recipes/2026-12-25b/vln_eval.py seek 100 $off $T/test_${off}_critic.json test > $T/test_${off}_critic.log &
  SELECT=random PLANNER=fast $py docs/recipes/2026-12-25b/vln_eval.py seek 100 $off $T/test_${off}_random.json test > $T/test_${off}_random.log &
done
wait
cat $T/test_{200,300}_critic.log > /tmp/a.log; cat $T/test_{200,300}_random.log > /tmp/b.log
$py docs/recipes/2026-12-22/paired_logs.py /tmp/b.log /tmp/a.log
# 15:51 UTC read (200 paired, test 200200..200399; the arms ran at d923d05, 17064b6 only shares
# the plan call with run_pointnav; a fresh-clone CI ran beside them from 14:46 UTC, which slows
# but changes no episode: the runs are driven by the simulated clock):
#   SR:  random 27.0  shipped (critic) 25.0 [19.0, 31.0]   critic - random -2.0 [-8.5, +4.5]
#   Col: random 15.5  shipped 16.5                          critic - random +1.0 [-5.0, +7.0]
#   flips 19 up, 23 down; ends shipped stop/timeout/contact 89/80/31, random 87/80/33.
# (1) VLN stream SR 25.0 % [19.0, 31.0]: NOT MET (>= 40). (2) For slot goals the critic does not
# lower contacts against a random candidate: NOT MET. Both final, as declared.
