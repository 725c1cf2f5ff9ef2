"""Prometheus metrics of the daemon: one `CollectorRegistry` per app, served on `/metrics`.

Bus counters (sent / received / bad / missed per zenoh key) are not copied into prometheus
counters as they change; a collector reads them at scrape time from the daemon's own
`BusCounters` and from the latest counter snapshot each component process reports in its
heartbeat, labelled by `component`; the other values a component reports there (e.g. the
planner's `slot_barrier_timeouts`, `route_searches`) are the gauge `sparkd_component_value`
labelled by component and name. Everything else (restarts, websocket drops, latencies) is an
ordinary counter or histogram registered on the same per-app registry, so two apps in one test
process never share a metric.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from typing import Annotated

from fastapi import APIRouter, Depends, Request, Response
from prometheus_client import CONTENT_TYPE_LATEST, CollectorRegistry, Counter, Gauge, Histogram
from prometheus_client.core import CounterMetricFamily, GaugeMetricFamily, Metric
from prometheus_client.exposition import generate_latest
from prometheus_client.registry import Collector

from sparkd.bus.counters import BusCounters

_BUS_KINDS = (
    ("sent", "sparkd_messages_sent_total", "messages published per zenoh key"),
    ("received", "sparkd_messages_received_total", "valid messages received per zenoh key"),
    ("bad", "sparkd_bad_messages_total", "payloads dropped because they failed to decode"),
    ("missed", "sparkd_missed_messages_total", "sequence gaps: messages that never arrived"),
)
_LATENCY_BUCKETS = (0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0)

BusSnapshot = dict[str, dict[str, int]]


class _BusCollector(Collector):
    def __init__(self, sources: Callable[[], dict[str, BusSnapshot]]) -> None:
        self._sources = sources

    def collect(self) -> Iterator[Metric]:
        snaps = self._sources()
        for kind, name, doc in _BUS_KINDS:
            fam = CounterMetricFamily(name.removesuffix("_total"), doc, labels=["component", "key"])
            for component, snap in sorted(snaps.items()):
                for key, counts in sorted(snap.items()):
                    fam.add_metric([component, key], float(counts.get(kind, 0)))
            yield fam


class _ValueCollector(Collector):
    def __init__(self, sources: Callable[[], dict[str, dict[str, float]]]) -> None:
        self._sources = sources

    def collect(self) -> Iterator[Metric]:
        fam = GaugeMetricFamily(
            "sparkd_component_value",
            "a value a component reports in its heartbeat (counters it keeps, model state)",
            labels=["component", "name"],
        )
        for component, values in sorted(self._sources().items()):
            for name, value in sorted(values.items()):
                fam.add_metric([component, name], value)
        yield fam


class _ProcessCollector(Collector):
    def __init__(self, procs: Callable[[], list[tuple[str, bool, int]]]) -> None:
        self._procs = procs

    def collect(self) -> Iterator[Metric]:
        up = GaugeMetricFamily("sparkd_process_up", "1 if the process runs", labels=["process"])
        for name, running, _restarts in self._procs():
            up.add_metric([name], 1.0 if running else 0.0)
        yield up


class DaemonMetrics:
    """The daemon's metrics; `component_counters` is fed by component heartbeats (any thread)."""

    def __init__(self, daemon_counters: BusCounters) -> None:
        self.registry = CollectorRegistry(auto_describe=True)
        self._daemon_counters = daemon_counters
        self._lock = threading.Lock()
        self._components: dict[str, BusSnapshot] = {}
        self._values: dict[str, dict[str, float]] = {}
        self._procs: Callable[[], list[tuple[str, bool, int]]] = list
        r = self.registry
        r.register(_BusCollector(self._bus_sources))
        r.register(_ValueCollector(self._value_sources))
        r.register(_ProcessCollector(lambda: self._procs()))
        self.restarts = Counter(
            "sparkd_process_restarts", "supervised process restarts", ["process"], registry=r
        )
        self.ws_clients = Gauge("sparkd_ws_clients", "connected event-stream clients", registry=r)
        self.ws_dropped = Counter(
            "sparkd_ws_dropped_clients", "stream clients dropped for not keeping up", registry=r
        )
        self.ws_events = Counter(
            "sparkd_ws_events", "events queued to stream clients", ["type"], registry=r
        )
        self.episodes = Counter(
            "sparkd_episodes", "episodes by final status", ["status"], registry=r
        )
        self.plan_compute = Histogram(
            "sparkd_plan_compute_seconds",
            "planner compute time per plan",
            buckets=_LATENCY_BUCKETS,
            registry=r,
        )
        self.slot_age = Histogram(
            "sparkd_plan_slot_age_seconds",
            "age of the slots a plan used (clock time)",
            buckets=_LATENCY_BUCKETS,
            registry=r,
        )
        self.clock_advance = Histogram(
            "sparkd_clock_advance_seconds",
            "wall time of one clock-hook advance until all acks",
            buckets=_LATENCY_BUCKETS,
            registry=r,
        )

    def set_process_source(self, procs: Callable[[], list[tuple[str, bool, int]]]) -> None:
        self._procs = procs

    def update_component(
        self, component: str, snapshot: BusSnapshot, values: dict[str, float] | None = None
    ) -> None:
        with self._lock:
            self._components[component] = snapshot
            if values is not None:
                self._values[component] = dict(values)

    def _value_sources(self) -> dict[str, dict[str, float]]:
        with self._lock:
            return {c: dict(v) for c, v in self._values.items()}

    def _bus_sources(self) -> dict[str, BusSnapshot]:
        with self._lock:
            out = dict(self._components)
        out["daemon"] = self._daemon_counters.snapshot()
        return out

    def render(self) -> bytes:
        return generate_latest(self.registry)


def get_metrics(request: Request) -> DaemonMetrics:
    metrics: DaemonMetrics = request.app.state.metrics
    return metrics


MetricsDep = Annotated[DaemonMetrics, Depends(get_metrics)]

router = APIRouter(tags=["metrics"])


@router.get("/metrics", include_in_schema=False)
async def metrics(m: MetricsDep) -> Response:
    return Response(m.render(), media_type=CONTENT_TYPE_LATEST)
