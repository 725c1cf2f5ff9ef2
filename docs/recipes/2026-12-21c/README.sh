# Session of 2026-12-21 16:33 UTC: the exact commands (one torch thread each, two at a time on the
# two cores). VAL split for every choice and diagnostic; the TEST split once, with nothing chosen on it.
mkdir -p /tmp/st /tmp/ss /tmp/s1d

# 1. s1: would a larger stop radius save the episodes that end near the goal? Fresh val PointNav
#    7000..7099, per-tick records, then an exact replay of radii 0.6..1.0 (a stop only cuts a run short)
python docs/recipes/2026-12-21c/stop_trace.py 50 7000 /tmp/st/v7000.json > /tmp/st/v7000.log
python docs/recipes/2026-12-21c/stop_trace.py 50 7050 /tmp/st/v7050.json > /tmp/st/v7050.log
python docs/recipes/2026-12-21c/stop_sim.py /tmp/st/v7000.json,/tmp/st/v7050.json 0.6 0.7 0.8 0.9 0.95 1.0
#    pictures of single episodes (map, path, last route): what the near-goal timeouts are
python docs/recipes/2026-12-21c/s1_trace.py /tmp/s1d 5046 5056 5060 5062 5106 5044

# 2. VLN: the perception front-end of 2026-12-21b as the reasoner's answer, teacher-forced through
#    the shipped VLM, slots by bridge A, fresh val 8780..8859 (cycles back to back, as run_vln now)
python docs/recipes/2026-12-21c/seek_stream.py 40 8780 /tmp/ss/seek_8780.json > /tmp/ss/seek_8780.log
python docs/recipes/2026-12-21c/seek_stream.py 40 8820 /tmp/ss/seek_8820.json > /tmp/ss/seek_8820.log
#    the same with the shipped bridge (trained on the VLM's own answers)
python docs/recipes/2026-12-21c/seek_stream.py 40 8780 /tmp/ss/seekship_8780.json sparkd/assets/bridge > /tmp/ss/seekship_8780.log
python docs/recipes/2026-12-21c/seek_stream.py 40 8820 /tmp/ss/seekship_8820.json sparkd/assets/bridge > /tmp/ss/seekship_8820.log
#    the shipped `stream` on the same episodes, with the fixed schedule and with the old one
python docs/recipes/2026-12-21c/stream_eval.py 40 8780 /tmp/ss/stream_8780.json
python docs/recipes/2026-12-21c/stream_eval.py 40 8820 /tmp/ss/stream_8820.json
python docs/recipes/2026-12-21c/stream_eval.py 40 8780 /tmp/ss/overlap_8780.json val "" overlap
python docs/recipes/2026-12-21c/stream_eval.py 40 8820 /tmp/ss/overlap_8820.json val "" overlap
#    the same front-end driving the planner by point goals (2026-12-21b's mask_seek)
D=docs/results/candidates_2026-12-21b/mask_detector/model.safetensors
python docs/recipes/2026-12-21b/mask_seek.py $D 40 8780 /tmp/ss/mask_8780.json
python docs/recipes/2026-12-21b/mask_seek.py $D 40 8820 /tmp/ss/mask_8820.json
python docs/recipes/2026-12-21b/paired.py /tmp/ss/stream_8780.json,/tmp/ss/stream_8820.json \
  /tmp/ss/overlap_8780.json,/tmp/ss/overlap_8820.json /tmp/ss/seek_8780.json,/tmp/ss/seek_8820.json \
  /tmp/ss/seekship_8780.json,/tmp/ss/seekship_8820.json /tmp/ss/mask_8780.json,/tmp/ss/mask_8820.json

#    80 more fresh val episodes, 8860..8939, for the front-end through the slots against `stream`
python docs/recipes/2026-12-21c/seek_stream.py 40 8860 /tmp/ss/seek_8860.json > /tmp/ss/seek_8860.log
python docs/recipes/2026-12-21c/seek_stream.py 40 8900 /tmp/ss/seek_8900.json > /tmp/ss/seek_8900.log
python docs/recipes/2026-12-21c/stream_eval.py 40 8860 /tmp/ss/stream_8860.json
python docs/recipes/2026-12-21c/stream_eval.py 40 8900 /tmp/ss/stream_8900.json
python docs/recipes/2026-12-21b/paired.py \
  /tmp/ss/stream_8780.json,/tmp/ss/stream_8820.json,/tmp/ss/stream_8860.json,/tmp/ss/stream_8900.json \
  /tmp/ss/seek_8780.json,/tmp/ss/seek_8820.json,/tmp/ss/seek_8860.json,/tmp/ss/seek_8900.json

# 3. TEST, once: the shipped `stream` with the fixed run_vln on 200 test episodes (the F3 figure)
python docs/recipes/2026-12-21c/stream_eval.py 100 0 /tmp/ss/test_stream_0.json test
python docs/recipes/2026-12-21c/stream_eval.py 100 100 /tmp/ss/test_stream_100.json test
python docs/recipes/2026-12-21b/paired.py /tmp/ss/test_stream_0.json,/tmp/ss/test_stream_100.json
