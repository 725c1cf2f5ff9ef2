"""Planner distillation: the student shares c_t with its teacher and learns to sample like it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from tiny_data import synthetic

from sparkd.models.bridge import BridgeConfig, LatentBridgeNet
from sparkd.models.planner import FlowPlanner, FlowPlannerNet, PlannerConfig, PointGoal
from sparkd.train.common import fit
from sparkd.train.distill import (
    SHARED_PREFIXES,
    distill_loss,
    distill_planner,
    point_condition,
    student_of,
)

TEACHER = PlannerConfig(d=32, enc_channels=(4, 8, 8, 32), n_layers=1, n_heads=2)


def _teacher() -> FlowPlannerNet:
    torch.manual_seed(0)
    net = FlowPlannerNet(TEACHER)
    torch.nn.init.normal_(net.traj_out.weight, std=0.5)  # a teacher whose field is not zero
    return net.eval()


def test_student_shares_the_condition_and_is_narrower() -> None:
    teacher = _teacher()
    student = student_of(teacher, width=16)
    assert student.cfg.vf_width == 16 and student.cfg.d == TEACHER.d
    t_state, s_state = teacher.state_dict(), student.state_dict()
    shared = [k for k in s_state if k.startswith(SHARED_PREFIXES)]
    assert shared and all(torch.equal(s_state[k], t_state[k]) for k in shared)
    trainable = {n for n, p in student.named_parameters() if p.requires_grad}
    assert trainable and not any(n.startswith(SHARED_PREFIXES) for n in trainable)
    n_field = sum(p.numel() for n, p in student.named_parameters() if n in trainable)
    n_field_t = sum(p.numel() for n, p in teacher.named_parameters() if n.startswith("blocks."))
    assert n_field < n_field_t
    # the same context feeds both: a narrower field still plans from c_t of width d
    rgb = np.zeros((64, 64, 3), np.uint8)
    res = FlowPlanner(student).plan(rgb, np.ones((64, 64)), PointGoal(np.array([2.0, 0.0])))
    assert res.candidates.shape == (16, TEACHER.horizon, 3)
    with pytest.raises(ValueError, match="divisible"):
        student_of(teacher, width=15)


def test_distillation_pulls_the_student_toward_the_teacher() -> None:
    teacher, data = _teacher(), synthetic()
    student = student_of(teacher, width=16)
    np_rng, gen = np.random.default_rng(0), torch.Generator().manual_seed(0)

    def held_out() -> float:
        with torch.no_grad():
            c = point_condition(teacher, data, np.arange(len(data["t"])), np.random.default_rng(1))
            return float(distill_loss(teacher, student, c, torch.Generator().manual_seed(1)))

    before = held_out()

    def loss(_s: int) -> torch.Tensor:
        with torch.no_grad():
            c = point_condition(teacher, data, np_rng.integers(len(data["t"]), size=8), np_rng)
        return distill_loss(teacher, student, c, gen)

    fit({"student": student}, loss, steps=80, lr=3e-3)
    assert held_out() < 0.5 * before


def test_distill_planner_saves_a_loadable_checkpoint_with_slot_goals(tmp_path: Path) -> None:
    teacher, data = _teacher(), synthetic()
    n = len(data["t"])
    hidden = np.random.default_rng(0).normal(size=(n, 5, 1, 16)).astype(np.float16)
    lengths = np.full(n, 5, np.int32)
    bridge = LatentBridgeNet(BridgeConfig(hidden_dim=16, n_layers=1, d=TEACHER.d, n_slots=8))
    meta = distill_planner(
        teacher,
        data,
        tmp_path / "student",
        width=16,
        vln=data,
        hidden=hidden,
        lengths=lengths,
        bridges=[bridge],
        steps=40,
        batch=8,
        lr=3e-3,
    )
    assert meta["final_loss"] < meta["first_loss"] and meta["lang_share"] == 0.5
    p = FlowPlanner.load(str(tmp_path / "student"))
    assert p.cfg.vf_width == 16
    # c_t stayed the teacher's (checkpoints store float16)
    w, w_t = (
        p.net.state_dict()["encoder.net.0.weight"],
        teacher.state_dict()["encoder.net.0.weight"],
    )
    assert torch.equal(w, w_t.half().float())
