"""Models of the dual system: VLM reasoner, hidden streamer, latent bridge, flow planner, critic.

Submodules import torch; import them explicitly (``from sparkd.models.planner import FlowPlanner``)
so that light parts of sparkd never pay for torch at import time.
"""
