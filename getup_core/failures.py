"""Why an attempt failed: the thesis's failure modes (MISSION 1 and 4), one rule each.

`classify(records, outcome)` names the mode of one failed attempt from its frames: the ground
truth of the torso (pitch, roll, height, what touches the ground), the measured joint angles and
the requests the controller sent (the lag of a joint is the request from LAG_FRAMES frames
earlier minus the measured angle, as the thesis measures it), and which motion and keyframe ran.
It never reads how the simulated robot was made (its wear or faults): a rule must see the mode
in what a real robot and a camera would show.

The rules, tried in this order (the first that holds names the attempt):

| class | rule |
|---|---|
| residual_momentum | the attempt reached the stand and fell within the watch after it |
| side_not_resolved | the attempt ended with the robot on its side (ground-truth roll beyond 50 deg) |
| stuck_joint | a leg joint (not HipYawPitch: that is hip_lag) did not move (< 2 deg) over 0.3 s while its request moved over 15 deg and left it more than 15 deg behind, at stiffness >= 0.5 |
| arm_caught | Back: a shoulder pitch more than 40 deg from its request for 0.2 s before the sit-up (the thesis: the outstretched arm caught at the torso) |
| tipped_back | the torso rose (20 deg or more above its lowest pitch) and the attempt ended with it behind, below -35 deg pitch: it tipped back out of the squat, or did not tip forward out of the sit-up (soft or hot knees, backward momentum) |
| arm_not_forward | FrontFast/Front: a shoulder pitch more than 30 deg from its request for 0.1 s while the arms push at full stiffness (ArmPushing; the arm not forward, folded), in an attempt that did not end tipped back (a robot that rose, squatted and fell back did push itself up: what a camera sees is the tip-back) |
| hip_lag | the attempt ended forwards (torso above 45 deg pitch) while HipYawPitch lagged 10 deg or more, or a hip pitch 20 deg or more (the leg joints do not follow under the body's weight) |
| not_risen | FrontFast/Front: the push onto the legs (PushingWithArmsFromGround) began with the torso pitched more than 70 deg, and the attempt ended forwards (above 45 deg): the motion went on before the body had risen and its weight was back over the legs (the thesis 5.4: without FrontFast's wait at 70 deg the NAOs went on at 100-130 deg) |
| other | none of the above (e.g. a front get-up that rose in time and still did not get onto its legs, without a lagging hip) |
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .compensation import DELAY_FRAMES
from .joints import INDEX, MOTORS, N_MOTORS
from .judging import in_attempt
from .messages import GroundTruth, JointRequest, SensorFrame, Status

CLASSES = ("residual_momentum", "side_not_resolved", "stuck_joint", "arm_caught", "tipped_back",
           "arm_not_forward", "hip_lag", "not_risen", "other")
LAG_FRAMES = DELAY_FRAMES  # the lag as compensation.py measures it
D = math.radians
SIDE_ROLL = D(50)
STUCK_WINDOW = 30  # frames
STUCK_MOVED, STUCK_REQUEST, STUCK_BEHIND = D(2.0), D(15.0), D(15.0)
ARM_CAUGHT_ERROR, ARM_CAUGHT_FRAMES = D(40.0), 20
ARM_FORWARD_ERROR, ARM_FORWARD_FRAMES = D(30.0), 10
BACKWARD_PITCH, ROSE = D(-35.0), D(20.0)
FORWARD_PITCH = D(45.0)
RISEN_PITCH = D(70.0)  # FrontFast's wait after its arm push (MISSION 3.2, the thesis 5.4)
PUSH_KEYFRAME = "PushingWithArmsFromGround"
HYP_LAG, HIP_PITCH_LAG = D(10.0), D(20.0)
_SHOULDERS = (INDEX["LShoulderPitch"], INDEX["RShoulderPitch"])
_HYP = INDEX["LHipYawPitch"]
_HIP_PITCHES = (INDEX["LHipPitch"], INDEX["RHipPitch"])
_FRONT_MOTIONS = ("front_fast", "front")
# The stuck joint is the thesis's stuck or weak leg joint under the body (its weak hip pitch). An
# arm that does not follow is held by the body, not stuck: the arm the robot lies on while the
# front get-ups bring the arms forward, the hand pressed on the ground while Back's arms push, the
# arm trapped under the trunk after a fall back. Those attempts stand or fail for another reason,
# and the arm's own thesis modes (arm_caught, arm_not_forward) have their rules.
_STUCK_CANDIDATES = tuple(i for i in range(N_MOTORS) if i != _HYP and MOTORS[i][1:] in
                          ("HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"))


@dataclass(frozen=True)
class Record:
    """One frame of an attempt, as the classifier needs it."""

    pitch: float  # ground-truth torso pitch [rad]
    roll: float
    height: float  # ground-truth torso height [m]
    contacts: frozenset  # robot links touching the ground
    q: np.ndarray  # measured joint angles [rad]
    request: np.ndarray  # the controller's request this frame [rad]
    stiffness: np.ndarray  # the requested stiffness this frame
    motion: str | None
    keyframe: str | None

    @classmethod
    def of(cls, truth: GroundTruth, frame: SensorFrame, request: JointRequest, status: Status) -> "Record":
        """The record of one frame of the trial loop (the frame the robot returned for `request`)."""
        return cls(truth.torso_pitch, truth.torso_roll, float(truth.torso_position[2]), frozenset(truth.contact_links),
                   frame.q, request.angles, request.stiffness, status.motion, status.keyframe_name)


class AttemptFrames:
    """A trial's frames, kept so that every failed attempt is named from its own frames.

    Feed `add` once per frame with the judge; `name(outcomes)` then gives each failed attempt of
    the judge's `outcomes()` its `failure_class`. Campaigns and back-to-back play name failures
    the same way through it."""

    def __init__(self) -> None:
        self.records: list[Record] = []
        self.times: list[float] = []

    def add(self, truth: GroundTruth, frame: SensorFrame, request: JointRequest, status: Status) -> None:
        self.records.append(Record.of(truth, frame, request, status))
        self.times.append(truth.time)

    def window(self, attempt: dict) -> list[Record]:
        """The frames of one attempt (judging.in_attempt)."""
        return [r for r, t in zip(self.records, self.times) if in_attempt(t, attempt)]

    def name(self, outcomes: list[dict]) -> list[dict]:
        """Sets `failure_class` on every attempt that did not stand; returns `outcomes`."""
        for a in outcomes:
            if a["outcome"] != "stood":
                a["failure_class"] = classify(self.window(a), a["outcome"])
        return outcomes


def lags(records: list[Record]) -> np.ndarray:
    """Per frame and joint: the request LAG_FRAMES frames earlier minus the measured angle (0 before)."""
    q = np.array([r.q for r in records])
    req = np.array([r.request for r in records])
    out = np.zeros_like(q)
    if len(records) > LAG_FRAMES:
        out[LAG_FRAMES:] = req[:-LAG_FRAMES] - q[LAG_FRAMES:]
    return out


def _stuck(records: list[Record]) -> bool:
    """The table's stuck_joint rule, over windows of STUCK_WINDOW frames every 5 frames."""
    if len(records) <= STUCK_WINDOW:
        return False
    q = np.array([r.q for r in records])[:, _STUCK_CANDIDATES]
    req = np.array([r.request for r in records])[:, _STUCK_CANDIDATES]
    stiff = np.array([r.stiffness for r in records])[:, _STUCK_CANDIDATES]
    for k in range(0, len(records) - STUCK_WINDOW, 5):
        sl = slice(k, k + STUCK_WINDOW)
        moved = np.ptp(q[sl], axis=0)
        asked = np.ptp(req[sl], axis=0)
        behind = np.abs(req[k + STUCK_WINDOW - 1] - q[k + STUCK_WINDOW - 1])
        hit = (asked > STUCK_REQUEST) & (moved < STUCK_MOVED) & (behind > STUCK_BEHIND) & (stiff[sl].min(axis=0) >= 0.5)
        if np.any(hit):
            return True
    return False


def _motion_is(r: Record, *names: str) -> bool:
    return r.motion is not None and r.motion.split(" ")[0] in names


def _arm_error(records: list[Record], lag: np.ndarray, select, limit: float, frames: int) -> bool:
    """A shoulder pitch more than `limit` from its request for `frames` frames in a row where `select`."""
    run = 0
    for k, r in enumerate(records):
        bad = k >= LAG_FRAMES and select(r) and np.max(np.abs(lag[k, list(_SHOULDERS)])) > limit
        run = run + 1 if bad else 0
        if run >= frames:
            return True
    return False


def _backward(records: list[Record]) -> bool:
    """The torso rose and the attempt ended with it behind (see the table)."""
    pitches = [r.pitch for r in records]
    return pitches[-1] < BACKWARD_PITCH and max(pitches) - min(pitches) >= ROSE


def _not_risen(records: list[Record]) -> bool:
    """The push onto the legs began before the torso had risen to RISEN_PITCH (see the table)."""
    start = next((r for r in records if (r.keyframe or "").startswith(PUSH_KEYFRAME)), None)
    return start is not None and start.pitch > RISEN_PITCH and records[-1].pitch > FORWARD_PITCH


def classify(records: list[Record], outcome: str) -> str:
    """The failure class of one failed attempt (`outcome` is the judge's: not `stood`)."""
    if outcome == "fell_after_standing":
        return "residual_momentum"
    if not records:
        return "other"
    last = records[-1]
    if abs(last.roll) > SIDE_ROLL:
        return "side_not_resolved"
    if _stuck(records):
        return "stuck_joint"
    lag = lags(records)
    if _arm_error(records, lag, lambda r: _motion_is(r, "back", "arm_stretched_back")
                  and not (r.keyframe or "").startswith(("BackSitUp", "Splitt")), ARM_CAUGHT_ERROR, ARM_CAUGHT_FRAMES):
        return "arm_caught"
    if _backward(records):
        return "tipped_back"
    if _arm_error(records, lag, lambda r: _motion_is(r, *_FRONT_MOTIONS) and (r.keyframe or "").startswith("ArmPushing")
                  and np.min(r.stiffness[list(_SHOULDERS)]) >= 0.99, ARM_FORWARD_ERROR, ARM_FORWARD_FRAMES):
        return "arm_not_forward"
    if last.pitch > FORWARD_PITCH and (np.max(np.abs(lag[:, _HYP])) >= HYP_LAG
                                       or np.max(np.abs(lag[:, list(_HIP_PITCHES)])) >= HIP_PITCH_LAG):
        return "hip_lag"
    if _not_risen(records):
        return "not_risen"
    return "other"
