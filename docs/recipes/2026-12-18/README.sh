# Session of 2026-12-18 01:24 UTC: the exact commands (one torch thread each, two at a time on
# the two cores). VAL split for the choice; the TEST split once, after it.

# s1 with tau* retimed along its own path (PointNav pace), val 0..119 in two halves, paired with
# the shipped s1 of docs/results/f3_val/val_s1_2026-12-17_shipped.json (same episodes)
python docs/recipes/2026-12-18/pace_eval.py 60 0 /tmp/pace/p13_0.json 1.3 > /tmp/pace/p13_0.log
python docs/recipes/2026-12-18/pace_eval.py 60 60 /tmp/pace/p13_60.json 1.3 > /tmp/pace/p13_60.log
# the next pace up, val 0..59
python docs/recipes/2026-12-18/pace_eval.py 30 0 /tmp/pace/p15_0.json 1.5 > /tmp/pace/p15_0.log
python docs/recipes/2026-12-18/pace_eval.py 30 30 /tmp/pace/p15_30.json 1.5 > /tmp/pace/p15_30.log
# paired bootstrap against the shipped s1 (5000 resamples)
python docs/recipes/2026-12-18/paired.py docs/results/f3_val/val_s1_2026-12-17_shipped.json \
  docs/results/f3_val/val_s1_2026-12-18_pace13.json
