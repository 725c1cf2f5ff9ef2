"""Config resolution: shipped defaults, file < overrides < environment, and clear errors."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from sparkd.config import (
    DEFAULT_CONFIG_PATH,
    ConfigError,
    SparkdConfig,
    parse_overrides,
    resolve_config,
)


def test_shipped_yaml_mirrors_model_defaults() -> None:
    shipped = yaml.safe_load(DEFAULT_CONFIG_PATH.read_text())
    assert shipped == SparkdConfig().model_dump(mode="json")


def test_defaults() -> None:
    cfg = resolve_config(env={})
    assert cfg == SparkdConfig()
    assert cfg.zenoh.listen == ["tcp/127.0.0.1:7447"] and cfg.zenoh.connect == []
    assert not cfg.zenoh.multicast_scouting
    assert (cfg.api.host, cfg.api.port, cfg.api.token) == ("127.0.0.1", 8600, None)
    assert cfg.planner.period_s == 0.1 and cfg.planner.n_candidates == 16
    assert cfg.splits.test.start == 200_000 and cfg.splits.test.stop == 210_000
    assert cfg.keys.plan_traj == "sparkd/robot0/plan/traj"


def test_the_planner_variant_is_fast_by_default_and_default_is_an_old_name() -> None:
    assert resolve_config(env={}).planner.variant == "fast"
    assert resolve_config(overrides={"planner.variant": "wide"}, env={}).planner.variant == "wide"
    # "default" named the wide planner until 2026-12-23; older commands still mean that one
    env = {"SPARKD_PLANNER__VARIANT": "default"}
    assert resolve_config(env=env).planner.variant == "wide"
    with pytest.raises(ConfigError, match="variant"):
        resolve_config(overrides={"planner.variant": "narrow"}, env={})


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(text)
    return path


def test_precedence_file_then_overrides_then_env(tmp_path: Path) -> None:
    path = _write(tmp_path, "planner: {period_s: 0.2, horizon: 8}\napi: {port: 9000}\n")
    cfg = resolve_config(path, env={})
    assert (cfg.planner.period_s, cfg.planner.horizon, cfg.api.port) == (0.2, 8, 9000)
    assert cfg.planner.n_candidates == 16  # untouched keys keep their defaults

    cfg = resolve_config(path, {"planner.period_s": "0.3", "api.port": 9001}, env={})
    assert (cfg.planner.period_s, cfg.planner.horizon, cfg.api.port) == (0.3, 8, 9001)

    env = {"SPARKD_API__PORT": "9002", "SPARKD_PLANNER__HORIZON": "6", "SPARKD_TOKEN": "s3"}
    cfg = resolve_config(path, {"planner.period_s": "0.3", "api.port": 9001}, env=env)
    assert (cfg.planner.period_s, cfg.planner.horizon, cfg.api.port) == (0.3, 6, 9002)
    assert cfg.api.token == "s3"


def test_env_lists_booleans_and_unrelated_variables() -> None:
    env = {
        "SPARKD_ZENOH__CONNECT": '["tcp/10.0.0.2:7447"]',
        "SPARKD_ZENOH__MULTICAST_SCOUTING": "true",
        "SPARKD_ROBOT__ID": "go2-01",
        "SPARKD_LOGLEVEL": "debug",  # no double underscore: not configuration
    }
    cfg = resolve_config(env=env)
    assert cfg.zenoh.connect == ["tcp/10.0.0.2:7447"]
    assert cfg.zenoh.multicast_scouting is True
    assert cfg.keys.obs == "sparkd/go2-01/obs"


def test_null_turns_an_optional_setting_off_from_the_cli_or_the_env() -> None:
    assert resolve_config(env={}).planner.layout_block_p == 0.5  # on by default
    cfg = resolve_config(overrides={"planner.layout_block_p": "null"}, env={})
    assert cfg.planner.layout_block_p is None
    cfg = resolve_config(env={"SPARKD_PLANNER__LAYOUT_BLOCK_P": "null"})
    assert cfg.planner.layout_block_p is None
    with pytest.raises(ConfigError, match=r"planner\.period_s"):  # not optional: refused
        resolve_config(overrides={"planner.period_s": "null"}, env={})


def test_token_is_not_in_repr() -> None:
    cfg = resolve_config(env={"SPARKD_TOKEN": "hunter2"})
    assert "hunter2" not in repr(cfg)


@pytest.mark.parametrize(
    ("overrides", "env", "key", "fragment"),
    [
        ({"planner.period_s": "-1"}, {}, "planner.period_s", "(from override)"),
        ({}, {"SPARKD_API__PORT": "70000"}, "api.port", "(from env SPARKD_API__PORT)"),
        ({"planner.nope": 1}, {}, "planner.nope", "Extra inputs"),
        ({"zenoh.mode": "mesh"}, {}, "zenoh.mode", "'mesh'"),
        ({"zenoh.listen": '["127.0.0.1:7447"]'}, {}, "zenoh.listen", "not a zenoh endpoint"),
        ({"robot.id": "a/b"}, {}, "robot.id", "not a key chunk"),
        ({}, {"SPARKD_ROBOT__KEY_PREFIX": "a/*"}, "robot.key_prefix", "not a key chunk"),
        ({"latency.model": "fast"}, {}, "latency.model", "profile:NAME"),
        ({"api.host": "0.0.0.0"}, {}, "api", "requires SPARKD_TOKEN"),
        ({"splits.val.start": 50_000}, {}, "splits", "overlap"),
        ({"clock.dt": "0"}, {}, "clock.dt", "greater than 0"),
    ],
)
def test_errors_name_key_value_and_source(
    overrides: dict[str, object], env: dict[str, str], key: str, fragment: str
) -> None:
    with pytest.raises(ConfigError) as info:
        resolve_config(overrides=overrides, env=env)
    assert info.value.key == key
    assert key in str(info.value) and fragment in str(info.value)


def test_non_loopback_host_with_token_is_accepted() -> None:
    cfg = resolve_config(overrides={"api.host": "0.0.0.0"}, env={"SPARKD_TOKEN": "t"})
    assert cfg.api.host == "0.0.0.0" and not cfg.api.is_loopback


def test_file_errors(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="does not exist"):
        resolve_config(tmp_path / "missing.yaml", env={})
    with pytest.raises(ConfigError, match="not valid YAML"):
        resolve_config(_write(tmp_path, "planner: [unclosed\n"), env={})
    with pytest.raises(ConfigError, match="must be a mapping"):
        resolve_config(_write(tmp_path, "- 1\n"), env={})
    with pytest.raises(ConfigError, match=r"bench\.workers.*c\.yaml"):
        resolve_config(_write(tmp_path, "bench: {workers: 0}\n"), env={})
    with pytest.raises(ConfigError, match=r"planer.*Extra inputs"):
        resolve_config(_write(tmp_path, "planer: {period_s: 1}\n"), env={})


def test_override_syntax_errors() -> None:
    with pytest.raises(ConfigError, match="not a section"):
        resolve_config(overrides={"planner.period_s.x": 1}, env={})
    with pytest.raises(ConfigError, match="bad config key"):
        resolve_config(overrides={"planner..x": 1}, env={})
    with pytest.raises(ConfigError, match="not valid JSON"):
        resolve_config(overrides={"zenoh.connect": "[tcp"}, env={})
    assert parse_overrides(["a.b=1", "c.d=x=y"]) == {"a.b": "1", "c.d": "x=y"}
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        parse_overrides(["novalue"])


def test_config_is_frozen() -> None:
    cfg = resolve_config(env={})
    with pytest.raises(ValueError, match="frozen"):
        cfg.planner.period_s = 1.0


def test_zenoh_json5_entries() -> None:
    cfg = resolve_config(overrides={"zenoh.connect": ["tcp/h:1"]}, env={})
    assert dict(cfg.zenoh.json5_entries()) == {
        "mode": '"peer"',
        "listen/endpoints": '["tcp/127.0.0.1:7447"]',
        "connect/endpoints": '["tcp/h:1"]',
        "scouting/multicast/enabled": "false",
    }


def test_the_seek_front_end_is_a_reasoner_option() -> None:
    assert resolve_config().reasoner.front_end == "vlm"  # opt-in
    cfg = resolve_config(overrides={"reasoner.front_end": "seek"})
    assert cfg.reasoner.front_end == "seek" and cfg.reasoner.detector_checkpoint is None
    assert cfg.reasoner.seek_size_check  # on by default (docs/models-journal.md, 2026-12-22)
    off = resolve_config(
        overrides={"reasoner.front_end": "seek", "reasoner.seek_size_check": False}
    )
    assert not off.reasoner.seek_size_check
    clamp = resolve_config(overrides={"reasoner.seek_turn_clamp_deg": 100})
    assert clamp.reasoner.seek_turn_clamp_deg == 100.0
    for bad in (0, 181):
        with pytest.raises(ConfigError, match="seek_turn_clamp_deg"):
            resolve_config(overrides={"reasoner.seek_turn_clamp_deg": bad})
    room = resolve_config(overrides={"reasoner.seek_room_net": True})
    assert room.reasoner.seek_room_net and room.reasoner.room_net_checkpoint is None
    assert not resolve_config().reasoner.seek_room_net  # opt-in
    assert not resolve_config().reasoner.seek_room_extents  # opt-in again since 2026-12-25
    on = resolve_config(overrides={"reasoner.seek_room_extents": True})
    assert on.reasoner.seek_room_extents and not on.reasoner.seek_extents_hold
    hold = {"reasoner.seek_room_extents": True, "reasoner.seek_extents_hold": True}
    assert resolve_config(overrides=hold).reasoner.seek_extents_hold
    with pytest.raises(ConfigError, match="set seek_room_extents too"):
        resolve_config(overrides={"reasoner.seek_extents_hold": True})
    for key in ("seek_route_memory", "seek_wall_lines"):
        assert not getattr(resolve_config().reasoner, key)  # opt-in
        assert getattr(resolve_config(overrides={f"reasoner.{key}": True}).reasoner, key)
    for key in ("seek_frontier_gain", "seek_frontier_hold_m"):
        assert getattr(resolve_config().reasoner, key) == 0.0  # opt-in
        assert getattr(resolve_config(overrides={f"reasoner.{key}": 0.5}).reasoner, key) == 0.5
        with pytest.raises(ConfigError, match=key):
            resolve_config(overrides={f"reasoner.{key}": -1})
    for key in ("reasoner.room_net_checkpoint", "reasoner.detector_checkpoint"):
        with pytest.raises(ConfigError, match=r"no model\.safetensors"):
            resolve_config(overrides={key: "/nonexistent"})
    with pytest.raises(ConfigError, match="'vlm' or 'seek'"):
        resolve_config(overrides={"reasoner.front_end": "seak"})
    hf = {"reasoner.backend": "hf", "reasoner.model_path": "/m", "reasoner.bridge_checkpoint": "/b"}
    with pytest.raises(ConfigError, match="embedded VLM"):
        resolve_config(overrides={**hf, "reasoner.front_end": "seek"})


def test_the_slot_turn_needs_a_probe_for_the_bridge_in_use(tmp_path) -> None:  # type: ignore[no-untyped-def]
    assert not resolve_config().planner.slot_turn  # opt-in
    on = resolve_config(overrides={"reasoner.front_end": "seek", "planner.slot_turn": True})
    assert on.planner.slot_turn and on.planner.intent_checkpoint is None
    # the shipped probe reads the seek front-end's bridge_label slots, not the VLM's own bridge
    with pytest.raises(ConfigError, match=r"needs reasoner\.front_end seek"):
        resolve_config(overrides={"planner.slot_turn": True})
    with pytest.raises(ConfigError, match="not a checkpoint folder"):
        resolve_config(
            overrides={"planner.slot_turn": True, "planner.intent_checkpoint": str(tmp_path)}
        )
    (tmp_path / "model.safetensors").write_bytes(b"")
    own = resolve_config(
        overrides={"planner.slot_turn": True, "planner.intent_checkpoint": str(tmp_path)}
    )
    assert own.planner.intent_checkpoint == tmp_path
