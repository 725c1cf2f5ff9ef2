"""Which train seeds fail to build a World (default and 30 % distracted settings)."""

import sys

from sparkd.sim.config import SimSettings
from sparkd.sim.episodes import make_episode
from sparkd.sim.world import World, WorldSettings

s = SimSettings()
lo, _ = s.split_range("train")
a, b = int(sys.argv[1]), int(sys.argv[2])
for seed in range(a, b):
    spec = make_episode("pointnav", "train", lo + seed, s)
    for name, ws in (
        ("default", None),
        ("s03", WorldSettings(sim=SimSettings(ped_distracted_share=0.3))),
    ):
        try:
            World(spec, ws)
        except ValueError as e:
            print(seed, name, e, flush=True)
