# Session of 2026-12-21 18:53 UTC: the seek front-end as sparkd code (sparkd.models.seeker,
# reasoner.front_end: seek). One torch thread per process, two at a time on the two cores.
# VAL for every check; the TEST split once (written down first in docs/models.md).
mkdir -p /tmp/fe
# 0. the sparkd front-end reproduces the 2026-12-21c recipe (seek_stream.py) state for state on
#    instructions that name the target's colour (val 8781, 8784..8788: identical rows)
# 1. fresh val 9130..9209: the front-end against the shipped stream, paired
for o in 9130 9170; do python docs/recipes/2026-12-21d/vln_eval.py seek 40 $o /tmp/fe/seek_$o.json > /tmp/fe/seek_$o.log & done; wait
for o in 9130 9170; do python docs/recipes/2026-12-21d/vln_eval.py vlm 40 $o /tmp/fe/vlm_$o.json > /tmp/fe/vlm_$o.log & done; wait
python docs/recipes/2026-12-21b/paired.py /tmp/fe/vlm_9130.json,/tmp/fe/vlm_9170.json /tmp/fe/seek_9130.json,/tmp/fe/seek_9170.json
# 2. TEST, once: the front-end on test 0..199, paired with the shipped stream of 2026-12-21c
for o in 0 100; do python docs/recipes/2026-12-21d/vln_eval.py seek 100 $o /tmp/fe/test_seek_$o.json test > /tmp/fe/test_seek_$o.log & done; wait
python docs/recipes/2026-12-21b/paired.py docs/results/f3_test/test_vln_stream_2026-12-21c.json /tmp/fe/test_seek_0.json,/tmp/fe/test_seek_100.json
# 3. the same front-end through the daemon's processes (lockstep benchmark)
sparkd bench --task vln --methods stream --modes idealized,realistic --front-end seek --episodes 20 --out runs/seek_bench
# 4. fresh val 9210..9289: a stop that needs the object's identity over the approach (the mean
#    P(visible) of the last views of the estimate), against the shipped front-end, paired
for o in 9210 9250; do python docs/recipes/2026-12-21d/vln_eval.py seek 40 $o /tmp/fe/seek_$o.json > /tmp/fe/seek_$o.log &
  python docs/recipes/2026-12-21d/identity_stop.py 40 $o /tmp/fe/ident_$o.json > /tmp/fe/ident_$o.log & done; wait
python docs/recipes/2026-12-21b/paired.py /tmp/fe/seek_9210.json,/tmp/fe/seek_9250.json /tmp/fe/ident_9210.json,/tmp/fe/ident_9250.json
