"""The planner process reads its options from the resolved config under PlannerSettings' names."""

from dataclasses import fields
from pathlib import Path

import pytest

from sparkd.config import ConfigError, PlannerSettings, resolve_config
from sparkd.runtime.planner import PlannerOptions


def test_every_option_is_a_planner_setting_with_the_same_default() -> None:
    settings = PlannerSettings()
    for f in fields(PlannerOptions):
        assert f.name in PlannerSettings.model_fields, f.name
        assert getattr(PlannerOptions(), f.name) == getattr(settings, f.name), f.name


def test_options_come_from_the_config_the_component_is_given() -> None:
    over = {
        "planner.euler_steps": 2,
        "planner.n_candidates": 4,
        "planner.period_s": 0.2,
        "planner.max_slot_age_s": 1.5,
        "planner.route": False,
        "planner.recovery": False,
        "planner.layout_block_p": 0.5,
        "planner.layout_source": "wall_lines",
        "planner.wall_lines_m": 6.0,
        "planner.slot_recovery": True,
        "planner.walker_memory": True,
        "planner.walker_keep_s": 1.5,
    }
    cfg = resolve_config(overrides=over).model_dump(mode="json")
    opts = PlannerOptions.from_config(cfg)
    assert (opts.euler_steps, opts.n_candidates) == (2, 4)
    assert (opts.period_s, opts.max_slot_age_s) == (0.2, 1.5)
    assert not opts.route and not opts.recovery
    assert (opts.layout_block_p, opts.layout_source, opts.wall_lines_m) == (0.5, "wall_lines", 6.0)
    assert opts.slot_recovery and not PlannerOptions().slot_recovery  # opt-in
    assert (opts.walker_memory, opts.walker_keep_s) == (True, 1.5)
    assert PlannerOptions.from_config({}) == PlannerOptions()


def test_a_bad_layout_source_or_threshold_is_refused_by_the_config() -> None:
    with pytest.raises(ConfigError, match="layout_source"):
        resolve_config(overrides={"planner.layout_source": "walls"})
    with pytest.raises(ConfigError, match="layout_block_p"):
        resolve_config(overrides={"planner.layout_block_p": 1.5})
    with pytest.raises(ConfigError, match="walker_keep_s"):
        resolve_config(overrides={"planner.walker_keep_s": 0})


def test_a_planner_checkpoint_is_taken_from_the_config_and_checked(tmp_path: Path) -> None:
    from tiny_planner import TINY

    from sparkd.models.planner import FlowPlanner, FlowPlannerNet

    FlowPlanner(FlowPlannerNet(TINY)).save(str(tmp_path / "planner"))
    cfg = resolve_config(overrides={"planner.checkpoint": str(tmp_path / "planner")})
    opts = PlannerOptions.from_config(cfg.model_dump(mode="json"))
    assert opts.checkpoint == str(tmp_path / "planner") and opts.critic_checkpoint is None
    assert FlowPlanner.load(opts.checkpoint, opts.critic_checkpoint).cfg == TINY
    with pytest.raises(ConfigError, match="not a checkpoint folder"):
        resolve_config(overrides={"planner.critic_checkpoint": str(tmp_path)})
