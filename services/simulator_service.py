"""The simulator service: N simulated NAOs on the bus, in real time or in lockstep.

Every robot has its own PyBullet world (its own DIRECT client), not one shared world. Why: a
robot's trajectory then depends only on its own seed and requests, so a robot on the bus is the
same robot as in a campaign (tested: lockstep over the bus equals in-process, bit for bit), a slow
or dead controller of one robot cannot perturb another's physics, and robots can be reset, put
back or pushed one at a time. The price is that robots never touch each other; get-ups in the SPL
happen where a robot fell, and the rules' "disturbed" case is produced by pushes instead.

Modes:
- **realtime**: a 100 Hz tick against the monotonic clock. Each tick sends every robot's prepared
  frame and truth, waits while the answers come in, then steps each robot's next frame with the
  newest request it had at the tick (pipelined; the actuators' request pipeline is one entry
  shorter, so every request acts at the same frame as in lockstep: `_pipelined_tick`). With
  `--no-pipeline` each tick steps and then sends, and the controller's time to answer is the frame
  minus the physics. A frame is *late* when it is published after the end of its 10 ms slot, or
  when its controller's answer had not arrived by the next tick (`missed_requests`); both are
  counted, per robot.
- **lockstep**: frame k+1 is simulated only once the request answering frame k (its `frame`
  echo) has arrived; after `lockstep_timeout` the frame counts a miss and the last request runs.
  While it waits the frame is republished every 100 ms, so a controller that starts late finds it.

Per robot it subscribes `joint_request` (checked, clipped to the joint limits, else dropped and
counted) and `sim/cmd` (reset, stand, push), answers `sim/reset` queries (the bus proxy robot),
publishes `sensors` and `truth` with (seq, send time) in the attachment, holds a liveliness token
`alive/sim`, and answers `stats/sim` with its counters. PyBullet is only called from the main
thread; callbacks only store and signal (stepSimulation holds the GIL, so they stay tiny).
"""
from __future__ import annotations

import argparse
import gc
import json
import logging
import math
import queue
import signal
import sys
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from getup_core.judging import upright_on_feet
from getup_core.messages import FRAME_SECONDS, JointRequest

from .bus import session as zs
from .bus import wire
from .bus.keys import Keys, check_robot
from .robot import SimRobot
from .sim.factory import TrialSpec

log = logging.getLogger("nao.sim")
FALL_PUSH_NS = 4.0  # [N s] the push that topples a standing NAO (scenarios.FALL_PUSH_IMPULSE)


@dataclass
class FallSchedule:
    """`random`: a robot that has stood for a random 5-12 s is pushed over (front or back, seeded);
    `none`: robots fall only by themselves."""

    kind: str = "none"
    min_s: float = 5.0
    max_s: float = 12.0

    @staticmethod
    def parse(text: str) -> "FallSchedule":
        if text not in ("none", "random"):
            raise ValueError(f"--falls {text!r}: choose none or random")
        return FallSchedule(text)


@dataclass
class _Robot:
    name: str
    spec: TrialSpec
    robot: SimRobot = field(default_factory=lambda: SimRobot())
    request: JointRequest | None = None  # the newest request received
    frame_no: int = 0  # the frame last published
    pub_ns: dict = field(default_factory=dict)  # frame -> send time [ns] (recent ones)
    answered: threading.Event = field(default_factory=threading.Event)
    seq: int = 0
    latencies_ms: list = field(default_factory=list)
    # the latency split at the controller's send time (its attachment; one clock on one host):
    # frame send -> request send (hop out and the controller's work) and request send -> receipt
    out_ms: list = field(default_factory=list)
    back_ms: list = field(default_factory=list)
    late_answers: list = field(default_factory=list)  # (frame, total, out, back) [ms] of the first 50 answers after their tick
    frames: int = 0
    late_frames: int = 0
    late_at: list = field(default_factory=list)  # (frame, late|missed, loop time, monotonic time) of the first 500
    missed_requests: int = 0
    lost_frames: int = 0  # frames late or unanswered by the next tick, each frame counted once
    last_lost: int = -1
    resets: int = 0
    pushes: int = 0
    upright_s: float = 0.0
    push_after_s: float | None = None
    disturbed_until: float = -1.0
    last_truth: object = None
    pending: tuple | None = None  # (frame, sensor payload, truth payload), prepared, not yet sent
    sent: object = None  # the frame last sent
    apply: JointRequest | None = None  # pipelined: the request queued at the next physics step
    physics_s: float = 0.004  # pipelined: a decaying maximum of one step's physics, for the wait


def _count_loss(r: _Robot, kind: str, t0: float | None = None) -> None:
    """One late frame or missed request (kind "late" or "missed") of the robot's last published
    frame: its counter; the frame as lost, once however many ways it was late (keyed on the count
    of frames published, which a reset does not restart, unlike the frame number); and, given the
    loop's start t0, its place among the first 500 listed."""
    if kind == "late":
        r.late_frames += 1
    else:
        r.missed_requests += 1
    if r.frames != r.last_lost:
        r.lost_frames += 1
        r.last_lost = r.frames
    if t0 is not None and len(r.late_at) < 500:
        now = time.monotonic()
        r.late_at.append((r.frame_no, kind, round(now - t0, 2), now))


class SimulatorService:
    def __init__(self, session, robots: dict[str, TrialSpec], keys: Keys = Keys(), mode: str = "realtime",
                 falls_schedule: FallSchedule = FallSchedule(), seed: int = 0, lockstep_timeout: float = 2.0,
                 start_timeout: float = 30.0, truth_detail: bool = False, shard: tuple[int, int] = (0, 1),
                 pipeline: bool | None = None) -> None:
        if mode not in ("realtime", "lockstep"):
            raise ValueError(f"--mode {mode!r}: choose realtime or lockstep")
        if pipeline and mode != "realtime":
            raise ValueError("the pipeline is for real-time mode only (lockstep steps on each answer)")
        self.pipeline = mode == "realtime" if pipeline is None else pipeline  # real time: pipelined unless asked not to
        self.session = session
        self.keys = keys
        self.mode = mode
        self.falls = falls_schedule
        # one process keeps its historic stream; each shard of several draws its own falls
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 7] if shard[1] == 1 else [seed, 7, *shard]))
        self.shard = shard
        self.lockstep_timeout = lockstep_timeout
        self.start_timeout = start_timeout
        self.truth_detail = truth_detail
        self.drops = wire.Drops("sim")
        self.commands: queue.Queue = queue.Queue()
        self.stop = threading.Event()
        self.robots = {name: _Robot(check_robot(name), spec) for name, spec in robots.items()}
        self._limits = None
        self._decl = []
        self.tick_late = 0
        self.ticks = 0

    # ------------------------------------------------------------------ bus
    def _declare(self) -> None:
        from .motion_loader import limits

        self._limits = limits()
        s = self.session
        for r in self.robots.values():
            r.pub_sensors = zs.loop_publisher(s, self.keys.sensors(r.name))
            r.pub_truth = s.declare_publisher(self.keys.truth(r.name))
            self._decl.append(s.declare_subscriber(self.keys.joint_request(r.name), zs.direct(self._on_request(r))))
            self._decl.append(s.declare_subscriber(self.keys.sim_cmd(r.name), self._on_cmd(r)))
            self._decl.append(s.declare_queryable(self.keys.sim_reset(r.name), self._on_reset_query(r)))
            self._decl.append(s.liveliness().declare_token(self.keys.alive(r.name, "sim")))
        self._decl.append(s.declare_queryable(self.keys.stats("sim"), self._on_stats))

    def _on_request(self, r: _Robot):
        def cb(sample) -> None:
            now = time.monotonic_ns()
            req = self.drops.decode("joint_request", sample)
            if req is None:
                return
            req.angles = self._limits.clip(req.angles)  # a request never leaves the joint limits
            if req.frame < 0 and (self.mode == "lockstep" or (r.request is not None and r.request.frame == r.frame_no)):
                return  # a controller's safe hold never replaces an answer to the current frame
            r.request = req
            t = r.pub_ns.get(req.frame)
            if req.frame == r.frame_no:
                if t is not None and not r.answered.is_set():
                    r.latencies_ms.append((now - t) / 1e6)
                    sent = _send_time(sample, t, now)
                    if sent is not None:
                        r.out_ms.append((sent - t) / 1e6)
                        r.back_ms.append((now - sent) / 1e6)
                r.answered.set()
            elif t is not None and req.frame >= 0 and len(r.late_answers) < 50:  # an answer after its tick
                sent = _send_time(sample, t, now)
                r.late_answers.append((req.frame, round((now - t) / 1e6, 2),
                                       None if sent is None else round((sent - t) / 1e6, 2),
                                       None if sent is None else round((now - sent) / 1e6, 2)))
        return cb

    def _on_cmd(self, r: _Robot):
        key = self.keys.sim_cmd(r.name)

        def cb(sample) -> None:
            try:
                cmd = _check_cmd(wire.decode_raw(sample.payload.to_bytes()))
            except (wire.WireError, ValueError) as e:
                self.drops.drop(key, e)
                return
            self.commands.put((r, cmd, None))
        return cb

    def _on_reset_query(self, r: _Robot):
        key = self.keys.sim_reset(r.name)

        def cb(query) -> None:
            try:
                cmd = _check_cmd(wire.decode_raw(query.payload.to_bytes() if query.payload is not None else b""))
                if cmd["cmd"] != "reset":
                    raise ValueError("sim/reset: expects a reset command")
            except (wire.WireError, ValueError) as e:
                self.drops.drop(key, e)
                query.reply_err(str(e))
                return
            done: queue.Queue = queue.Queue()
            self.commands.put((r, cmd, done))
            try:
                payload = done.get(timeout=30.0)
            except queue.Empty:
                query.reply_err("sim/reset: timed out")
                return
            query.reply(key, payload)
        return cb

    def _on_stats(self, query) -> None:
        query.reply(self.keys.stats("sim"), json.dumps(self.stats()).encode())

    # ------------------------------------------------------------------ commands (main thread)
    def _apply_commands(self) -> None:
        while True:
            try:
                r, cmd, done = self.commands.get_nowait()
            except queue.Empty:
                return
            c = cmd["cmd"]
            if c == "reset":
                spec = cmd.get("spec")
                if spec is not None:
                    r.spec = TrialSpec(**spec)
                self._reset(r, r.spec)
            elif c == "stand":  # put back standing after a penalty: a fresh robot in the stand
                r.resets += 1
                self._reset(r, TrialSpec(scenario="standing", seed=r.spec.seed * 1000 + r.resets, profile=r.spec.profile))
            elif c == "push":
                self._push(r, cmd.get("side", "back"), float(cmd.get("impulse", FALL_PUSH_NS)))
            if done is not None:
                done.put(wire.encode("sensor_frame", r.sent))

    def _reset(self, r: _Robot, spec: TrialSpec) -> None:
        frame = r.robot.reset(spec)  # new world, frame counter from 1: the controller starts a new life
        r.request = None
        r.upright_s = 0.0
        r.push_after_s = None
        r.pub_ns.clear()
        self._publish(r, frame)
        if self.pipeline:
            shorten_pipeline(r.robot)
            r.apply = None
            self._compute(r)  # frame 2, sent at the next tick

    def _push(self, r: _Robot, side: str, impulse: float) -> None:
        from .sim.world import Push

        sim = r.robot.sim
        sim.cfg.world.pushes.append(Push(sim.time + FRAME_SECONDS, side, impulse=impulse))
        r.pushes += 1
        r.disturbed_until = sim.time + 0.5

    # ------------------------------------------------------------------ stepping
    def _publish(self, r: _Robot, frame) -> None:
        self._prepare(r, frame)
        self._send(r)

    def _prepare(self, r: _Robot, frame) -> None:
        """The frame and its ground truth, encoded, ready to send (the truth is read now, from the
        world the frame was measured in)."""
        sim = r.robot.sim
        gt = r.robot.truth()
        gt.disturbed = sim.time <= r.disturbed_until
        if self.truth_detail:
            gt.com_foot = tuple(float(v) for v in sim.true_com_foot())
        r.last_truth = gt
        r.pending = (frame, wire.encode("sensor_frame", frame), wire.encode("ground_truth", gt))

    def _send(self, r: _Robot) -> None:
        frame, sensors, truth = r.pending
        r.pending = None
        r.sent = frame
        r.frame_no = frame.frame
        r.answered.clear()
        now = time.monotonic_ns()
        r.pub_ns[frame.frame] = now
        r.pub_ns.pop(frame.frame - 200, None)
        r.seq += 1
        r.pub_sensors.put(sensors, attachment=wire.attachment(r.seq, now))
        r.pub_truth.put(truth, attachment=wire.attachment(r.seq, now))
        r.frames += 1

    def _compute(self, r: _Robot) -> None:
        """Pipelined: the next frame's physics, with the request received by this tick (`r.apply`),
        prepared to be sent at the next tick; its duration feeds the wait before the next one."""
        a = time.monotonic()
        self._prepare(r, r.robot.step(_or_hold(r, r.apply)))
        self._schedule_falls(r)
        r.physics_s = max(time.monotonic() - a, 0.98 * r.physics_s)

    def _step(self, r: _Robot) -> None:
        frame = r.robot.step(_or_hold(r, r.request))
        self._publish(r, frame)
        self._schedule_falls(r)

    def _schedule_falls(self, r: _Robot) -> None:
        if self.falls.kind != "random":
            return
        gt = r.last_truth
        up = upright_on_feet(gt)
        r.upright_s = r.upright_s + FRAME_SECONDS if up else 0.0
        if r.push_after_s is None:
            r.push_after_s = float(self.rng.uniform(self.falls.min_s, self.falls.max_s))
        if r.upright_s >= r.push_after_s:
            self._push(r, "back" if self.rng.random() < 0.5 else "front", FALL_PUSH_NS)
            r.upright_s = 0.0
            r.push_after_s = None

    def _wait_answers(self, first: bool) -> None:
        deadline = time.monotonic() + (self.start_timeout if first else self.lockstep_timeout)
        for r in self.robots.values():
            while not r.answered.is_set():
                remaining = deadline - time.monotonic()
                if remaining <= 0 or self.stop.is_set():
                    _count_loss(r, "missed")
                    break
                if r.answered.wait(min(0.1, remaining)):
                    break
                self._apply_commands()
                if not r.answered.is_set():  # republish for a controller that joined late
                    r.pub_sensors.put(wire.encode("sensor_frame", r.robot.sim.last_frame),
                                      attachment=wire.attachment(r.seq, time.monotonic_ns()))

    def _phase(self, t: float) -> float:
        """The first tick at or after t in this shard's phase: shard I of K ticks I/K of a frame
        after the 10 ms grid of the monotonic clock, which every process on the host shares, so
        that K processes step their physics one after the other instead of all at once (one
        process: t itself)."""
        i, k = self.shard
        if k == 1:
            return t
        offset = FRAME_SECONDS * i / k
        return t + ((offset - t) % FRAME_SECONDS)

    def run(self, duration: float | None = None) -> dict:
        self._declare()
        for r in self.robots.values():
            self._reset(r, r.spec)
        gc.collect()
        gc.freeze()  # what exists now is never scanned again: shorter collector pauses in the 100 Hz loop
        t0 = time.monotonic()
        first = True
        next_tick = self._phase(t0 + FRAME_SECONDS)
        try:
            while not self.stop.is_set() and (duration is None or time.monotonic() - t0 < duration):
                self._apply_commands()
                if self.mode == "lockstep":
                    self._wait_answers(first)
                    first = False
                    for r in self.robots.values():
                        self._step(r)
                    continue
                slot_end = (self._pipelined_tick if self.pipeline else self._stepwise_tick)(next_tick, t0)
                if time.monotonic() > slot_end:
                    self.tick_late += 1
                self.ticks += 1
                next_tick += FRAME_SECONDS
                if time.monotonic() > next_tick + 0.5:  # far behind (a stall): re-anchor, don't burst
                    next_tick = self._phase(time.monotonic() + FRAME_SECONDS)
        finally:
            for d in self._decl:
                try:
                    d.undeclare()
                except Exception:
                    pass
            for r in self.robots.values():
                r.robot.close()
        return self.stats()

    def _at_tick(self, slot_end: float, t0: float, act) -> None:
        """`act(robot)` for every robot at the tick, counting a robot whose answer to the last frame
        had not come (missed) and one whose frame went out after its slot (late)."""
        for r in self.robots.values():
            if r.frames > 1 and not r.answered.is_set():
                _count_loss(r, "missed", t0)
            act(r)
            if time.monotonic() > slot_end:
                _count_loss(r, "late", t0)

    def _stepwise_tick(self, tick: float, t0: float) -> float:
        """`--no-pipeline`: sleep to the tick, then step every robot with the newest request it
        holds and send its frame (the controller answers in the frame minus the physics). Returns
        the slot's end."""
        slot_end = _sleep_to(tick)
        self._at_tick(slot_end, t0, self._step)
        return slot_end

    def _pipelined_tick(self, tick: float, t0: float) -> float:
        """Send every robot's prepared frame at the tick, let the answers come in while the GIL
        is free, then step each robot's physics for the next tick with the request that was in
        by this one. Request k is queued at step k+1 as without the pipeline, and the actuators'
        pipeline is one frame shorter (`shorten_pipeline`), so the robot is the same robot with the
        same delay; the controller gets the whole frame to answer, not the frame minus the physics.
        Returns the slot's end."""
        slot_end = _sleep_to(tick)
        self._at_tick(slot_end, t0, self._send_pipelined)
        physics = sum(r.physics_s for r in self.robots.values()) + PIPELINE_MARGIN_S
        for r in self.robots.values():
            left = slot_end - physics - time.monotonic()
            if left > 0:
                r.answered.wait(left)
        self._apply_commands()
        for r in self.robots.values():
            if r.pending is None:  # not reset by a command just now
                self._compute(r)
        return slot_end

    def _send_pipelined(self, r: _Robot) -> None:
        r.apply = r.request  # what the next physics step queues: the request in by this tick
        self._send(r)

    def stats(self) -> dict:
        out = {"mode": self.mode, "pipeline": self.pipeline, "robots": {}, "drops": self.drops.to_dict(), "ticks": self.ticks,
               "late_ticks": self.tick_late}
        all_lat = []
        for r in self.robots.values():
            lat = list(r.latencies_ms)
            all_lat += lat
            out["robots"][r.name] = {"frames": r.frames, "late_frames": r.late_frames,
                                     "missed_requests": r.missed_requests, "lost_frames": r.lost_frames, "pushes": r.pushes,
                                     "resets": r.resets, "latency_ms": _pct(lat), "first_late": r.late_at,
                                     "latency_split_ms": {"frame_to_request_send": _pct(r.out_ms),
                                                          "request_send_to_receipt": _pct(r.back_ms)},
                                     "late_answers": r.late_answers}
        frames = sum(r.frames for r in self.robots.values())
        late = sum(r.late_frames for r in self.robots.values())
        missed = sum(r.missed_requests for r in self.robots.values())
        out["frames"] = frames
        out["late_frames"] = late  # published after the end of their 10 ms slot
        out["missed_requests"] = missed  # the answer had not arrived by the next tick (lockstep: by the timeout)
        # late + missed over frames: one frame can be both, so this exceeds 1 when the simulator cannot keep up
        out["late_share"] = round((late + missed) / frames, 6) if frames else None
        lost = sum(r.lost_frames for r in self.robots.values())
        out["lost_frames"] = lost  # frames late, unanswered by the next tick, or both: each once
        out["lost_share"] = round(lost / frames, 6) if frames else None
        out["latency_ms"] = _pct(all_lat)
        return out


def _or_hold(r: _Robot, req: JointRequest | None) -> JointRequest:
    """The request, or before any has come the simulator's own hold of the start pose."""
    return req if req is not None else JointRequest(r.robot.start.pose, r.robot.scenario.hold)


def _sleep_to(tick: float) -> float:
    """Sleep until the tick (monotonic clock); the end of its 10 ms slot."""
    delay = tick - time.monotonic()
    if delay > 0:
        time.sleep(delay)
    return tick + FRAME_SECONDS


PIPELINE_MARGIN_S = 0.001  # the wait for answers ends this long before the physics must start


def shorten_pipeline(robot) -> None:
    """One entry less in the actuators' request pipeline: the pipelined service queues each
    request one physics step later than the step loop does (frame k+1 is stepped before request
    k is in), so with one entry less every request still acts at the same frame."""
    robot.sim.act.queue.popleft()


def _send_time(sample, t_frame: int, t_now: int) -> int | None:
    """The request's send time [ns] from its attachment, if it lies between the frame's send and
    the receipt (one monotonic clock on one host); decoded only for answers that are timed."""
    att = wire.read_attachment(sample.attachment)
    return att[1] if att is not None and t_frame <= att[1] <= t_now else None


def _pct(xs) -> dict:
    if not xs:
        return {"n": 0}
    a = np.asarray(xs)
    return {"n": int(a.size), "p50": round(float(np.percentile(a, 50)), 3), "p99": round(float(np.percentile(a, 99)), 3),
            "max": round(float(a.max()), 3)}




def _check_cmd(d: dict) -> dict:
    """A sim command: {"cmd": reset [spec] | stand | push [side, impulse]}; raises ValueError."""
    c = d.get("cmd")
    if c not in wire.SIM_CMDS:
        raise ValueError(f"sim command: 'cmd' {c!r} is not one of {', '.join(wire.SIM_CMDS)}")
    out = {"cmd": c}
    if c == "reset" and d.get("spec") is not None:
        spec = d["spec"]
        if not isinstance(spec, dict) or set(spec) - set(wire.SIM_SPEC_FIELDS):
            raise ValueError(f"sim command: 'spec' must be a mapping of {', '.join(wire.SIM_SPEC_FIELDS)}")
        TrialSpec(**spec).validate()
        out["spec"] = spec
    if c == "push":
        side = d.get("side", "back")
        imp = d.get("impulse", FALL_PUSH_NS)
        if side not in ("front", "back") or isinstance(imp, bool) or not isinstance(imp, (int, float)) \
                or not (math.isfinite(imp) and 0 < imp <= 20):
            raise ValueError("sim command: push needs side front|back and impulse in (0, 20] N s")
        out.update(side=side, impulse=float(imp))
    return out


def robot_specs(n: int, scenario: str | None, profile: str, seed: int, names: list[str] | None = None,
                shard: tuple[int, int] = (0, 1)) -> dict:
    """r1..rN; without a scenario the robots start lying, front and back in turn. A shard (i, k)
    keeps the robots whose index is i modulo k, each with the spec it has unsharded, so that k
    simulator processes together run the same robots as one."""
    names = names or [f"r{i + 1}" for i in range(n)]
    i_shard, k = shard
    return {name: TrialSpec(scenario=scenario or ("front" if i % 2 == 0 else "back"), seed=seed + i, profile=profile)
            for i, name in enumerate(names) if i % k == i_shard}


def parse_shard(text: str, robots: int) -> tuple[int, int]:
    """"I/K" (0 <= I < K <= robots): this process simulates every K-th robot from the I-th."""
    try:
        i, k = (int(x) for x in text.split("/"))
    except ValueError:
        raise ValueError(f"--shard {text!r}: expected I/K, e.g. 0/2") from None
    if not (k >= 1 and 0 <= i < k and k <= robots):
        raise ValueError(f"--shard {text!r}: need 0 <= I < K <= --robots ({robots})")
    return i, k


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="nao-getup sim-service", description=__doc__.split("\n")[0])
    zs.add_arguments(ap)
    ap.add_argument("--robots", type=int, default=1)
    ap.add_argument("--scenario", help="start scenario of every robot (default: front and back in turn)")
    ap.add_argument("--profile", default="none")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--mode", default="realtime", choices=("realtime", "lockstep"))
    ap.add_argument("--falls", default="none", help="none | random")
    ap.add_argument("--duration", type=float)
    ap.add_argument("--truth-detail", action="store_true", help="add the true CoM_foot to the truth (figure 6.1)")
    ap.add_argument("--lockstep-timeout", type=float, default=2.0)
    ap.add_argument("--stats", metavar="FILE", help="write the counters and latencies here at exit")
    ap.add_argument("--no-pipeline", action="store_true",
                    help="(realtime) step each frame's physics at its tick and send it after, as before: the "
                         "controller then has the frame minus the physics to answer (for comparison)")
    ap.add_argument("--shard", default="0/1", metavar="I/K",
                    help="simulate only robots I, I+K, I+2K, ... of --robots (K processes share the robots)")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s")
    try:
        if not 1 <= args.robots <= 64:
            raise ValueError(f"--robots {args.robots}: choose 1..64")
        if args.seed < 0:
            raise ValueError(f"--seed {args.seed}: a seed is a non-negative integer")
        shard = parse_shard(args.shard, args.robots)
        specs = robot_specs(args.robots, args.scenario, args.profile, args.seed, shard=shard)
        for s in specs.values():
            s.validate()
        fs = FallSchedule.parse(args.falls)
        session = zs.from_args(args)
    except (ValueError, RuntimeError) as e:
        print(f"sim-service: {e}", file=sys.stderr)
        return 2
    svc = SimulatorService(session, specs, Keys(args.prefix), args.mode, fs, args.seed, args.lockstep_timeout,
                           truth_detail=args.truth_detail, shard=shard,
                           pipeline=not args.no_pipeline and args.mode == "realtime")
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: svc.stop.set())
    try:
        stats = svc.run(args.duration)
    finally:
        session.close()
    if args.stats:
        # the raw latencies too (file only, not the queryable): the shards' figures pool exactly
        stats["latency_samples_ms"] = [round(x, 3) for r in svc.robots.values() for x in r.latencies_ms]
        with open(args.stats, "w") as f:
            json.dump(stats, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
