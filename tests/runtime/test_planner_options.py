"""The planner process reads its options from the resolved config under PlannerSettings' names."""

from dataclasses import fields

from sparkd.config import PlannerSettings, resolve_config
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
    }
    cfg = resolve_config(overrides=over).model_dump(mode="json")
    opts = PlannerOptions.from_config(cfg)
    assert (opts.euler_steps, opts.n_candidates) == (2, 4)
    assert (opts.period_s, opts.max_slot_age_s) == (0.2, 1.5)
    assert not opts.route and not opts.recovery
    assert PlannerOptions.from_config({}) == PlannerOptions()
