"""The control plane against the real app: health, processes, auth, validation, limits, metrics."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from sparkd.api import create_app
from sparkd.api.auth import AuthConfigError, check_bind, is_loopback
from sparkd.bus.session import BusSettings, open_session
from sparkd.config import ConfigError


def test_healthz_and_readyz_without_components(client: TestClient) -> None:
    assert client.get("/healthz").json() == {"status": "ok"}
    r = client.get("/readyz")
    assert r.status_code == 503
    body = r.json()
    assert body["status"] == "not_ready"
    assert body["checks"]["reasoner"] == {"alive": False, "models_loaded": False}


def test_processes_empty_and_clock_wall(client: TestClient) -> None:
    assert client.get("/v1/processes").json() == []
    clock = client.get("/v1/clock").json()
    assert clock["mode"] == "wall" and clock["tick"] == 0
    r = client.post("/v1/clock/advance", json={"ticks": 1})
    assert r.status_code == 409
    assert "wall mode" in r.json()["detail"]


def test_validation_error_names_the_field(client: TestClient) -> None:
    r = client.post("/v1/episodes", json={"task": "vln", "method": "fly"})
    assert r.status_code == 422
    body = r.json()
    assert body["error"] == "validation_error"
    assert [f["field"] for f in body["fields"]] == ["method"]
    assert "method" in body["detail"]
    r = client.post("/v1/episodes", json={"scene": {"kind": "office", "seed": -1}})
    assert r.status_code == 422
    assert r.json()["fields"][0]["field"] == "scene.seed"
    r = client.post("/v1/episodes", json={"task": "vln", "bogus": 1})
    assert r.json()["fields"][0]["field"] == "bogus"
    r = client.post("/v1/clock/advance", json={"ticks": 1, "dt": 0.1})
    assert r.status_code == 422


def test_unknown_episode_is_404_json(client: TestClient) -> None:
    r = client.get("/v1/episodes/nope")
    assert r.status_code == 404
    assert r.json()["error"] == "not_found"
    with (
        pytest.raises(WebSocketDisconnect) as exc,
        client.websocket_connect("/v1/episodes/nope/stream"),
    ):
        pass
    assert exc.value.code == 4404


def test_request_body_is_bounded(make_settings) -> None:
    s = make_settings(**{"api.max_body_bytes": 2048})
    with TestClient(create_app(s, components=())) as c:
        r = c.post("/v1/episodes", content=b"{" + b" " * 5000 + b"}", headers={"content-type": "application/json"})  # fmt: skip
        assert r.status_code == 413
        assert r.json()["error"] == "payload_too_large"

        def chunks():  # no content-length: cut off while streaming
            for _ in range(10):
                yield b" " * 1000

        r = c.post("/v1/episodes", content=chunks(), headers={"content-type": "application/json"})
        assert r.status_code == 413


def test_token_required_on_http_and_websocket(make_settings) -> None:
    s = make_settings(**{"api.token": "s3cret-token"})
    with TestClient(create_app(s, components=())) as c:
        assert c.get("/healthz").status_code == 200  # liveness probe stays open
        r = c.get("/v1/processes")
        assert r.status_code == 401
        assert r.json()["error"] == "unauthorized"
        assert c.get("/v1/processes", headers={"Authorization": "Bearer wrong"}).status_code == 401
        assert c.get("/metrics").status_code == 401
        ok = {"Authorization": "Bearer s3cret-token"}
        assert c.get("/v1/processes", headers=ok).status_code == 200
        with (
            pytest.raises(WebSocketDisconnect) as exc,
            c.websocket_connect("/v1/episodes/x/stream"),
        ):
            pass
        assert exc.value.code == 4401
        with pytest.raises(WebSocketDisconnect) as exc, c.websocket_connect("/v1/episodes/x/stream", headers=ok):  # fmt: skip
            pass
        assert exc.value.code == 4404  # past auth: the episode does not exist


def test_bind_rule(make_settings) -> None:
    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.168.1.2")
    with pytest.raises(AuthConfigError, match="SPARKD_TOKEN"):
        check_bind("0.0.0.0", None)
    assert check_bind("0.0.0.0", "t") == "t"
    with pytest.raises(ConfigError):
        make_settings(**{"api.host": "0.0.0.0"})


def test_serve_refuses_public_bind_without_token() -> None:
    env = {"PATH": "/usr/bin:/bin", "HOME": "/tmp"}
    p = subprocess.run(
        [sys.executable, "-m", "sparkd", "serve", "--host", "0.0.0.0", "--port", "1"],
        capture_output=True, text=True, timeout=60, env=env,
    )  # fmt: skip
    assert p.returncode == 2
    assert "SPARKD_TOKEN" in p.stderr


def _metric(text: str, name: str, **labels: str) -> float | None:
    want = ",".join(f'{k}="{v}"' for k, v in labels.items())
    for line in text.splitlines():
        if line.startswith(f"{name}{{{want}}}") or (not labels and line.startswith(name + " ")):
            return float(line.rsplit(" ", 1)[1])
    return None


def test_garbage_on_obs_is_counted(settings, client: TestClient) -> None:
    keys = settings.keys
    peer = open_session(BusSettings(connect=tuple(settings.zenoh.listen)))
    try:
        time.sleep(0.5)  # let the link come up
        for payload in (b"\x00garbage", b"\x92\x01", b""):
            peer.put(keys.obs, payload)
        deadline = time.monotonic() + 5
        bad = None
        while time.monotonic() < deadline:
            bad = _metric(client.get("/metrics").text, "sparkd_bad_messages_total", component="daemon", key=keys.obs)  # fmt: skip
            if bad == 3.0:
                break
            time.sleep(0.1)
        assert bad == 3.0
        assert client.get("/healthz").status_code == 200
    finally:
        peer.close()
