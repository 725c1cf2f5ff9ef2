# Session of 2026-12-18 17:42 UTC: candidate G's test shot, what a VLN episode tells, and a
# perception-and-search bound. The bound and the task statistics use the VAL split only (fresh
# seeds 8300..8379; specs 0..199); the test split only for G's pre-registered shot.
set -e
PY=.venv/bin/python
R=docs/results/f3_val
C=docs/results/candidates_2026-12-18g
D=/tmp/h
mkdir -p $D
# 1. G's test shot (rule committed first, bbfbdd7): the standard suite's VLN rows with the set
SPARKD_REASONER__MODEL_PATH=$C/vlm SPARKD_REASONER__BRIDGE_CHECKPOINT=$C/bridge \
  SPARKD_REASONER__MEANPOOL_CHECKPOINT=$C/bridge_meanpool \
  .venv/bin/sparkd bench --suite standard --task vln --out runs/standard_vln_g
$PY docs/recipes/2026-12-15b/vis_val.py $C/vlm $C/bridge docs/results/f3_test/test_vis_candidate_g_2026-12-18h.json 110 test
$PY docs/recipes/2026-12-18h/paired_rows.py docs/results/standard/results.jsonl runs/standard_vln_g/results.jsonl \
  > $C/test_standard_vln/paired_vs_shipped.md
# 2. what the episodes tell (specs only, no model)
$PY docs/recipes/2026-12-18h/vln_task_info.py 200 0 > $R/val_vln_task_info_2026-12-18h.txt
# 3. the bound: perfect perception + frontier search (+ the stated direction), and shipped stream
for m in seek seek_hint; do
  $PY docs/recipes/2026-12-18h/vln_seek_bound.py $m 40 8300 $D/${m}_8300.json &
  $PY docs/recipes/2026-12-18h/vln_seek_bound.py $m 40 8340 $D/${m}_8340.json
  wait
  $PY docs/recipes/2026-12-18g/merge.py $R/val_vln_${m}_2026-12-18h_fresh8300.json $D/${m}_8300.json $D/${m}_8340.json
done
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 40 8300 $D/vlm_8300.json &
$PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 40 8340 $D/vlm_8340.json
wait
$PY docs/recipes/2026-12-18g/merge.py $R/val_vln_vlm_2026-12-18h_fresh8300.json $D/vlm_8300.json $D/vlm_8340.json
P=docs/recipes/2026-12-18g/paired.py
$PY $P $R/val_vln_seek_2026-12-18h_fresh8300.json $R/val_vln_seek_hint_2026-12-18h_fresh8300.json
$PY $P $R/val_vln_vlm_2026-12-18h_fresh8300.json $R/val_vln_seek_hint_2026-12-18h_fresh8300.json
# 4. a learned target detector (train split only; held out: the last 5 % of expert episodes and
#    d_6050) in place of the perfect perception, with and without its stop
$PY docs/recipes/2026-12-18h/target_detector.py 3000 $D/det.pt
for s in stop nostop; do
  $PY docs/recipes/2026-12-18h/vln_seek_detect.py $D/det.pt 40 8300 $D/sd_${s}_8300.json val $s &
  $PY docs/recipes/2026-12-18h/vln_seek_detect.py $D/det.pt 40 8340 $D/sd_${s}_8340.json val $s
  wait
done
$PY docs/recipes/2026-12-18g/merge.py $R/val_vln_seek_detect_2026-12-18h_fresh8300.json $D/sd_stop_8300.json $D/sd_stop_8340.json
$PY docs/recipes/2026-12-18g/merge.py $R/val_vln_seek_detect_nostop_2026-12-18h_fresh8300.json $D/sd_nostop_8300.json $D/sd_nostop_8340.json
$PY $P $R/val_vln_vlm_2026-12-18h_fresh8300.json $R/val_vln_seek_detect_2026-12-18h_fresh8300.json
$PY $P $R/val_vln_seek_hint_2026-12-18h_fresh8300.json $R/val_vln_seek_detect_2026-12-18h_fresh8300.json
# 5. four detections in a row instead of two to place the target, 40 more fresh val episodes
$PY docs/recipes/2026-12-18h/vln_seek_detect.py $D/det.pt 40 8400 $R/val_vln_seek_detect_streak2_2026-12-18h_fresh8400.json val stop 2 &
$PY docs/recipes/2026-12-18h/vln_seek_detect.py $D/det.pt 40 8400 $R/val_vln_seek_detect_streak4_2026-12-18h_fresh8400.json val stop 4
wait
$PY $P $R/val_vln_seek_detect_streak2_2026-12-18h_fresh8400.json $R/val_vln_seek_detect_streak4_2026-12-18h_fresh8400.json
