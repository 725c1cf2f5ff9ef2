#!/usr/bin/env bash
# Session of 2026-12-23 19:11 UTC: should the fast planner be the shipped default?
#
# The default planner misses the ≤ 20 ms cycle target on today's host by 0.4–0.8 ms (its dense
# layers already run at the core's float32 FMA peak) and the one-worker ≥ 2× realistic target
# with it (1.97×); the fast planner (`planner.variant: fast`, distilled 2026-12-18) takes 0.65×
# of its time. On PointNav s1 it is within noise of the default on three paired blocks
# (val −0.8, val +5.0, test −3.0). VLN with it has not been measured. Nothing is trained.
#
# Rule, written at 19:13 UTC before either arm was run: on fresh val VLN offsets 1640..1759
# (120 paired episodes; `stream`, the shipped seek front-end, in-process `run_vln`, 0.15 s
# prefill + 0.03 s per token), the fast planner becomes the shipped default only if its paired
# ΔSR (fast − default) ≥ −2.5 points and its ΔCol ≤ +2.5 points (point estimates: no worse by
# more than three episodes in 120; the CI cannot show equivalence at this size, and the gain
# sought is speed, which is measured apart). Otherwise the default stays and the fast planner
# stays opt-in. One block only, whatever it says.
set -euo pipefail
py=.venv/bin/python
D=docs/recipes/2026-12-23b
R=docs/results/f3_val/2026-12-23b
mkdir -p runs/fastvln "$R"
# the two arms side by side on the 2 cores (the run used a copy of 2026-12-22c/vln_eval.py with
# the PLANNER option, since folded into that script; "default" is the wide planner's old name)
PLANNER=default $py docs/recipes/2026-12-22c/vln_eval.py seek 120 1640 $R/vln_seek_default_1640.json > runs/fastvln/default.log &
PLANNER=fast $py docs/recipes/2026-12-22c/vln_eval.py seek 120 1640 $R/vln_seek_fast_1640.json > runs/fastvln/fast.log
wait
$py docs/recipes/2026-12-22/paired_logs.py runs/fastvln/default.log runs/fastvln/fast.log
# 20:01 UTC read (120 paired; A = default, B = fast): SR 25.8 vs 23.3, ΔSR −2.5 [−10.8, +5.8]
# (12 up, 15 down); Col 18.3 vs 18.3, ΔCol +0.0 [−6.7, +6.7]; ends A 51 stop / 47 timeout /
# 22 contact, B 55 / 43 / 22. The rule is met, at its boundary (ΔSR = −2.5 exactly, ΔCol 0):
# the fast planner becomes the shipped default of the daemon and the benchmark
# (`planner.variant: fast`); the wide one stays as `planner.variant: wide`.

# 20:08 UTC, the one test shot for the new default, declared before it runs and reported whatever
# it says: the shipped s1 stack with the fast planner on test PointNav 200000..200199 (the
# episodes of docs/results/f3_test/test_s1_pace13_{0,100}.json, the wide planner, and of
# test_pathfollower.json), τ* by the critic and, for the critic ablation, by a random pick.
R2=docs/results/f3_test/2026-12-23b
mkdir -p $R2
$py $D/pn_eval.py 200 0 $R2/test_s1_fast.json test variant=fast > runs/fastvln/test_s1_fast.log &
$py $D/pn_eval.py 200 0 $R2/test_s1_fast_random.json test variant=fast select=random > runs/fastvln/test_s1_fast_random.log
wait
$py docs/recipes/2026-12-14/paired_test.py \
  wide=docs/results/f3_test/test_s1_pace13_0.json,docs/results/f3_test/test_s1_pace13_100.json \
  fast=$R2/test_s1_fast.json fast_random=$R2/test_s1_fast_random.json \
  pathfollower=docs/results/f3_test/test_pathfollower.json \
  --pairs fast-wide fast-fast_random fast-pathfollower

# The wide planner on the same 200 test episodes at this commit (the stack around the planner
# changed since the 2026-12-18 files above, in opt-in parts only, so the two should agree; this is
# the paired arm), in two halves side by side; then the VLN checks of F3 with the fast planner.
$py $D/pn_eval.py 100 0 runs/fastvln/test_s1_wide_0.json test variant=wide > runs/fastvln/test_s1_wide_0.log &
$py $D/pn_eval.py 100 100 runs/fastvln/test_s1_wide_100.json test variant=wide > runs/fastvln/test_s1_wide_100.log
wait
$py docs/recipes/2026-12-14/paired_test.py \
  wide=runs/fastvln/test_s1_wide_0.json,runs/fastvln/test_s1_wide_100.json \
  fast=$R2/test_s1_fast.json --pairs fast-wide
$py $D/vln_checks.py fast $R2/test_vln_checks_fast.json
# 20:31 UTC read (the fast arms): s1 fast 67.0 [60.5, 73.5], Col 16.5; random pick 60.0, Col 26.0;
# critic − random Col −9.5 [−15.5, −3.5]; fast − pathfollower Col −31.0 [−38.5, −23.5].
# 20:44 UTC read (the wide arm at this commit): 67.5 [61.0, 74.0], Col 14.5; fast − wide SR −0.5
# [−6.5, +5.0], Col +2.0 [−3.0, +7.0]; wide now − wide 2026-12-18 +2.5 [+0.5, +5.0] (5 episodes).
# 20:47 UTC read (VLN checks, fast): sensitivity 85.9 % (110 pairs × 2); early intent 90 / 91 /
# 95 / 96 % at 1/8, 1/4, 1/2, 3/4.

# Speed, nothing else running (docs/performance.md "2026-12-23 20:02 UTC"):
for v in wide fast; do
  SPARKD_PLANNER__VARIANT=$v $py benchmarks/bench_speed.py --episodes 4 --no-compute-ahead --json runs/perf/bs_${v}_off.json
  SPARKD_PLANNER__VARIANT=$v $py benchmarks/bench_speed.py --episodes 4 --json runs/perf/bs_${v}_on.json
done
$py benchmarks/models.py --repeats 100 --json runs/perf/models_2026-12-23c.json
make demo  # then: rm -rf docs/results/quick && cp -r runs/demo docs/results/quick

# 21:21 UTC, declared before it runs, a measurement with no choice attached: VLN `stream` with the
# seek front-end and the fast planner on test 200000..200099 (the episodes of
# docs/results/f3_test/vln_seek_directlos_2026-12-22b_0.json, the wide planner), in two halves.
PLANNER=fast $py docs/recipes/2026-12-22c/vln_eval.py seek 50 0 $R2/test_vln_seek_fast_0.json test > $R2/test_vln_seek_fast_0.log &
PLANNER=fast $py docs/recipes/2026-12-22c/vln_eval.py seek 50 50 $R2/test_vln_seek_fast_50.json test > $R2/test_vln_seek_fast_50.log
wait
# 21:33 UTC read: fast 30.0 % [21, 39], Col 13.0 (ends 58 stop / 29 timeout / 13 contact); the
# wide planner's file of 2026-12-22b on the same 100: 23.0 %, Col 16.0; paired fast − wide +7.0
# [0.0, +14.0] (11 up, 4 down), Col −3.0 [−9, +3] (10 000 resamples, seed 0). The wide arm is of
# another commit, and not rerun here.
