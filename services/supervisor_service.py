"""The supervisor: fall detection and the league's rules over the bus.

It reads every robot's ground truth (`nao/*/truth`: fallen, at rest, upright, disturbed), the
controller's status (`nao/*/getup/status`: getting up, which attempt, gave up) and the sensor
frames (`nao/*/sensors`: the IMU's own fall detection, reported beside the truth's for
comparison). Its decisions come from the pure referee (getup_core/rules.py, picked by
`--rules`); it publishes them as events (`nao/<robot>/supervisor/events`) and the referee state
(`referee/state`, 2 Hz and on every change). When a removal ends it asks the simulator to put the
robot back standing (`nao/<robot>/sim/cmd` stand). It watches the controllers' liveliness tokens
and reports a lost or returning controller as an event.

Times are the robot's simulated time; the simulator restarts a robot's clock when it resets it,
so the supervisor adds an offset and keeps one monotonic clock per robot.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import sys
import threading
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from getup_core import falls, judging as J, rules as R
from getup_core.messages import SupervisorEvent

from .bus import session as zs
from .bus import wire
from .bus.keys import Keys

log = logging.getLogger("nao.supervisor")
JUDGE = J.JudgeConfig()  # the supervisor sees falls, rest and stands exactly as the campaigns' judge


def _rest_detector() -> falls.RestDetector:
    return falls.RestDetector(JUDGE.rest_rate, JUDGE.rest_frames, JUDGE.rest_tilt_deg)


@dataclass
class _Robot:
    name: str
    offset: float = 0.0
    last_time: float = -1.0
    now: float = 0.0
    state: str = "starting"
    attempt: int = 0
    rest: falls.RestDetector = field(default_factory=_rest_detector)
    imu_fallen: bool = False
    truth_fallen_at: float | None = None  # the truth's last fall, until paired with the IMU's
    imu_fallen_at: float | None = None
    imu_delays: list = field(default_factory=list)
    controller_lost: int = 0
    last_frame: int = -1
    tally: R.AttemptTally = field(default_factory=R.AttemptTally)


class SupervisorService:
    def __init__(self, session, rules: R.Rules, keys: Keys = Keys(), state_hz: float = 2.0) -> None:
        self.session = session
        self.keys = keys
        self.referee = R.Referee(rules)
        self.robots: dict[str, _Robot] = {}
        self.lock = threading.Lock()
        self.drops = wire.Drops("supervisor")
        self.stop = threading.Event()
        self.state_hz = state_hz
        self.events: list[dict] = []
        self._decl = []
        self._pubs: dict[str, object] = {}
        self._changed = threading.Event()

    def start(self) -> None:
        s = self.session
        k = self.keys
        self.pub_referee = s.declare_publisher(k.referee())
        self._decl += [s.declare_subscriber(k.all_robots("truth"), self._on_truth),
                       s.declare_subscriber(k.all_robots("getup/status"), self._on_status),
                       s.declare_subscriber(k.all_robots("sensors"), self._on_sensors),
                       s.liveliness().declare_subscriber(k.all_robots("alive/controller"), self._on_alive, history=True),
                       s.declare_queryable(k.stats("supervisor"), self._on_stats)]
        self._thread = threading.Thread(target=self._publish_state_loop, daemon=True, name="referee-state")
        self._thread.start()

    def close(self) -> None:
        self.stop.set()
        self._changed.set()
        self._thread.join(timeout=2.0)
        for d in self._decl:
            try:
                d.undeclare()
            except Exception:
                pass

    def _robot(self, key: str) -> _Robot | None:
        name, _ = self.keys.split(str(key))
        if name is None:
            return None
        r = self.robots.get(name)
        if r is None:
            r = self.robots[name] = _Robot(name)
            self.referee.record(name)
        return r

    # ------------------------------------------------------------------ inputs
    def _on_status(self, sample) -> None:
        st = self.drops.decode("getup_status", sample)
        if st is None:
            return
        with self.lock:
            r = self._robot(sample.key_expr)
            if r is not None and st.state != "hold":
                r.state, r.attempt = st.state, st.attempt

    def _on_sensors(self, sample) -> None:
        frame = self.drops.decode("sensor_frame", sample)
        if frame is None:
            return
        with self.lock:
            r = self._robot(sample.key_expr)
            if r is None:
                return
            fallen = falls.tilted(frame.torso_pitch, frame.torso_roll, JUDGE.fall_tilt_deg)
            if fallen and not r.imu_fallen:
                t = frame.time + r.offset
                r.imu_fallen_at = t
                self._pair_falls(r)
                self._emit(r.name, R.Event("fall_imu", t, "the IMU fusion reads a tilt past 45 deg"))
            r.imu_fallen = fallen

    def _on_truth(self, sample) -> None:
        gt = self.drops.decode("ground_truth", sample)
        if gt is None:
            return
        with self.lock:
            r = self._robot(sample.key_expr)
            if r is None:
                return
            if gt.frame >= 0 and gt.frame <= r.last_frame and gt.time >= r.last_time - 1e-9:
                return  # a republished frame (lockstep)
            if gt.time < r.last_time - 1e-9:  # the simulator reset the robot: its clock restarted
                r.offset += r.last_time + 0.01
                r.rest.reset()
                r.state, r.attempt = "starting", 0
            r.last_time, r.last_frame = gt.time, gt.frame
            t = gt.time + r.offset
            r.now = t
            w = float(np.linalg.norm(gt.torso_angular_velocity))
            at_rest = r.rest.update(t, w, gt.torso_pitch, gt.torso_roll)
            fallen = J.fallen(gt, JUDGE)
            upright = J.upright_on_feet(gt, JUDGE)
            if not fallen:
                r.rest.reset()
            obs = R.Observation(time=t, fallen=fallen, at_rest=at_rest, upright=upright,
                                getting_up=r.state == "getting_up", attempt=r.attempt, gave_up=r.state == "help",
                                disturbed=gt.disturbed)
            for ev in self.referee.step(r.name, obs):
                if ev.kind == "fall":
                    r.truth_fallen_at = t
                    self._pair_falls(r)
                self._emit(r.name, ev)
                if ev.kind == "returned":
                    self.session.put(self.keys.sim_cmd(r.name), wire.encode("sim_cmd", {"cmd": "stand"}))

    @staticmethod
    def _pair_falls(r: _Robot, within_s: float = 2.0) -> None:
        """The IMU's fall detection minus the truth's, for falls both saw within 2 s of each other."""
        a, b = r.imu_fallen_at, r.truth_fallen_at
        if a is not None and b is not None and abs(a - b) <= within_s:
            r.imu_delays.append(a - b)
            r.imu_fallen_at = r.truth_fallen_at = None

    def _on_alive(self, sample) -> None:
        import zenoh

        with self.lock:
            r = self._robot(str(sample.key_expr))
            if r is None:
                return
            if sample.kind == zenoh.SampleKind.DELETE:
                r.controller_lost += 1
                self._emit(r.name, R.Event("controller_lost", r.now, "liveliness token gone"))
            else:
                self._emit(r.name, R.Event("controller_back", r.now, "liveliness token declared"))

    def _on_stats(self, query) -> None:
        query.reply(self.keys.stats("supervisor"), json.dumps(self.summary()).encode())

    # ------------------------------------------------------------------ outputs
    def _emit(self, robot: str, ev: R.Event) -> None:
        msg = SupervisorEvent(robot, max(0.0, ev.time), ev.kind, ev.detail, ev.penalty_s)
        self.events.append(msg.to_dict())
        if robot in self.robots:
            failed = self.referee.record(robot).failed if ev.kind == "penalty" else None
            self.robots[robot].tally.event(ev.kind, failed)
        pub = self._pubs.get(robot)
        if pub is None:
            pub = self._pubs[robot] = self.session.declare_publisher(self.keys.events(robot))
        pub.put(wire.encode("supervisor_event", msg))
        log.info("%s t=%.2f %s %s%s", robot, ev.time, ev.kind, ev.detail,
                 f" ({ev.penalty_s:g} s)" if ev.penalty_s else "")
        self._changed.set()

    def _publish_state_loop(self) -> None:
        while not self.stop.is_set():
            self._changed.wait(1.0 / self.state_hz)
            self._changed.clear()
            with self.lock:
                t = max((r.now for r in self.robots.values()), default=0.0)
                state = self.referee.state(t)
            self.pub_referee.put(wire.encode("referee_state", state))

    def summary(self) -> dict:
        with self.lock:
            robots = {}
            for name, r in sorted(self.robots.items()):
                s = self.referee.record(name).summary()
                s["imu_fall_detection_delay_s"] = [round(d, 2) for d in r.imu_delays]
                s["controller_lost"] = r.controller_lost
                s.update(r.tally.summary(open_fall=s.get("state") in ("fallen", "getting_up")))
                robots[name] = s
            return {"rules": self.referee.rules.name, "team_penalties": self.referee.team_penalties,
                    "robots": robots, "events": len(self.events), **self.drops.to_dict()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="nao-getup supervisor", description=__doc__.split("\n")[0])
    zs.add_arguments(ap)
    ap.add_argument("--rules", default="spl2024", help="spl2024 | spl2018 | spl2017")
    ap.add_argument("--summary", metavar="FILE", help="write the per-robot summary here at exit")
    ap.add_argument("--penalty-s", type=float, default=None,
                    help="shorten every removal to this many seconds (tests and short demos; not the rules)")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s")
    try:
        rules = R.get(args.rules)
        if args.penalty_s is not None:
            if not 0 < args.penalty_s <= 600:
                raise ValueError(f"--penalty-s {args.penalty_s:g}: choose (0, 600]")
            rules = dataclasses.replace(rules, penalties_s=(args.penalty_s,))
        session = zs.from_args(args)
    except (ValueError, RuntimeError) as e:
        print(f"supervisor: {e}", file=sys.stderr)
        return 2
    svc = SupervisorService(session, rules, Keys(args.prefix))
    return zs.serve(svc, session, on_exit=lambda: args.summary and Path(args.summary).write_text(json.dumps(svc.summary(), indent=1)))


if __name__ == "__main__":
    sys.exit(main())
