"""Seqlock slot buffer: versions, torn-read handling, checksums, and a cross-process stress run."""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
import uuid

import numpy as np
import pytest

from sparkd.bus.slot_buffer import SlotBuffer, SlotBufferError

sys.path.insert(0, os.path.dirname(__file__))
import bus_procs


def _name() -> str:
    return f"sparkd-test-{uuid.uuid4().hex[:12]}"


def test_read_before_write_is_none_then_versions_and_age() -> None:
    with SlotBuffer.create(_name(), (4, 3), np.float32) as w:
        r = SlotBuffer.attach(w.name)
        assert r.read(1.0) is None
        w.write(np.ones((4, 3)), cycle=2, k=5, stamp=0.25, available=0.3)
        got = r.read(1.0)
        assert got is not None
        assert (got.cycle, got.k, got.stamp, got.available) == (2, 5, 0.25, 0.3)
        assert got.age == pytest.approx(0.75)
        assert got.value.dtype == np.float32 and got.value.shape == (4, 3)
        got.value[:] = 7  # a private copy: the slot is unchanged
        again = r.read(2.0)
        assert again is not None and float(again.value.sum()) == 12.0
        assert r.stats.reads == 2 and r.stats.empty == 1
        assert (r.shape, r.dtype, w.writes) == ((4, 3), np.dtype(np.float32), 1)
        r.close()


def test_wrong_shape_and_missing_block_are_clear_errors() -> None:
    with (
        SlotBuffer.create(_name(), (2, 2), np.float32) as w,
        pytest.raises(SlotBufferError, match=r"\(3, 2\)"),
    ):
        w.write(np.zeros((3, 2)), 0, 0, 0.0)
    with pytest.raises(SlotBufferError, match="no slot buffer named"):
        SlotBuffer.attach(_name())


def test_block_is_unlinked_by_creator_not_by_readers() -> None:
    name = _name()
    w = SlotBuffer.create(name, (2,), np.int64)
    r = SlotBuffer.attach(name)
    r.close()
    assert os.path.exists(f"/dev/shm/{name}")
    w.close()
    assert not os.path.exists(f"/dev/shm/{name}")


def test_reader_in_the_middle_of_a_write_returns_previous_value_without_waiting() -> None:
    with SlotBuffer.create(_name(), (8,), np.float64) as w:
        r = SlotBuffer.attach(w.name, max_retries=50)
        w.write(np.full(8, 1.0), 1, 1, 0.0)
        assert r.read(0.0) is not None
        w._seq[0] += 1  # freeze the writer "mid-write": seq odd
        got = r.read(0.5)
        assert got is not None and got.cycle == 1 and got.age == 0.5
        assert r.stats.exhausted == 1 and r.stats.retries == 50
        fresh = SlotBuffer.attach(w.name, max_retries=5)  # never read before: nothing to return
        assert fresh.read(0.0) is None and fresh.stats.exhausted == 1
        w._seq[0] += 1
        fresh.close()
        r.close()


def test_checksum_catches_a_corrupted_payload() -> None:
    with SlotBuffer.create(_name(), (16,), np.float32, checksum=True) as w:
        r = SlotBuffer.attach(w.name, max_retries=3)
        w.write(np.arange(16), 1, 0, 0.0)
        assert r.read(0.0) is not None
        w.write(np.arange(16) * 2, 2, 0, 0.0)
        w._payload[3] = -1.0  # a torn/reordered payload the seq did not reveal
        got = r.read(0.0)
        assert got is not None and got.cycle == 1  # the previous good value
        assert r.stats.checksum_failures == 3 and r.stats.exhausted == 1
        r.close()


def test_read_takes_no_lock() -> None:
    """The read path calls no lock acquire / wait / sleep (profiled C calls)."""
    with SlotBuffer.create(_name(), (8, 16), np.float32, checksum=True) as w:
        r = SlotBuffer.attach(w.name)
        w.write(np.ones((8, 16)), 1, 1, 0.0)
        called: set[str] = set()

        def prof(frame: object, event: str, arg: object) -> None:
            if event == "c_call":
                called.add(getattr(arg, "__name__", repr(arg)))

        sys.setprofile(prof)
        try:
            for _ in range(100):
                r.read(0.0)
        finally:
            sys.setprofile(None)
        assert not {"acquire", "wait", "sleep", "__enter__"} & called, called
        assert "crc32" in called  # the profiler did see the C calls of read()
        r.close()


def test_stress_one_writer_two_reader_processes_no_torn_values() -> None:
    n_reads = 100_000
    ctx = mp.get_context("spawn")
    stop = ctx.Event()
    results = ctx.Queue()
    with SlotBuffer.create(_name(), bus_procs.SLOT_SHAPE, np.float64, checksum=True) as w:
        w.write(bus_procs.slot_value(0), 0, 0, 0.0)
        writer = ctx.Process(target=bus_procs.slot_writer, args=(w.name, 20_000.0, stop, results))
        readers = [
            ctx.Process(target=bus_procs.slot_reader, args=(w.name, n_reads, results))
            for _ in range(2)
        ]
        writer.start()
        for p in readers:
            p.start()
        got = [results.get(timeout=120) for _ in readers]
        stop.set()
        got.append(results.get(timeout=30))
        for p in [*readers, writer]:
            p.join(30)
            assert p.exitcode == 0
    writer_res = next(g for g in got if g[0] == "writer")
    for res in (g for g in got if g[0] == "reader"):
        _, bad, none, distinct, backwards, reads, retries, crc_fail, exhausted, none_after = res
        assert bad == 0, res  # zero torn values returned
        # every read returned a value: fresh, or (writer preempted mid-write, retries exhausted)
        # the previous one; only a reader that has no previous one yet (its very first reads,
        # exhausted while the writer was descheduled mid-write on a loaded machine) gets None
        assert reads + exhausted == n_reads, res
        assert none_after == 0 and none <= exhausted, res
        assert backwards == 0, res  # versions never go back
        assert distinct > 100, res  # the writer really ran concurrently
        assert retries >= crc_fail, res
        print(
            f"reader: {reads} reads, {distinct} versions, {retries} retries, {crc_fail} crc, {exhausted} exhausted"
        )
    print(f"writer: {writer_res[1]} writes, {writer_res[1] / writer_res[2]:.0f} Hz")
    assert writer_res[1] > 1000
