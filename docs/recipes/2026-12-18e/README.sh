# Session of 2026-12-18 10:51 UTC: the exact commands (one torch thread). VAL split only; code 0f6289b.
# Fresh val seeds: 6200..6399 for the first answers, 6000..6019 for the look at the VLM's answers (and for designing the explorer),
# 6100..6139 for the paired comparison (no choice was made on them before).

# 1. what the VLM says during whole VLN episodes, beside the privileged labels it was trained on
python docs/recipes/2026-12-18e/vln_labels.py 20 6000 docs/results/f3_val/val_vln_labels_2026-12-18e_fresh6000.json
python docs/recipes/2026-12-18e/visibility.py docs/results/f3_val/val_vln_labels_2026-12-18e_fresh6000.json
# the VLM's first "head ..." vs the instruction's stated direction and vs its label (printed only)
python docs/recipes/2026-12-18e/stated_direction.py 200 6200

# 2. stream vs stream + frontier search on the robot's own map, and both with a privileged stop,
#    40 paired episodes; each mode ran as two processes of 20, then merged. (`stream` and
#    `explore` ran before the `explore_oracle` mode and ruff format were added to the script; the
#    code they ran is otherwise the same.) The privileged stop for plain `stream` is the previous
#    session's recipe.
D=/work/data_cp/t18e
R=docs/results/f3_val
for mode in stream explore explore_oracle; do
  python docs/recipes/2026-12-18e/vln_explore.py $mode 20 6100 $D/${mode}_6100.json &
  python docs/recipes/2026-12-18e/vln_explore.py $mode 20 6120 $D/${mode}_6120.json
  wait
  python docs/recipes/2026-12-18e/merge.py $R/val_vln_${mode}_2026-12-18e_fresh6100.json \
    $D/${mode}_6100.json $D/${mode}_6120.json
done
python docs/recipes/2026-12-18d/vln_depth_stop.py oracle 20 6100 $D/so_6100.json &
python docs/recipes/2026-12-18d/vln_depth_stop.py oracle 20 6120 $D/so_6120.json
wait  # rows of both joined into $R/val_vln_stream_oracle_2026-12-18e_fresh6100.json
# paired bootstrap on the 40 episodes
python docs/recipes/2026-12-18/paired.py $R/val_vln_stream_2026-12-18e_fresh6100.json $R/val_vln_explore_2026-12-18e_fresh6100.json
python docs/recipes/2026-12-18/paired.py $R/val_vln_stream_2026-12-18e_fresh6100.json $R/val_vln_explore_oracle_2026-12-18e_fresh6100.json
python docs/recipes/2026-12-18/paired.py $R/val_vln_explore_2026-12-18e_fresh6100.json $R/val_vln_explore_oracle_2026-12-18e_fresh6100.json
python docs/recipes/2026-12-18/paired.py $R/val_vln_stream_2026-12-18e_fresh6100.json $R/val_vln_stream_oracle_2026-12-18e_fresh6100.json
python docs/recipes/2026-12-18/paired.py $R/val_vln_stream_oracle_2026-12-18e_fresh6100.json $R/val_vln_explore_oracle_2026-12-18e_fresh6100.json
