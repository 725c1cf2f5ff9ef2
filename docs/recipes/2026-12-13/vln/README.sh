#!/usr/bin/env bash
# Reproduce the vln2 session (train split for data, val split for all checks). One heavy process
# at a time, torch 1 thread. Logs: data/vln2/*.log.
set -euo pipefail
PY=.venv/bin/python
# 1. contrastive pairs (train specs 20000.., 30 random poses each): 3200 pairs / 6400 samples, 494 s
$PY -m sparkd.train.contrast --pairs 3200 --poses-per-spec 30 --out data/vln2/contrast.npz > data/vln2/gen.log 2>&1
# 2. VLM: shipped -> a -> b -> c -> d (each run fine-tunes the previous one)
$PY data/vln2/train_vlm.py --init "" --steps 1200 --lr 5e-4 --out data/vln2/vlm_a > data/vln2/train_vlm_a.log 2>&1
$PY data/vln2/train_vlm.py --init data/vln2/vlm_a --steps 2500 --lr 1e-3 --head-w 3 --out data/vln2/vlm_b > data/vln2/train_vlm_b.log 2>&1
$PY data/vln2/train_vlm.py --init data/vln2/vlm_b --steps 1000 --lr 1e-3 --head-w 5 --frac 0.8 --out data/vln2/vlm_c > data/vln2/train_vlm_c.log 2>&1
$PY data/vln2/train_vlm.py --init data/vln2/vlm_c --steps 3300 --lr 1e-3 --head-w 5 --frac 0.8 --out data/vln2/vlm_d > data/vln2/train_vlm_d.log 2>&1
$PY data/vln2/train_vlm.py --init data/vln2/vlm_d --steps 1500 --lr 7e-4 --head-w 5 --frac 0.8 --out data/vln2/vlm_e > data/vln2/train_vlm_e.log 2>&1
rm -rf data/vln2/vlm && cp -r data/vln2/vlm_e data/vln2/vlm   # selected VLM
# 3. bridges on the frozen new VLM, planner FROZEN = data/cand2/planner_final (existed at 19:41)
P=data/cand2/planner_final
$PY data/vln2/train_bridge.py --vlm data/vln2/vlm --planner $P --kind xattn --steps 400 --hidden-cache data/vln2/hidden_vlm.npz --out data/vln2/bridge > data/vln2/train_bridge.log 2>&1
$PY data/vln2/train_bridge.py --vlm data/vln2/vlm --planner $P --kind xattn --steps 1500 --hidden-cache data/vln2/hidden_vlm.npz --out data/vln2/bridge_1500 > data/vln2/train_bridge_1500.log 2>&1
$PY data/vln2/train_bridge.py --vlm data/vln2/vlm --planner $P --kind meanpool --steps 400 --hidden-cache data/vln2/hidden_vlm.npz --out data/vln2/bridge_meanpool > data/vln2/train_bridge_meanpool.log 2>&1
# 4. val checks
$PY data/vln2/eval.py --json data/vln2/eval_shipped.json > data/vln2/eval_shipped.log 2>&1
$PY data/vln2/eval.py --planner $P --json data/vln2/eval_shipped_pfinal.json > data/vln2/eval_shipped_pfinal.log 2>&1
$PY data/vln2/eval.py --vlm data/vln2/vlm --bridge data/vln2/bridge --planner $P --json data/vln2/eval_new400.json > data/vln2/eval_new400.log 2>&1
$PY data/vln2/eval.py --vlm data/vln2/vlm --bridge data/vln2/bridge_1500 --planner $P --json data/vln2/eval_new1500.json > data/vln2/eval_new1500.log 2>&1
$PY data/vln2/eval.py --vlm data/vln2/vlm --bridge data/vln2/bridge_meanpool --kind meanpool --planner $P --json data/vln2/eval_new_meanpool.json > data/vln2/eval_new_meanpool.log 2>&1
timeout 480 $PY data/vln2/eval.py --vlm data/vln2/vlm --bridge data/vln2/bridge --planner $P --stream 8 --json data/vln2/eval_new_stream.json > data/vln2/eval_new_stream.log 2>&1
# direction_check visibility statistics of the 60 val specs: /tmp/dc_stats.py logic, copied to data/vln2/dc_stats.py
