# Session of 2026-12-18 03:28 UTC: the exact commands (one torch thread). VAL split only.

# s1 with the pace raised to 1.6 where the depth frame shows no obstacle within 2.0 m (else the
# shipped 1.3), val 0..59 planned; stopped after 39 episodes (collisions +10.3 [2.6, 20.5]
# paired against docs/results/f3_val/val_s1_2026-12-18_pace13.json). The per-episode lines of
# its log were written to docs/results/f3_val/val_s1_2026-12-18b_clearpace_partial.json.
python docs/recipes/2026-12-18b/clear_pace.py 60 0 /work/data_cp/v1_0.json 1.3 1.6 2.0 > /work/data_cp/v1_0.log
# paired bootstrap against pace 1.3 on the same episodes
python docs/recipes/2026-12-18/paired.py docs/results/f3_val/val_s1_2026-12-18_pace13.json \
  docs/results/f3_val/val_s1_2026-12-18b_clearpace_partial.json

# where the shipped s1's pedestrian contacts come from (diagnostic), val 0..119 in two halves;
# merged into docs/results/f3_val/val_s1_2026-12-18b_contacts.json
python docs/recipes/2026-12-18b/contacts.py 60 0 /work/data_cp/ct_0.json > /work/data_cp/ct_0.log
python docs/recipes/2026-12-18b/contacts.py 60 60 /work/data_cp/ct_60.json > /work/data_cp/ct_60.log
