# Session of 2026-12-18 06:07 UTC: the exact commands (one torch thread). VAL split only.

# WalkerWatch (sparkd/models/walkers.py, WatchConfig defaults) on the 11 val episodes in which the
# shipped s1 ends in a pedestrian contact (docs/results/f3_val/val_s1_2026-12-18b_contacts.json),
# merged into docs/results/f3_val/val_s1_2026-12-18c_walkers_contacts11.json
python docs/recipes/2026-12-18c/walkers_eval.py 1,30,60,61,64,70 /tmp/wc_a.json
python docs/recipes/2026-12-18c/walkers_eval.py 81,93,101,114,115 /tmp/wc_b.json

# the same on val 0..119 in two halves, stopped after 59 episodes (val 0..26, 60..91): clearly
# worse; merged into docs/results/f3_val/val_s1_2026-12-18c_walkers_partial.json
python docs/recipes/2026-12-18c/walkers_eval.py 0..60 /work/data_cp/wv_0.json
python docs/recipes/2026-12-18c/walkers_eval.py 60..120 /work/data_cp/wv_60.json
# paired bootstrap against the shipped s1 on the same episodes
python docs/recipes/2026-12-18/paired.py docs/results/f3_val/val_s1_2026-12-18b_contacts.json \
  docs/results/f3_val/val_s1_2026-12-18c_walkers_partial.json

# the shipped s1 on val seeds 5000..5119, which no session used for a choice (how optimistic the
# much-used val 0..119 has become); merged into docs/results/f3_val/val_s1_2026-12-18c_fresh5000.json
python docs/recipes/2026-12-18b/contacts.py 60 5000 /work/data_cp/fresh_0.json
python docs/recipes/2026-12-18b/contacts.py 60 5060 /work/data_cp/fresh_60.json
