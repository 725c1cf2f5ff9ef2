# Session of 2026-12-18 08:22 UTC: the exact commands (one torch thread). VAL split only; code 6dd2466.
# Both runs are paired with the shipped s1 on the same fresh val seeds 5000..5119
# (docs/results/f3_val/val_s1_2026-12-18c_fresh5000.json, the previous session's run; no choice had
# been made on these seeds before this session).

# 1. sampling temperature 0.7 (FlowPlanner.noise_scale; shipped 1.0)
python docs/recipes/2026-12-18d/temperature.py 60 5000 /work/data_cp/t18d/t07_5000.json 0.7
python docs/recipes/2026-12-18d/temperature.py 60 5060 /work/data_cp/t18d/t07_5060.json 0.7
python docs/recipes/2026-12-18d/merge.py docs/results/f3_val/val_s1_2026-12-18d_temp07_fresh5000.json \
  "..." /work/data_cp/t18d/t07_5000.json /work/data_cp/t18d/t07_5060.json

# 2. pace 1.0 instead of 1.3 when the frame shows a person-high obstacle nearer than 2.5 m
python docs/recipes/2026-12-18d/people_pace.py 60 5000 /work/data_cp/t18d/pp25_5000.json 2.5
python docs/recipes/2026-12-18d/people_pace.py 60 5060 /work/data_cp/t18d/pp25_5060.json 2.5
python docs/recipes/2026-12-18d/merge.py docs/results/f3_val/val_s1_2026-12-18d_peoplepace25_fresh5000.json \
  "..." /work/data_cp/t18d/pp25_5000.json /work/data_cp/t18d/pp25_5060.json

# paired bootstrap against the shipped s1 on the same 120 episodes
python docs/recipes/2026-12-18/paired.py docs/results/f3_val/val_s1_2026-12-18c_fresh5000.json \
  docs/results/f3_val/val_s1_2026-12-18d_temp07_fresh5000.json
python docs/recipes/2026-12-18/paired.py docs/results/f3_val/val_s1_2026-12-18c_fresh5000.json \
  docs/results/f3_val/val_s1_2026-12-18d_peoplepace25_fresh5000.json

# 3. the planner speed A/B (old code in a worktree), then the absolute figures
git worktree add /tmp/old 78d1c5c
python docs/recipes/2026-12-18d/ab_attention.py /tmp/old 40
python benchmarks/models.py --repeats 100 --json runs/perf/models_2026-12-18d.json
python benchmarks/bench_speed.py --episodes 2 --json runs/perf/bench_speed_2026-12-18d.json

# 4. the teacher with a wider predicted-collision margin (default 0.05 m), same fresh seeds;
#    both files merged into docs/results/f3_val/val_expert_margin_2026-12-18d_fresh5000.json
python docs/recipes/2026-12-18d/expert_margin.py 120 5000 /work/data_cp/t18d/expert_m0.05.json 0.05
python docs/recipes/2026-12-18d/expert_margin.py 120 5000 /work/data_cp/t18d/expert_m0.25.json 0.25

# 5. VLN stream, shipped stop rule vs a privileged "perfect stop" oracle, fresh val 5000..5059
#    (the oracle ran as two processes, 5000.. and 5030..; rows merged from their logs into
#    docs/results/f3_val/val_vln_stop_oracle_2026-12-18d_fresh5000.json)
python docs/recipes/2026-12-18d/vln_depth_stop.py action 60 5000 /work/data_cp/t18d/vln_action.json
python docs/recipes/2026-12-18d/vln_depth_stop.py oracle 60 5000 /work/data_cp/t18d/vln_oracle.json
python docs/recipes/2026-12-18d/vln_depth_stop.py oracle 30 5030 /work/data_cp/t18d/vln_oracle_b.json
