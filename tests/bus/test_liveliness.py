"""Liveliness: a component's token appears while its process runs and disappears on SIGKILL."""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import sys

import zenoh

from sparkd.bus import LivelinessEvent, LivelinessWatcher, declare_alive
from sparkd.wire import KeySpace

sys.path.insert(0, os.path.dirname(__file__))
import bus_procs


def test_token_disappears_when_component_is_killed(listener: zenoh.Session, endpoint: str) -> None:
    keys = KeySpace()
    own = declare_alive(listener, keys, "daemon")  # history=True reports it to a late watcher
    watcher = LivelinessWatcher(listener, keys)
    assert watcher.wait_for("daemon", True, 5)
    ctx = mp.get_context("spawn")
    child = ctx.Process(target=bus_procs.alive_component, args=(endpoint, "planner"))
    child.start()
    try:
        assert watcher.wait_for("planner", True, 30)
        assert watcher.alive() == {"daemon", "planner"}
        assert child.pid is not None
        os.kill(child.pid, signal.SIGKILL)
        child.join(10)
        assert watcher.wait_for("planner", False, 15)
    finally:
        if child.is_alive():
            child.kill()
    assert watcher.alive() == {"daemon"}
    planner = [e for e in watcher.events if e.component == "planner"]
    assert planner == [LivelinessEvent("planner", True), LivelinessEvent("planner", False)]
    own.undeclare()  # type: ignore[no-untyped-call]
    assert watcher.wait_for("daemon", False, 5)
    watcher.close()
