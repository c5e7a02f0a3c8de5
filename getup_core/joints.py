"""Joint names and order: the wire protocol between simulator (or robot) and controller.

The NAO V5 has 26 named joints but 25 motors: LHipYawPitch and RHipYawPitch are one motor.
Every vector in a sensor frame or a joint request is in MOTORS order (25 entries). The
physical RHipYawPitch angle equals LHipYawPitch; use `angle_of(...)` to read any of the 26.
"""
from __future__ import annotations

import numpy as np

JOINTS: tuple[str, ...] = (
    "HeadYaw", "HeadPitch",
    "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw", "LHand",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "RHand",
    "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
    "RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
)
MOTORS: tuple[str, ...] = tuple(j for j in JOINTS if j != "RHipYawPitch")
N_MOTORS = len(MOTORS)
INDEX: dict[str, int] = {name: i for i, name in enumerate(MOTORS)}
INDEX["RHipYawPitch"] = INDEX["LHipYawPitch"]  # same motor

LIMBS: dict[str, tuple[str, ...]] = {
    "head": ("HeadYaw", "HeadPitch"),
    "left_arm": ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw", "LHand"),
    "right_arm": ("RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "RHand"),
    "left_leg": ("LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"),
    "right_leg": ("RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"),
}
ARMS = LIMBS["left_arm"] + LIMBS["right_arm"]
LEGS = LIMBS["left_leg"] + LIMBS["right_leg"]


def mirror_name(name: str) -> str:
    """Left <-> right joint name ('LHipRoll' -> 'RHipRoll'); head joints map to themselves."""
    if name.startswith("L"):
        return "R" + name[1:]
    if name.startswith("R"):
        return "L" + name[1:]
    return name


def mirror_motor(name: str) -> str:
    """mirror_name for motors: the shared HipYawPitch motor keeps its left name."""
    m = mirror_name(name)
    return "LHipYawPitch" if m == "RHipYawPitch" else m


# Joints whose angle changes sign when a motion is mirrored left/right (rotation about x or z).
MIRROR_SIGN: dict[str, float] = {
    name: (-1.0 if any(name.endswith(s) for s in ("Roll", "Yaw")) and name != "HeadPitch" else 1.0)
    for name in JOINTS
}
MIRROR_SIGN["LHipYawPitch"] = MIRROR_SIGN["RHipYawPitch"] = 1.0  # the shared motor does not flip


def mirror_vector(v: np.ndarray) -> np.ndarray:
    """Mirror a MOTORS-ordered vector left/right."""
    out = np.empty_like(v)
    for i, name in enumerate(MOTORS):
        out[INDEX[mirror_motor(name)]] = v[i] * MIRROR_SIGN[name]
    return out
