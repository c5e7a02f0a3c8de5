"""The robot as the controller's world sees it: the `Robot` protocol and its in-process simulator.

A Robot is reset into a trial, stepped one 10 ms frame at a time with a joint request, and asked
for the ground truth of the frame it just produced. Two implementations:

- `SimRobot` (here): the PyBullet simulator in this process;
- `services.bus.proxy.BusRobot`: a robot of the simulator service, driven over Zenoh in lockstep.

Everything that runs trials (`run`, `evaluate`, `bench`, the lockstep equality test) goes through
`services.loop.trial_loop` with one of them, so the frame-by-frame loop is written once.
"""
from __future__ import annotations

from typing import Protocol

from getup_core.messages import GroundTruth, JointRequest, SensorFrame


class Robot(Protocol):
    def reset(self, spec) -> SensorFrame:
        """Start a trial (a `TrialSpec`); returns the first frame the controller sees."""

    def step(self, request: JointRequest) -> SensorFrame:
        """Execute one request for one frame; returns the next frame."""

    def truth(self) -> GroundTruth:
        """The ground truth of the last frame (never shown to the controller)."""

    def close(self) -> None: ...


class SimRobot:
    """The simulator in this process. `sim`, `start`, `condition` and `scenario` are there for
    the evaluation's bookkeeping (temperatures, true CoM_foot, renders)."""

    def __init__(self, with_com: bool = False) -> None:
        self.sim = None
        self.start = None
        self.condition = None
        self.scenario = None
        self.with_com = with_com

    def reset(self, spec) -> SensorFrame:
        from .sim import scenarios as S
        from .sim.factory import build

        self.close()
        self.sim, self.start, self.condition = build(spec)
        self.scenario = S.get(spec.scenario)
        return self.sim.step(JointRequest(self.start.pose, self.scenario.hold))

    def step(self, request: JointRequest) -> SensorFrame:
        return self.sim.step(request)

    def truth(self) -> GroundTruth:
        gt = self.sim.ground_truth(with_com=self.with_com)
        gt.frame = self.sim.frame
        return gt

    def close(self) -> None:
        if self.sim is not None:
            self.sim.close()
            self.sim = None
