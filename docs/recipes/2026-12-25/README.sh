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
