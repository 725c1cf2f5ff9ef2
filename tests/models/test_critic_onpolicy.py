"""On-policy critic / DAgger data: the planner drives, the expert relabels, the critic's candidates
are the planner's own samples with privileged safety values."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from tiny_planner import TINY, TINY_CRITIC

from sparkd.models.critic import SafetyCritic, SafetyCriticNet
from sparkd.models.planner import FlowPlanner, FlowPlannerNet


@pytest.mark.slow
def test_policy_rollout_records_the_planners_own_candidates(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sparkd.sim.episodes import make_episodes
    from sparkd.train import data

    torch.manual_seed(0)
    tiny = FlowPlanner(FlowPlannerNet(TINY), SafetyCritic(SafetyCriticNet(TINY_CRITIC)))
    seen: list[np.ndarray] = []
    plan = tiny.plan

    def spy(*a: object, **kw: object) -> object:
        res = plan(*a, **kw)  # type: ignore[arg-type]
        seen.append(res.candidates)
        return res

    monkeypatch.setattr(tiny, "plan", spy)
    monkeypatch.setitem(data._POLICIES, "tiny", tiny)
    spec = make_episodes("pointnav", "train", 1, seed_offset=3)[0]
    d = data.rollout(spec, data.DataSettings(policy="tiny", beta=0.0), 0)
    n = len(d["t"])
    assert n >= 1 and d["cand"].shape == (n, data.N_CRITIC, 12, 3)
    assert np.isfinite(d["value"]).all() and d["traj"].shape == (n, 12, 3)
    own = {np.asarray(c, np.float16).tobytes() for c in seen}
    assert all(c.tobytes() in own for c in d["cand"])  # every recorded set is a planner sample
