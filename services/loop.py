"""The one trial loop: controller and robot in lockstep, frame by frame, until someone is done.

    frame = robot.reset(spec)
    repeat: request, status = controller(frame); frame = robot.step(request)
            observe(k, frame, request, status, robot.truth()) -> True stops   (truth only when observed)

The robot may be the simulator in this process or one over the bus (services/robot.py); the
controller is any callable from a frame to (JointRequest, Status), normally `GetUpEngine.step`.
Observers judge, trace and count; they never change what the robot or the controller does.
"""
from __future__ import annotations

from typing import Callable

from getup_core.messages import GroundTruth, JointRequest, SensorFrame, Status

Observer = Callable[[int, SensorFrame, JointRequest, Status, GroundTruth], bool]


def trial_loop(robot, spec, controller: Callable[[SensorFrame], tuple[JointRequest, Status]],
               max_frames: int, observe: Observer | None = None) -> int:
    """Run up to max_frames frames; returns how many ran."""
    frame = robot.reset(spec)
    k = 0
    while k < max_frames:
        req, status = controller(frame)
        frame = robot.step(req)
        k += 1
        if observe is not None and observe(k - 1, frame, req, status, robot.truth()):
            break
    return k
