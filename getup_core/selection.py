"""Choosing what to do from the robot's state (MISSION 3.8).

`classify` names the situation from one sensor frame; `choose` maps it to a motion:

| situation | test (IMU angles, measured joints, feet) | motion |
|---|---|---|
| upright | abs(pitch), abs(roll) < 20 deg, knees < 70 deg, weight on the feet | stand |
| sitting | abs(pitch), abs(roll) < 35 deg, knees > 90 deg, weight on the feet | sit_to_stand |
| split | abs(pitch) < 50, abs(roll) < 35 deg, hip yaw-pitch < -40 deg (legs spread) | split_entry (sit-up momentum), then from_split |
| side | abs(roll) > 50 deg | side_roll (mirrored when lying on the left side) |
| prone_on_arm | pitch > 45 deg and a hand under the chest (abs(y) < 7 cm in the torso frame) | lying_on_arm (mirrored for the right arm), then front_fast |
| prone_arm_stretched | pitch > 45 deg, no hand under the chest, a shoulder pitch < -30 deg (arm above the head) | arm_stretched (the thesis's ArmStretched; mirrored for the right arm), then front_fast |
| supine_arm_stretched | pitch < -45 deg and a shoulder pitch < -30 deg (arm above the head) | arm_stretched_back (mirrored for the right arm), then back |
| prone | pitch >= 0 otherwise | front_fast; front after a failed front_fast |
| supine | pitch < 0 otherwise | back (-> from_split -> stand) |

`spare_side` picks the side of a motion with `spare_when_hot` for its first run: the mirrored side
when the joint it leans on is hot and its mirror joint is not, the plain side the other way round.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .joints import INDEX, mirror_name
from .kinematics import ArmGeometry, hand_position
from .messages import SensorFrame

D = math.radians
UPRIGHT_TILT, SIT_TILT, SPLIT_PITCH, SIDE_ROLL = D(20), D(35), D(50), D(50)
FEET_LOADED_N = 15.0
HAND_UNDER_CHEST_Y = 0.07
ARM_STRETCHED_SHOULDER_DEG = -30.0  # a shoulder pitch below this: the arm is above the head
HOT_C = 70.0  # the NAO firmware lowers a joint's stiffness limit from this reported temperature
HOT_MARGIN_K = 5.0  # and the spared joint must be this much hotter than its mirror joint


@dataclass(frozen=True)
class Choice:
    situation: str
    motion: str
    mirrored: bool = False


def feet_load(frame: SensorFrame) -> float:
    return float(np.sum(frame.fsr_left) + np.sum(frame.fsr_right))


def knees(frame: SensorFrame) -> float:
    return 0.5 * float(frame.q[INDEX["LKneePitch"]] + frame.q[INDEX["RKneePitch"]])


def is_sitting(frame: SensorFrame) -> bool:
    return (abs(frame.torso_pitch) < SIT_TILT and abs(frame.torso_roll) < SIT_TILT
            and knees(frame) > D(90) and feet_load(frame) > FEET_LOADED_N)


def is_upright(frame: SensorFrame) -> bool:
    return (abs(frame.torso_pitch) < UPRIGHT_TILT and abs(frame.torso_roll) < UPRIGHT_TILT
            and knees(frame) < D(70) and feet_load(frame) > FEET_LOADED_N)


def classify(frame: SensorFrame, geometry: ArmGeometry = ArmGeometry()) -> tuple[str, bool]:
    """(situation, mirrored): mirrored means the right-side variant of a one-sided situation."""
    p, r, q = frame.torso_pitch, frame.torso_roll, frame.q
    if is_upright(frame):
        return "upright", False
    if is_sitting(frame):
        return "sitting", False
    if abs(p) < SPLIT_PITCH and abs(r) < SIT_TILT and q[INDEX["LHipYawPitch"]] < D(-40):
        return "split", False
    if abs(r) > SIDE_ROLL:
        return "side", r < 0
    if p > D(45):
        for side in ("left", "right"):
            hand = hand_position(q, side, geometry)
            if abs(hand[1]) < HAND_UNDER_CHEST_Y and hand[0] > 0.0:
                return "prone_on_arm", side == "right"
        for side, name in (("left", "LShoulderPitch"), ("right", "RShoulderPitch")):
            if q[INDEX[name]] < D(ARM_STRETCHED_SHOULDER_DEG):
                return "prone_arm_stretched", side == "right"
    if p < D(-45):
        for side, name in (("left", "LShoulderPitch"), ("right", "RShoulderPitch")):
            if q[INDEX[name]] < D(ARM_STRETCHED_SHOULDER_DEG):
                return "supine_arm_stretched", side == "right"
    return ("prone", False) if p >= 0 else ("supine", False)


MOTION_FOR = {"upright": "stand", "sitting": "sit_to_stand", "split": "split_entry", "side": "side_roll",
              "prone_on_arm": "lying_on_arm", "prone_arm_stretched": "arm_stretched",
              "supine_arm_stretched": "arm_stretched_back",
              "prone": "front_fast", "supine": "back"}


def choose(frame: SensorFrame, attempt: int, failed: list[str], available: set[str],
           geometry: ArmGeometry = ArmGeometry()) -> Choice:
    """The motion for this frame. `failed`: motions aborted in earlier attempts (newest last)."""
    situation, mirrored = classify(frame, geometry)
    motion = MOTION_FOR[situation]
    if motion == "front_fast" and failed and failed[-1] == "front_fast" and "front" in available:
        motion = "front"
    if motion not in available:  # a missing special motion falls back to the plain get-up
        motion = "front_fast" if frame.torso_pitch >= 0 else "back"
        mirrored = False
    return Choice(situation, motion, mirrored)


def spare_side(frame: SensorFrame, joint: str | None) -> bool | None:
    """Whether a motion that leans on `joint` (a left or right joint) should run mirrored: True
    when `joint` reports a temperature where the firmware derates it and is clearly hotter than
    its mirror joint, False when the mirror joint is the hot one, None (no preference) otherwise.
    Why: a derated knee that stalls pulling its leg into the split stalls the same way on every
    attempt (docs/methods.md, "The back's mirrored retry")."""
    if joint is None:
        return None
    t = float(frame.temperature[INDEX[joint]])
    t_other = float(frame.temperature[INDEX[mirror_name(joint)]])
    if t > HOT_C and t > t_other + HOT_MARGIN_K:
        return True
    if t_other > HOT_C and t_other > t + HOT_MARGIN_K:
        return False
    return None
