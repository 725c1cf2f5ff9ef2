"""`sparkd sub` against a real zenoh session on loopback: decoded lines, BAD lines, summary."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time
from collections.abc import Iterator

import pytest
import zenoh
from wire_samples import samples

from sparkd.wire import KeySpace, encode


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _session(endpoint: str) -> zenoh.Session:
    conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    conf.insert_json5("listen/endpoints", "[]")
    conf.insert_json5("scouting/multicast/enabled", "false")
    return zenoh.open(conf)


@pytest.fixture
def sub_process(request: pytest.FixtureRequest) -> Iterator[tuple[subprocess.Popen[str], str]]:
    endpoint = f"tcp/127.0.0.1:{_free_port()}"
    extra: list[str] = getattr(request, "param", [])
    cmd = [sys.executable, "-m", "sparkd", "sub", "sparkd/**", "--listen", endpoint, "--count"]
    proc = subprocess.Popen(
        [*cmd, "3", *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline()  # printed once the subscriber is declared
        assert "subscribed to sparkd/**" in line, line + proc.stderr.read()
        yield proc, endpoint
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=10)
        if proc.stdout is not None:
            proc.stdout.close()
        if proc.stderr is not None:
            proc.stderr.close()


def _publish(endpoint: str) -> None:
    ks = KeySpace()
    msgs = samples()
    with _session(endpoint) as session:
        probe = session.declare_publisher(ks.obs)
        # Wait (bounded) until the subscriber's declaration has reached us; puts before that
        # would be dropped by zenoh routing, not by sparkd.
        for _ in range(400):
            if probe.matching_status:
                break
            time.sleep(0.025)
        assert probe.matching_status, "subscriber never matched"
        probe.put(b"\x00garbage")
        session.put(ks.vlm_token, encode(msgs[2]))
        session.put(ks.vlm_hidden, encode(msgs[3]))
        session.put(ks.clock, encode(msgs[7]))
        probe.undeclare()  # type: ignore[no-untyped-call]


def test_sub_prints_decoded_and_bad_messages(
    sub_process: tuple[subprocess.Popen[str], str],
) -> None:
    proc, endpoint = sub_process
    _publish(endpoint)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    lines = out.splitlines()
    bad = [ln for ln in lines if ln.startswith("BAD ")]
    assert len(bad) == 1 and bad[0].startswith("BAD sparkd/robot0/obs ")
    decoded = [ln for ln in lines if ln.startswith("sparkd/")]
    assert len(decoded) == 3
    assert decoded[0].startswith("sparkd/robot0/vlm/token VlmToken seq=3 ")
    assert "text=' chair'" in decoded[0] and "final=False" in decoded[0]
    assert decoded[1].startswith("sparkd/robot0/vlm/hidden VlmHidden seq=4 ")
    assert decoded[1].endswith(" layers=[3,7] hidden=float16[2,16]")
    assert decoded[2].startswith("sparkd/clock ClockTick seq=8 ") and "tick=40" in decoded[2]
    final = [ln for ln in lines if ln.startswith("== final")]
    assert len(final) == 1
    assert "sparkd/robot0/obs: 0 msgs" in final[0] and "bad 1" in final[0]
    assert "sparkd/clock: 1 msgs" in final[0] and "dropped 0" in final[0]


@pytest.mark.parametrize("sub_process", [["--json"]], indirect=True)
def test_sub_json_output(sub_process: tuple[subprocess.Popen[str], str]) -> None:
    proc, endpoint = sub_process
    _publish(endpoint)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    records = [json.loads(ln) for ln in out.splitlines()]
    messages = [r for r in records if "type" in r]
    assert [r["type"] for r in messages] == ["VlmToken", "VlmHidden", "ClockTick"]
    assert messages[1]["fields"]["hidden"] == "float16[2,16]"
    assert messages[1]["fields"]["layers"] == [3, 7]
    assert [r["key"] for r in records if "bad" in r] == ["sparkd/robot0/obs"]
    final = records[-1]
    assert final["final"] and final["summary"]["sparkd/robot0/obs"]["bad"] == 1
