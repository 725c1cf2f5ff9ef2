"""The built-in simulator: procedural scenes, ESDF and geodesics, episodes, rendering, world loop.

Import the submodules directly (`sparkd.sim.scenes`, `sparkd.sim.render`, ...); nothing heavy
happens at package import time.
"""
