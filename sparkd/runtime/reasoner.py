"""The reasoner process: VLM generation cycles, streaming hidden states and slots per token.

Cycles run back to back: one starts when the previous has ended (in clock time) and at least
`reasoner.min_cycle_s` has passed since the previous start. A cycle takes the latest instruction
and the 8 most recent observed frames and decodes with `VlmReasoner.generate`; for every token k
it publishes `vlm/token` and `vlm/hidden` (h_L^(k), float16) and, for `stream` / `meanpool`, runs
the bridge over H^(1:k) and publishes `bridge/slots` (also written to the shared-memory
`SlotBuffer` the planner reads on this host). `wta` runs the bridge once, on H^(1:K), at the end of
the cycle. `single` only streams tokens (the simulator executes the final text action); `s1`
needs no reasoner, which then idles.

Front-end (`reasoner.front_end`): "vlm", the VLM decodes its own answer; "seek", the perception
and search front-end (`sparkd.models.seeker.Seeker`, one per episode) steps on every observation
(at most 10 Hz) and says each cycle's answer, which the VLM streams teacher-forced; its default
bridges are the shipped `bridge_label` and, for `meanpool`, `bridge_meanpool_label` (both
trained on such answers). An instruction in which it finds
no target object is counted (`seek_no_target`) and that episode gets the VLM's own answers.

Backends (`reasoner.backend`): the embedded VLM (shipped, or the checkpoint `model_path`), or a
`transformers` model from the local folder `model_path` (`sparkd.models.hf.HfReasoner`), whose
bridge (`bridge_checkpoint`, and `meanpool_checkpoint` for that method) must have been trained
on its hidden states: their width and the number of streamed layers are checked at start-up.

Clock. Under the wall clock everything is published as soon as it is computed. Under the sim
clock the whole cycle is computed within one tick and each output is stamped
`available = start + cost` (latency model: prefill, then per token the token and bridge costs);
outputs are put on the bus one tick before their stamp is reached and consumers use them only
once their clock passed it, so a W-t-A planner sees the new guidance only when the cycle has
"really" ended, and no consumer races the reasoner within a tick.
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np

from sparkd.bus.pubsub import Subscriber
from sparkd.bus.slot_buffer import SlotBuffer, SlotBufferError
from sparkd.clock import LatencyModel, WallClock
from sparkd.runtime.component import Component, run_component
from sparkd.runtime.control import POINT_METHODS
from sparkd.runtime.peers import ObsFeed
from sparkd.runtime.planner import slot_buffer_name
from sparkd.wire import BridgeSlots, Instruction, Obs, VlmHidden, VlmToken

log = logging.getLogger(__name__)

NAME = "reasoner"
N_FRAMES = 8
FOV_DEG = 90.0  # the camera's (`SimSettings.fov_deg`), for the seek front-end's geometry


@dataclass
class Out:
    available: float
    msg: Any
    slots: np.ndarray | None = None  # also written to the slot buffer when released


class Reasoner:
    def __init__(self, comp: Component) -> None:
        import torch

        from sparkd.models.vlm import VlmReasoner

        self.comp = comp
        rcfg: dict[str, Any] = dict(comp.cfg.get("reasoner", {}))
        torch.manual_seed(
            0
        )  # a model without a shipped checkpoint is the same random one everywhere
        self.min_cycle = float(rcfg.get("min_cycle_s", 0.5))
        self.max_tokens = rcfg.get("max_tokens")
        self.backend = str(rcfg.get("backend", "embedded"))
        self.vlm: Any
        if self.backend == "hf":
            from sparkd.models.hf import HfReasoner

            self.vlm = HfReasoner.load(
                str(rcfg["model_path"]),
                stream_layers=rcfg.get("stream_layers"),
                dtype=getattr(torch, str(rcfg.get("dtype", "float32"))),
                device=str(rcfg.get("device", "cpu")),
            )
        else:
            self.vlm = VlmReasoner.load(rcfg.get("model_path") or rcfg.get("checkpoint"))
        self.front_end = str(rcfg.get("front_end", "vlm"))
        self.detector: Any = None
        xattn_path = rcfg.get("bridge_checkpoint")
        meanpool_path = rcfg.get("meanpool_checkpoint")
        if self.front_end == "seek":
            from sparkd.models.checkpoint import asset_dir
            from sparkd.models.detector import TargetDetector

            if self.backend != "embedded":
                raise ValueError(
                    f"reasoner.front_end seek needs backend embedded, not {self.backend!r}"
                )
            self.detector = TargetDetector.load(rcfg.get("detector_checkpoint"))
            self.fov_deg = float(dict(comp.cfg.get("sim", {})).get("fov_deg", FOV_DEG))
            self.size_check = bool(rcfg.get("seek_size_check", True))
            clamp = rcfg.get("seek_turn_clamp_deg")
            self.turn_clamp_deg = float(clamp) if clamp is not None else None
            self.route_memory = bool(rcfg.get("seek_route_memory", False))
            self.wall_lines = bool(rcfg.get("seek_wall_lines", False))
            self.frontier_gain = float(rcfg.get("seek_frontier_gain", 0.0))
            self.frontier_hold_m = float(rcfg.get("seek_frontier_hold_m", 0.0))
            self.room_net: Any = None
            self.room_extents: Any = None  # the same recogniser, for the own map's rooms
            use_net = bool(rcfg.get("seek_room_net", False))
            use_extents = bool(rcfg.get("seek_room_extents", False))
            self.extents_hold = bool(rcfg.get("seek_extents_hold", False))
            if use_net or use_extents:
                from sparkd.models.room_net import RoomRecogniser

                path = rcfg.get("room_net_checkpoint")
                rec = RoomRecogniser.load(str(path) if path is not None else None)
                self.room_net = rec if use_net else None
                self.room_extents = rec if use_extents else None
            xattn_path = xattn_path or str(asset_dir("bridge_label"))
            meanpool_path = meanpool_path or str(asset_dir("bridge_meanpool_label"))
        self.seeker: Any = None  # the episode's Seeker (front_end seek)
        self._seeker_episode = ""
        self.seek_no_target = 0  # episodes whose instruction names no target the seeker knows
        # of the seekers of past episodes
        self._seek_past = {
            "refuted": 0,
            "room_vetoes": 0,
            "room_net_vetoes": 0,
            "extent_vetoes": 0,
            "extent_releases": 0,
            "size_vetoes": 0,
        }
        self.say_refused = 0  # front-end answers with a word outside the VLM's vocabulary
        self._bridge_paths = {
            "xattn": xattn_path,
            "meanpool": meanpool_path,
        }
        self._bridges: dict[str, Any] = {}
        layers = len(self.vlm.stream_layers)
        probe = self.bridge("xattn")(np.zeros((1, layers, self.vlm.hidden_dim), np.float32))
        self.slot_shape: tuple[int, int] = tuple(probe.shape)  # type: ignore[assignment]
        name = slot_buffer_name(comp.keys.prefix, comp.keys.robot)
        _unlink_stale(name)
        try:
            self.buffer: SlotBuffer | None = comp.closing(
                SlotBuffer.create(name, self.slot_shape, np.float32)
            )
        except (SlotBufferError, OSError) as e:
            log.warning("no shared-memory slot buffer (%s); zenoh only", e)
            self.buffer = None
        keys, c = comp.keys, comp.counters
        self.obs = ObsFeed(comp)  # the observation to use at a tick (`runtime.peers`)
        self.instr = comp.closing(
            Subscriber(  # direct: in order with the simulator's observations and acks
                comp.session,
                keys.instruction,
                latest=True,
                counters=c,
                msg_type=Instruction,
                direct=True,
            )
        )
        self.pub_token = comp.publisher(keys.vlm_token)
        self.pub_hidden = comp.publisher(keys.vlm_hidden)
        self.pub_slots = comp.publisher(keys.bridge_slots)
        self.frames: deque[np.ndarray] = deque(maxlen=N_FRAMES)
        self._last_obs_seq = -1
        self._cycle_obs_seq = -1  # seq of the observation the last cycle started from
        self._episode = ""  # of the frames kept
        self._ctl_episode = ""  # of the episode control last seen
        self.discarded = 0  # outputs of an ended episode's cycle, never released
        self.cycles_refused = 0  # cycles a method could not run (no bridge for it)
        self.cycle = 0
        self.pending: deque[Out] = deque()
        self.next_start = -1e18
        self.wall = WallClock()
        self._latency_spec = ""
        self.latency = LatencyModel.from_spec("zero")

    def bridge(self, kind: str) -> Any:
        """The bridge of `kind`, loaded on first use (`load_bridge`)."""
        if kind not in self._bridges:
            self._bridges[kind] = load_bridge(
                self._bridge_paths.get(kind),
                kind,
                self.backend,
                len(self.vlm.stream_layers),
                self.vlm.hidden_dim,
            )
        return self._bridges[kind]

    def _collect_frame(self, now: float) -> Obs | None:
        obs = self.obs.latest(now)
        if obs is None:
            return None
        if obs.episode_id != self._episode:  # new episode: old frames are another place
            self.frames.clear()
            self._episode = obs.episode_id
        if obs.seq != self._last_obs_seq:
            self._last_obs_seq = obs.seq
            self.frames.append(np.asarray(obs.rgb))
        return obs

    def _seek_step(self, obs: Obs, episode_id: str) -> None:
        """Fold the observation into the episode's seeker (made on its first observation)."""
        from sparkd.models.detector import QueryError
        from sparkd.models.seeker import Seeker

        if obs.episode_id != episode_id:
            return
        if self._seeker_episode != episode_id:
            instr = self.instr.latest()
            if instr is None or instr.episode_id != episode_id:
                return  # the instruction comes first; wait for it
            self._seeker_episode = episode_id
            if self.seeker is not None:
                for k in self._seek_past:
                    self._seek_past[k] += getattr(self.seeker, k)
            try:
                self.seeker = Seeker(
                    instr.text,
                    self.detector,
                    np.asarray(obs.pose),
                    self.fov_deg,
                    size_check=self.size_check,
                    turn_clamp_deg=self.turn_clamp_deg,
                    room_net=self.room_net,
                    room_extents=self.room_extents,
                    extents_hold=self.extents_hold,
                    route_memory=self.route_memory,
                    wall_lines=self.wall_lines,
                    explore_gain=self.frontier_gain,
                    explore_hold_m=self.frontier_hold_m,
                )
            except QueryError as e:
                self.seek_no_target += 1
                self.seeker = None
                log.error("episode %s: %s; the VLM answers itself", episode_id, e)
        if self.seeker is not None:
            self.seeker.step(obs.pose, obs.rgb, obs.depth, float(obs.stamp))

    def seek_count(self, what: str) -> int:
        """Estimates the seekers refused over all episodes: `refuted` (not sure on arrival),
        `room_vetoes` (beside an object the named room cannot hold, or, of those,
        `room_net_vetoes`: where the room recogniser reads another room, and `extent_vetoes`: in a
        room of the own map read whole as another kind; `extent_releases`: of those held, let go
        again) or `size_vetoes` (sure, but of another size than the target's name)."""
        now = getattr(self.seeker, what) if self.seeker is not None else 0
        return self._seek_past[what] + int(now)

    def release(self, now: float) -> None:
        # Sim clock: put an output on the bus one tick before it is due (consumers keep it
        # until their clock reaches `available`), so it is there before that tick starts —
        # never racing a consumer working on the same tick. Lockstep runs stay deterministic.
        horizon = now + (self.comp.args.dt if self.comp.sim is not None else 0.0)
        while self.pending and self.pending[0].available <= horizon + 1e-9:
            self._emit(self.pending.popleft())

    def _emit(self, out: Out) -> None:
        if isinstance(out.msg, VlmToken):
            self.pub_token.put(out.msg)
        elif isinstance(out.msg, VlmHidden):
            self.pub_hidden.put(out.msg)
        else:
            self.pub_slots.put(out.msg)
            if self.buffer is not None and out.slots is not None:
                m = out.msg
                self.buffer.write(out.slots, m.cycle, m.k, m.available)

    def step(self, now: float) -> None:
        """Called every tick (sim) or every few ms (wall)."""
        assert self.comp.control is not None
        ctl = self.comp.control.latest
        if ctl.episode_id != self._ctl_episode:
            # A new episode starts clean: the old one's unreleased outputs are for nobody (they
            # are counted), and its first cycle does not wait for the old one's cycle timing, so
            # an episode's run does not depend on what this process did before.
            self._ctl_episode = ctl.episode_id
            self.discarded += len(self.pending)
            self.pending.clear()
            self.next_start = -1e18
        obs = self._collect_frame(now)
        if obs is not None and self.detector is not None and ctl.method not in POINT_METHODS:
            self._seek_step(obs, ctl.episode_id)
        self.release(now)
        if self.pending or now + 1e-9 < self.next_start:
            return
        if ctl.method in POINT_METHODS:
            return
        instr = self.instr.latest()
        if obs is None or instr is None or not self.frames:
            return
        if ctl.active and (instr.episode_id != ctl.episode_id or obs.episode_id != ctl.episode_id):
            return
        if ctl.method == "single" and obs.seq == self._cycle_obs_seq:
            # Reason-then-act: the next cycle reasons on the frame seen after the last action
            # (a simulator publishes none while the action executes), not on the old one again.
            return
        self._cycle_obs_seq = obs.seq
        if ctl.latency != self._latency_spec:
            try:
                self.latency = LatencyModel.from_spec(ctl.latency)
            except ValueError:
                log.error("bad latency spec %r; using zero", ctl.latency)
                self.latency = LatencyModel.from_spec("zero")
            self._latency_spec = ctl.latency
        self.next_start = now + self.min_cycle
        self.cycle += 1
        say = None
        if self.seeker is not None and self._seeker_episode == ctl.episode_id:
            say = self.seeker.answer(np.asarray(obs.pose))
        self.run_cycle(now, ctl.method, instr.text, float(obs.stamp), say)
        self.release(now)  # zero-cost outputs belong to this very tick

    def run_cycle(
        self, start: float, method: str, text: str, obs_stamp: float, say: str | None = None
    ) -> None:
        sim = self.comp.sim is not None
        frames = np.stack(list(self.frames))  # (F, h, w, 3)
        kind = "meanpool" if method == "meanpool" else "xattn"
        per_token = method in ("stream", "meanpool")
        use_bridge = method != "single"
        try:
            bridge = self.bridge(kind) if use_bridge else None
        except ValueError as e:  # e.g. hf without a meanpool bridge: this method cannot run
            if not self.cycles_refused:
                log.error("cycles not run (counted in cycles_refused): %s", e)
            self.cycles_refused += 1
            return
        layers = tuple(int(x) for x in self.vlm.stream_layers)
        hist: list[np.ndarray] = []
        t = start
        t_mark = self.wall.now()
        first = True
        if say is not None and self.vlm.unknown_words(say):  # it cannot say that: it answers
            self.say_refused += 1
            log.error("front-end answer %r has words outside the VLM's vocabulary", say)
            say = None
        steps = (  # only the embedded VLM takes `say` (front_end seek requires it)
            self.vlm.generate(frames, text, self.max_tokens)
            if say is None
            else self.vlm.generate(frames, text, self.max_tokens, say=say)
        )
        for step in steps:
            if self.comp.stop.is_set():
                return
            measured = self.wall.now() - t_mark
            if sim:
                if first:
                    t += self.latency.cost("prefill", measured)
                else:
                    t += self.latency.cost("token", measured)
            else:
                t = self.wall.now()
            first = False
            hidden = np.asarray(step.hidden, np.float32)  # (L, D)
            self._out(
                Out(
                    t,
                    VlmToken(
                        stamp=t,
                        available=t,
                        cycle=self.cycle,
                        k=step.k,
                        token_id=step.token_id,
                        text=step.text,
                        final=step.final,
                    ),
                )
            )
            if hidden.shape[0] == len(layers) and hidden.size:
                hist.append(hidden)
                self._out(
                    Out(
                        t,
                        VlmHidden(
                            stamp=t,
                            available=t,
                            cycle=self.cycle,
                            k=step.k,
                            layers=layers,
                            hidden=hidden.astype(np.float16),
                        ),
                    )
                )
            if bridge is not None and hist and (per_token or step.final):
                b0 = self.wall.now()
                slots = np.asarray(bridge(np.stack(hist)), np.float32)  # (N, d) from H^(1:k)
                t = (
                    t + self.latency.cost("bridge", self.wall.now() - b0)
                    if sim
                    else self.wall.now()
                )
                msg = BridgeSlots(
                    stamp=t,
                    available=t,
                    cycle=self.cycle,
                    k=step.k,
                    slots=slots,
                    obs_stamp=obs_stamp,
                    final=step.final,
                )
                self._out(Out(t, msg, slots))
            t_mark = self.wall.now()
        # The next cycle may start once this one has ended in clock time.
        self.next_start = max(self.next_start, t)

    def _out(self, out: Out) -> None:
        if self.comp.sim is None:
            self._emit(out)
        else:
            self.pending.append(out)


def load_bridge(path: Any, kind: str, backend: str, n_layers: int, hidden_dim: int) -> Any:
    """The `kind` bridge at `path` (None: the shipped one, embedded VLM only), checked to take
    the `n_layers` × `hidden_dim` hidden states the VLM streams; ValueError says what is wrong."""
    from sparkd.models.bridge import LatentBridge

    if path is None and backend == "hf":
        key = "bridge_checkpoint" if kind == "xattn" else f"{kind}_checkpoint"
        raise ValueError(
            f"backend hf has no {kind} bridge: set reasoner.{key} to one trained on this "
            "model's hidden states (sparkd train bridge --hf PATH --out DIR)"
        )
    bridge = LatentBridge.load(None if path is None else str(path), kind=kind)
    have = (bridge.cfg.n_layers, bridge.cfg.hidden_dim)
    if have != (n_layers, hidden_dim):
        raise ValueError(
            f"the {kind} bridge {path or '(shipped)'} takes {have[0]} layers × {have[1]} wide "
            f"hidden states, but the VLM streams {n_layers} × {hidden_dim}"
        )
    return bridge


def _unlink_stale(name: str) -> None:
    """A reasoner killed with -9 leaves its block behind; the new one replaces it."""
    path = f"/dev/shm/{name}"
    if os.path.exists(path):
        with contextlib.suppress(OSError):
            os.unlink(path)


def main(comp: Component) -> None:
    r = Reasoner(comp)
    comp.extra_values = lambda: {
        "models_loaded": 1.0,
        "cycle": float(r.cycle),
        "obs_barrier_timeouts": float(r.obs.timeouts),
        "outputs_discarded": float(r.discarded),
        "cycles_refused": float(r.cycles_refused),
        "seek_no_target": float(r.seek_no_target),
        "seek_refuted": float(r.seek_count("refuted")),
        "seek_room_vetoes": float(r.seek_count("room_vetoes")),
        "seek_room_net_vetoes": float(r.seek_count("room_net_vetoes")),
        "seek_extent_vetoes": float(r.seek_count("extent_vetoes")),
        "seek_extent_releases": float(r.seek_count("extent_releases")),
        "seek_size_vetoes": float(r.seek_count("size_vetoes")),
        "say_refused": float(r.say_refused),
    }
    for now in comp.ticks(0.01):
        r.step(now)


if __name__ == "__main__":
    raise SystemExit(run_component(main, NAME))
