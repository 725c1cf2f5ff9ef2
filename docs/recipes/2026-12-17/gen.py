"""python gen.py N OFFSET OUT DISTRACTED_SHARE [POLICY]: PointNav train data (DART expert, or DAgger with POLICY "" = the shipped planner)."""

import json
import logging
import sys

from sparkd.train.data import DataSettings, generate

logging.basicConfig(level=logging.INFO)
n, off, out, share = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
policy = sys.argv[5] if len(sys.argv) > 5 else None
st = DataSettings(distracted_share=share, seed=11, policy=policy if policy != "none" else None)
print(json.dumps(generate("pointnav", "train", n, out, seed_offset=off, workers=1, settings=st)))
