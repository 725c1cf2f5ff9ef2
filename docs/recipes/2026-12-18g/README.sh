# Session of 2026-12-18 15:15 UTC: what the slots follow, a perfect-reasoner bound, and DAgger for
# the language path. VAL split only for every comparison (fresh seeds 8000..8039 and 8100..8159,
# fresh instruction pairs at offset 7500); data from the TRAIN split only. Nothing shipped changed.
set -e
PY=.venv/bin/python
R=docs/results/f3_val
D=/tmp/g
mkdir -p $D data/vln_dagger
# 0. data: data/distill/{vln,pn}_expert.npz from docs/recipes/2026-12-18f/README.sh step 1
# 1. VLN stream with the shipped VLM's answers, and with the privileged label answers
#    teacher-forced through it (a perfect-reasoner bound), shipped bridge: val 8000..8039
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 40 8000 $R/val_vln_bound_vlm_2026-12-18g_fresh8000.json
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py label 40 8000 $R/val_vln_bound_label_2026-12-18g_fresh8000.json
# 2. bridge A: the shipped bridge fine-tuned on the label answers' hidden states (frozen planner),
#    bridge B: the same with the planner's language path trained too (+ point-goal batches)
$PY docs/recipes/2026-12-18g/label_bridge.py $D/lb_a --steps 1000
$PY docs/recipes/2026-12-18g/label_bridge.py $D/lb_b --steps 1000 --planner
#    offline: τ* within 30° of the expert on held-out train samples (label / own answers)
$PY docs/recipes/2026-12-18g/follow_offline.py "" "" 300
$PY docs/recipes/2026-12-18g/follow_offline.py $D/lb_a/bridge "" 300
$PY docs/recipes/2026-12-18g/follow_offline.py $D/lb_b/bridge $D/lb_b/planner 300
#    closed loop with bridge A: own answers, label answers, label only while the target is in view
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 40 8000 $R/val_vln_bound_vlm_bridgeA_2026-12-18g_fresh8000.json $D/lb_a/bridge
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py label 40 8000 $R/val_vln_bound_label_bridgeA_2026-12-18g_fresh8000.json $D/lb_a/bridge
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py seen 20 8000 $D/seenA_8000.json $D/lb_a/bridge &
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py seen 20 8020 $D/seenA_8020.json $D/lb_a/bridge
wait
$PY docs/recipes/2026-12-18g/merge.py $R/val_vln_bound_seen_bridgeA_2026-12-18g_fresh8000.json $D/seenA_8000.json $D/seenA_8020.json
#    label answers drive, the VLM's own "stop" ends the episode (perfect direction, own stop)
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py route 20 8000 $D/routeA_8000.json $D/lb_a/bridge &
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py route 20 8020 $D/routeA_8020.json $D/lb_a/bridge
wait
$PY docs/recipes/2026-12-18g/merge.py $R/val_vln_bound_route_bridgeA_2026-12-18g_fresh8000.json $D/routeA_8000.json $D/routeA_8020.json
#    instruction sensitivity, both objects in view, 100 fresh val pairs: bridge A vs shipped
$PY docs/recipes/2026-12-15b/vis_val.py "" $D/lb_a/bridge $R/val_vis_bridgeA_2026-12-18g_fresh7500.json 100 val 7500
$PY docs/recipes/2026-12-15b/vis_val.py "" "" $R/val_vis_shipped_2026-12-18g_fresh7500.json 100 val 7500
# 3. DAgger for the language path: stream (shipped VLM, bridge A) drives 100 TRAIN episodes
#    (seeds 6000..6099), the expert takes over 1 s segments with p = beta, every reasoner cycle
#    labelled; fresh contrast pairs (train specs 0..)
$PY docs/recipes/2026-12-18g/vln_dagger.py 50 6000 data/vln_dagger/d_6000.npz $D/lb_a/bridge &
$PY docs/recipes/2026-12-18g/vln_dagger.py 50 6050 data/vln_dagger/d_6050.npz $D/lb_a/bridge
wait
$PY -m sparkd.train.contrast --pairs 2000 --poses-per-spec 30 --out data/vln_dagger/contrast.npz
#    VLM G: the shipped VLM fine-tuned on expert + DAgger samples (+ 50 % contrast pairs)
$PY docs/recipes/2026-12-18g/train_vlm_dagger.py data/vln_dagger/vlm_g --steps 2000
$PY docs/recipes/2026-12-18g/vlm_heldout.py "" data/vln_dagger/vlm_g
#    bridge G on VLM G's label hidden states, expert + DAgger states, frozen planner
$PY docs/recipes/2026-12-18g/label_bridge.py data/vln_dagger/g --vlm data/vln_dagger/vlm_g --dagger --steps 1000
# 4. closed loop, 60 fresh paired val episodes (8100..8159): shipped vs VLM G + bridge G
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 60 8100 $R/val_vln_vlm_2026-12-18g_fresh8100.json
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 30 8100 $D/vlmG_8100.json data/vln_dagger/g/bridge data/vln_dagger/vlm_g &
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 30 8130 $D/vlmG_8130.json data/vln_dagger/g/bridge data/vln_dagger/vlm_g
wait
$PY docs/recipes/2026-12-18g/merge.py $R/val_vln_vlmG_bridgeG_2026-12-18g_fresh8100.json $D/vlmG_8100.json $D/vlmG_8130.json
#    60 more paired episodes (8160..8219), appended to both files
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 60 8160 $D/vlm_8160.json &
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 60 8160 $D/vlmG_8160.json data/vln_dagger/g/bridge data/vln_dagger/vlm_g
wait
$PY docs/recipes/2026-12-18g/merge.py $R/val_vln_vlm_2026-12-18g_fresh8100.json $R/val_vln_vlm_2026-12-18g_fresh8100.json $D/vlm_8160.json
$PY docs/recipes/2026-12-18g/merge.py $R/val_vln_vlmG_bridgeG_2026-12-18g_fresh8100.json $R/val_vln_vlmG_bridgeG_2026-12-18g_fresh8100.json $D/vlmG_8160.json
# paired bootstrap
P=docs/recipes/2026-12-18g/paired.py
$PY $P $R/val_vln_bound_label_2026-12-18g_fresh8000.json $R/val_vln_bound_label_bridgeA_2026-12-18g_fresh8000.json
$PY $P $R/val_vln_bound_vlm_2026-12-18g_fresh8000.json $R/val_vln_bound_vlm_bridgeA_2026-12-18g_fresh8000.json
$PY $P $R/val_vln_bound_vlm_bridgeA_2026-12-18g_fresh8000.json $R/val_vln_bound_label_bridgeA_2026-12-18g_fresh8000.json
$PY $P $R/val_vln_bound_vlm_bridgeA_2026-12-18g_fresh8000.json $R/val_vln_bound_seen_bridgeA_2026-12-18g_fresh8000.json
$PY $P $R/val_vln_bound_vlm_bridgeA_2026-12-18g_fresh8000.json $R/val_vln_bound_route_bridgeA_2026-12-18g_fresh8000.json
$PY $P $R/val_vln_bound_label_bridgeA_2026-12-18g_fresh8000.json $R/val_vln_bound_route_bridgeA_2026-12-18g_fresh8000.json
$PY $P $R/val_vln_vlm_2026-12-18g_fresh8100.json $R/val_vln_vlmG_bridgeG_2026-12-18g_fresh8100.json
