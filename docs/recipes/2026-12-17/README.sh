# Session of 2026-12-17 22:53 UTC: the exact commands (one torch thread each, two at a time on
# the two cores). Logs went to /tmp/diag/ (the paths inside cmp.py); the per-episode results
# are in docs/results/f3_val/val_*_2026-12-17*.json. VAL split only; the test split was not used.

# s1 speed profile (tau* segment speeds vs executed speed, 6 val episodes)
python docs/recipes/2026-12-17/speed.py 6 0
# arrival time / path / speed per episode: the shipped s1 (val 0..39) and the privileged expert
# (val 0..119, the planner's teacher)
python docs/recipes/2026-12-17/arrive.py 40 0 s1 > /tmp/diag/arr_s1.log
python docs/recipes/2026-12-17/arrive.py 120 0 expert > /tmp/diag/arr_ex120.log
# the shipped s1, val 40..119 (with arr_s1.log: the 120-episode baseline)
python docs/recipes/2026-12-17/pn_eval.py 80 40 data/motion/val_base_40.json > /tmp/diag/val_base_40.log
# (refuted, stopped after 27 episodes) a 270-degree look-around before moving
python docs/recipes/2026-12-17/scan.py 120 0 /tmp/diag/scan270_0.json deg=270 > /tmp/diag/scan270.log

# train seeds that crashed World before the patrol fix (found: 8133)
python docs/recipes/2026-12-17/findbad.py 8000 8260
# planner data with 30 % distracted walkers: expert DART rollouts (train 8000..8259) and DAgger
# rollouts of the shipped planner (train 8300..8439)
python docs/recipes/2026-12-17/gen.py 260 8000 data/motion/expert_s03.npz 0.3
python docs/recipes/2026-12-17/gen.py 140 8300 data/motion/dagger_s03.npz 0.3 ""
# the motion-aware planner: stage 5 widened (with_motion), 1500 x 48, lr 3e-4, seed 5
python docs/recipes/2026-12-17/train_motion.py data/motion/planner_m 1500 3e-4 1 \
  data/motion/expert_s03.npz data/motion/dagger_s03.npz
python docs/recipes/2026-12-17/pn_eval.py 60 0 data/motion/val_m_0.json planner=data/motion/planner_m > /tmp/diag/val_m_0.log
python docs/recipes/2026-12-17/pn_eval.py 60 60 data/motion/val_m_60.json planner=data/motion/planner_m > /tmp/diag/val_m_60.log
# paired comparison against the 120-episode baseline (bootstrap, 5000 resamples)
python docs/recipes/2026-12-17/cmp.py /tmp/diag/val_m_0.log /tmp/diag/val_m_60.log
python docs/recipes/2026-12-17/cmp.py /tmp/diag/scan270.log
