"""Benchmark suites: named presets of tasks × methods × modes × episodes × latency × workers.

A suite lives in `configs/bench/NAME.yaml` (or any YAML path) and is validated into a frozen
`Suite`. Every method of a task runs on the same episode seeds (paired), in every mode:
`idealized` (latency model `zero`) and `realistic` (the suite's `latency`, `measured` or
`profile:NAME`). `load_suite("quick")` finds the shipped file; unknown names, methods, modes or keys
get a "did you mean" error. The runner turns a suite into one `BenchSettings` per task.
"""

from __future__ import annotations

import dataclasses
import difflib
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

SUITES_DIR = Path(__file__).resolve().parents[2] / "configs" / "bench"

TASKS = ("pointnav", "vln")
MODES = ("idealized", "realistic")
SPLITS = ("train", "val", "test")
EXECUTORS = ("local", "ray")
# DESIGN §4: which tasks each method can run. The oracles and `s1` need a goal point (PointNav
# only); the VLM methods get only the instruction.
METHOD_TASKS: dict[str, tuple[str, ...]] = {
    "stream": ("vln",),
    "wta": ("vln",),
    "meanpool": ("vln",),
    "single": ("vln",),
    "s1": ("pointnav",),
    "s1_random": ("pointnav",),
    "s1_direct": ("pointnav",),
    "pathfollower": ("pointnav",),
    "orca": ("pointnav",),
    "expert": ("pointnav", "vln"),
}
PRIVILEGED = frozenset({"pathfollower", "orca", "expert"})
_LATENCY = re.compile(r"^(measured(\*[0-9]*\.?[0-9]+)?|profile:[A-Za-z0-9_.-]+)$")
_KEYS = (
    "name",
    "description",
    "tasks",
    "modes",
    "latency",
    "episodes",
    "split",
    "seed_offset",
    "workers",
    "executor",
    "budget_min",
)


class SuiteError(ValueError):
    """A suite name or file that does not validate; the message names the offending value."""


def _hint(value: str, known: Any) -> str:
    near = difflib.get_close_matches(str(value), list(known), n=1)
    return f"; did you mean {near[0]!r}?" if near else ""


@dataclass(frozen=True)
class Suite:
    name: str
    description: str
    tasks: tuple[tuple[str, tuple[str, ...]], ...]  # ((task, (method, ...)), ...)
    modes: tuple[str, ...]
    latency: str  # latency model of the realistic mode; idealized is always `zero`
    episodes: int  # per (task, method, mode) cell, paired across methods
    split: str = "test"
    seed_offset: int = 0
    workers: int = 1
    executor: str = "local"
    budget_min: float | None = None  # wall-time target on the reference 2-core machine

    def methods(self, task: str) -> tuple[str, ...]:
        return dict(self.tasks)[task]

    def latency_of(self, mode: str) -> str:
        return "zero" if mode == "idealized" else self.latency

    @property
    def cells(self) -> list[tuple[str, str, str]]:
        """Every (task, method, mode) the suite reports."""
        return [(t, m, mode) for t, ms in self.tasks for m in ms for mode in self.modes]

    @property
    def episode_runs(self) -> int:
        return len(self.cells) * self.episodes

    def bench_settings(self, task: str) -> Any:
        """The runner's `BenchSettings` for one task (fields the runner lacks are left out)."""
        from sparkd.bench.runner import BenchSettings

        wanted = {
            "task": task,
            "methods": self.methods(task),
            "modes": self.modes,
            "episodes": self.episodes,
            "split": self.split,
            "seed_offset": self.seed_offset,
            "workers": self.workers,
            "latency": self.latency,
            "executor": self.executor,
        }
        have = {f.name for f in dataclasses.fields(BenchSettings)}
        return BenchSettings(**{k: v for k, v in wanted.items() if k in have})

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["tasks"] = {t: list(ms) for t, ms in self.tasks}
        d["modes"] = list(self.modes)
        return d


def shipped_suites() -> list[str]:
    return sorted(p.stem for p in SUITES_DIR.glob("*.yaml"))


def load_suite(name_or_path: str | Path) -> Suite:
    """A shipped suite by name (`quick`, `standard`, `full`) or a YAML file by path."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = SUITES_DIR / f"{name_or_path}.yaml"
        if not path.is_file():
            known = shipped_suites()
            raise SuiteError(
                f"unknown suite {str(name_or_path)!r}{_hint(str(name_or_path), known)} "
                f"(shipped: {known}, or give a .yaml path)"
            )
    if not path.is_file():
        raise SuiteError(f"suite file {str(path)!r} does not exist")
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise SuiteError(f"suite file {str(path)!r} is not valid YAML: {exc}") from None
    if not isinstance(raw, dict):
        raise SuiteError(f"suite file {str(path)!r} must hold a mapping, got {type(raw).__name__}")
    raw.setdefault("name", path.stem)
    return suite_from_dict(raw)


def suite_from_dict(raw: dict[str, Any]) -> Suite:
    for key in raw:
        if key not in _KEYS:
            raise SuiteError(f"unknown suite key {key!r}{_hint(key, _KEYS)} (known: {list(_KEYS)})")
    for key in ("tasks", "modes", "latency", "episodes"):
        if key not in raw:
            raise SuiteError(f"suite {raw.get('name')!r} is missing {key!r}")
    tasks_raw = raw["tasks"]
    if not isinstance(tasks_raw, dict) or not tasks_raw:
        raise SuiteError(f"tasks must map task -> [methods], got {tasks_raw!r}")
    tasks = []
    for task, methods in tasks_raw.items():
        if task not in TASKS:
            raise SuiteError(f"unknown task {task!r}{_hint(task, TASKS)} (known: {list(TASKS)})")
        if not isinstance(methods, list) or not methods:
            raise SuiteError(f"tasks.{task} must be a non-empty list of methods, got {methods!r}")
        for m in methods:
            if m not in METHOD_TASKS:
                raise SuiteError(
                    f"unknown method {m!r} in tasks.{task}{_hint(m, METHOD_TASKS)} "
                    f"(known: {sorted(METHOD_TASKS)})"
                )
            if task not in METHOD_TASKS[m]:
                raise SuiteError(f"method {m!r} cannot run task {task!r} (only {METHOD_TASKS[m]})")
        if len(set(methods)) != len(methods):
            raise SuiteError(f"tasks.{task} lists a method twice: {methods!r}")
        tasks.append((task, tuple(methods)))
    modes = raw["modes"]
    if not isinstance(modes, list) or not modes:
        raise SuiteError(f"modes must be a non-empty list, got {modes!r}")
    for mode in modes:
        if mode not in MODES:
            raise SuiteError(f"unknown mode {mode!r}{_hint(mode, MODES)} (known: {list(MODES)})")
    latency = str(raw["latency"])
    if not _LATENCY.match(latency):
        raise SuiteError(
            f"latency {latency!r} must be 'measured', 'measured*SCALE' or 'profile:NAME' "
            "(the realistic mode's model; idealized is always 'zero')"
        )
    if latency.startswith("profile:"):
        profile = latency.split(":", 1)[1]
        profiles = sorted(p.stem for p in (SUITES_DIR.parent / "latency").glob("*.yaml"))
        if profiles and profile not in profiles:
            raise SuiteError(
                f"unknown latency profile {profile!r}{_hint(profile, profiles)} "
                f"(in configs/latency/: {profiles})"
            )
    split = raw.get("split", "test")
    if split not in SPLITS:
        raise SuiteError(f"unknown split {split!r}{_hint(split, SPLITS)} (known: {list(SPLITS)})")
    executor = raw.get("executor", "local")
    if executor not in EXECUTORS:
        raise SuiteError(f"unknown executor {executor!r}{_hint(executor, EXECUTORS)}")
    ints = {k: raw.get(k, d) for k, d in (("episodes", 0), ("seed_offset", 0), ("workers", 1))}
    for k, v in ints.items():
        if not isinstance(v, int) or isinstance(v, bool) or v < (0 if k == "seed_offset" else 1):
            raise SuiteError(
                f"{k} must be an integer >= {0 if k == 'seed_offset' else 1}, got {v!r}"
            )
    budget = raw.get("budget_min")
    if budget is not None and (not isinstance(budget, int | float) or budget <= 0):
        raise SuiteError(f"budget_min must be a positive number of minutes, got {budget!r}")
    return Suite(
        name=str(raw["name"]),
        description=str(raw.get("description", "")),
        tasks=tuple(tasks),
        modes=tuple(modes),
        latency=latency,
        episodes=ints["episodes"],
        split=split,
        seed_offset=ints["seed_offset"],
        workers=ints["workers"],
        executor=executor,
        budget_min=None if budget is None else float(budget),
    )
