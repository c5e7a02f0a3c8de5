"""`BusRobot`: a robot of the simulator service, driven over Zenoh in lockstep, behind the same
`Robot` protocol as the in-process simulator (services/robot.py), so `services.loop.trial_loop`
runs a trial against it unchanged.

reset(spec) queries `nao/<robot>/sim/reset` (the simulator rebuilds that robot and replies with
its first frame); step(request) publishes the request with the frame echo and waits for the next
sensor frame and its truth. The simulator service must run in lockstep mode with no controller
service for this robot.
"""
from __future__ import annotations

import dataclasses
import threading

from getup_core.messages import GroundTruth, JointRequest, SensorFrame

from . import wire
from .keys import Keys


class BusRobot:
    def __init__(self, session, robot: str, keys: Keys = Keys(), timeout: float = 10.0) -> None:
        self.session = session
        self.robot = robot
        self.keys = keys
        self.timeout = timeout
        self.frames: dict[int, SensorFrame] = {}
        self.truths: dict[int, GroundTruth] = {}
        self.cv = threading.Condition()
        self.frame_no = 0
        self._truth: GroundTruth | None = None
        self.pub = session.declare_publisher(keys.joint_request(robot))
        self.subs = [session.declare_subscriber(keys.sensors(robot), self._on_frame),
                     session.declare_subscriber(keys.truth(robot), self._on_truth)]

    def _on_frame(self, sample) -> None:
        f = wire.decode("sensor_frame", sample.payload.to_bytes())
        with self.cv:
            self.frames[f.frame] = f
            self.cv.notify_all()

    def _on_truth(self, sample) -> None:
        t = wire.decode("ground_truth", sample.payload.to_bytes())
        with self.cv:
            self.truths[t.frame] = t
            self.cv.notify_all()

    def _wait(self, frame: int, given: SensorFrame | None = None) -> SensorFrame:
        """The sensor frame `frame` and its truth. With `given` (the reset reply's frame) only the
        truth is awaited: the simulator republishes a waiting robot's frame, so a copy from before
        the reset can still be in flight and sit under the same frame number."""
        with self.cv:
            if not self.cv.wait_for(lambda: frame in self.truths and (given is not None or frame in self.frames),
                                    self.timeout):
                raise TimeoutError(f"robot {self.robot}: no frame {frame} from the simulator within {self.timeout:g} s")
            received = self.frames.pop(frame, None)  # with `given`, a stale copy is dropped here
            f = given if given is not None else received
            self._truth = self.truths.pop(frame)
            for k in [k for k in self.frames if k < frame]:
                del self.frames[k]
            for k in [k for k in self.truths if k < frame]:
                del self.truths[k]
        self.frame_no = frame
        return f

    def reset(self, spec) -> SensorFrame:
        d = {k: v for k, v in dataclasses.asdict(spec).items() if k in wire.SIM_SPEC_FIELDS}
        with self.cv:
            self.frames.clear()
            self.truths.clear()
        replies = list(self.session.get(self.keys.sim_reset(self.robot), payload=wire.encode("sim_cmd", {"cmd": "reset", "spec": d}),
                                        timeout=self.timeout))
        ok = [r.ok for r in replies if r.ok is not None]
        if not ok:
            err = next((r.err.payload.to_string() for r in replies if r.err is not None), "no reply")
            raise RuntimeError(f"robot {self.robot}: reset failed: {err}")
        first = wire.decode("sensor_frame", ok[0].payload.to_bytes())
        return self._wait(first.frame, given=first)

    def step(self, request: JointRequest) -> SensorFrame:
        self.pub.put(wire.encode("joint_request", JointRequest(request.angles, request.stiffness, self.frame_no)),
                     attachment=wire.attachment(self.frame_no))
        return self._wait(self.frame_no + 1)

    def truth(self) -> GroundTruth:
        return self._truth

    def close(self) -> None:
        for s in self.subs:
            s.undeclare()
        self.pub.undeclare()
