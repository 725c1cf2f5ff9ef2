"""Event fan-out: a client that stops reading is dropped and counted; the others get everything."""

from __future__ import annotations

import asyncio

from sparkd.runtime.fanout import Broadcast


def test_stalled_client_is_dropped_not_waited_for() -> None:
    async def main() -> None:
        drops: list[int] = []
        b = Broadcast(maxsize=8, on_drop=lambda: drops.append(1))
        fast, stalled = b.subscribe(), b.subscribe()
        got: list[int] = []

        async def reader() -> None:
            while (ev := await fast.get()) is not None:
                got.append(ev["i"])

        task = asyncio.create_task(reader())
        for i in range(100):
            b.publish({"type": "tick", "i": i})  # never blocks
            await asyncio.sleep(0)
        b.finish({"type": "end", "i": -1})
        await asyncio.wait_for(task, 2)
        assert got == [*range(100), -1]
        assert stalled.dropped and drops == [1] and b.dropped == 1
        assert await stalled.get() is None  # the stalled reader is woken, not left hanging
        late = b.subscribe()  # joins after the end: gets the end event, then the end of stream
        assert (await late.get()) == {"type": "end", "i": -1} and await late.get() is None

    asyncio.run(main())
