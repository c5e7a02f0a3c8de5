"""The pipelined simulator service (the real-time default; `--no-pipeline` turns it off) runs the same robot: frame k+1's physics is
stepped before request k is in, with the actuators' request pipeline one entry shorter, and
every frame is the one the step-by-step loop gives (here in-process, with on-time answers)."""
from __future__ import annotations

import pytest

from getup_core.messages import JointRequest
from services.bus import wire
from services.engine_setup import load_engine
from services.robot import SimRobot
from services.sim.factory import TrialSpec
from services.simulator_service import shorten_pipeline

FRAMES = 250


def _stepwise(spec):
    robot, engine = SimRobot(), load_engine()
    try:
        frame = robot.reset(spec)
        out = [frame]
        for _ in range(FRAMES):
            req, _ = engine.step(frame)
            frame = robot.step(req)  # request k acts on step k+1's queue
            out.append(frame)
        return out
    finally:
        robot.close()


def _pipelined(spec, shorten: bool = True):
    robot, engine = SimRobot(), load_engine()
    try:
        frame = robot.reset(spec)
        if shorten:
            shorten_pipeline(robot)
        pending = robot.step(JointRequest(robot.start.pose, robot.scenario.hold))  # before any answer
        out = [frame]
        for _ in range(FRAMES):
            req, _ = engine.step(frame)  # the answer to the frame just sent, in by the next tick
            frame, pending = pending, None  # the tick: send the prepared frame ...
            pending = robot.step(req)  # ... then step the one after it with the answer that was in
            out.append(frame)
        return out
    finally:
        robot.close()


@pytest.mark.parametrize("spec", [TrialSpec(scenario="back", seed=3), TrialSpec(scenario="front", seed=9082, profile="dr")],
                         ids=["none-back", "dr-front-extra-delay"])
def test_the_pipelined_robot_is_the_same_robot(spec):
    a, b = _stepwise(spec), _pipelined(spec)
    assert len(a) == len(b) == FRAMES + 1
    for k, (x, y) in enumerate(zip(a, b)):
        assert wire.encode("sensor_frame", x) == wire.encode("sensor_frame", y), f"frame {k} differs"


def test_without_the_shorter_pipeline_it_would_be_a_slower_robot():
    """The check above can fail: stepping ahead with the full pipeline delays every request a frame."""
    spec = TrialSpec(scenario="back", seed=3)
    a, b = _stepwise(spec), _pipelined(spec, shorten=False)
    assert any(wire.encode("sensor_frame", x) != wire.encode("sensor_frame", y) for x, y in zip(a, b))


def test_real_time_is_pipelined_by_default_and_lockstep_never():
    from services.simulator_service import SimulatorService

    assert SimulatorService(None, {}, mode="realtime").pipeline
    assert not SimulatorService(None, {}, mode="realtime", pipeline=False).pipeline
    assert not SimulatorService(None, {}, mode="lockstep").pipeline
    with pytest.raises(ValueError, match="real-time mode only"):
        SimulatorService(None, {}, mode="lockstep", pipeline=True)
