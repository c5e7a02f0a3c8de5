"""Forward kinematics the core needs: where the hands are relative to the torso.

Used to tell "lying on an arm" (the wrist under the chest) from lying prone with the arms at the
side. Lengths are the NAO V5's (Aldebaran 'H25 - Links', also in urdf/nao_v5_figures.yaml);
`ArmGeometry.from_figures` builds them from the figures instead, and a test checks both agree.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .joints import INDEX


@dataclass(frozen=True)
class ArmGeometry:
    shoulder_y: float = 0.098
    shoulder_z: float = 0.100
    upper_arm: float = 0.105
    elbow_y: float = 0.015
    lower_arm: float = 0.05595
    hand_x: float = 0.05775

    @classmethod
    def from_figures(cls, figures: dict) -> "ArmGeometry":
        k = figures["kinematic_lengths"]
        return cls(k["ShoulderOffsetY"], k["ShoulderOffsetZ"], k["UpperArmLength"], k["ElbowOffsetY"],
                   k["LowerArmLength"], k["HandOffsetX"])


def _rot(axis: str, a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def hand_position(q: np.ndarray, side: str, g: ArmGeometry = ArmGeometry()) -> np.ndarray:
    """Hand (wrist + HandOffsetX) position in the torso frame [m], from measured angles."""
    s = 1.0 if side == "left" else -1.0
    p = "L" if side == "left" else "R"
    R = _rot("y", q[INDEX[p + "ShoulderPitch"]]) @ _rot("z", q[INDEX[p + "ShoulderRoll"]])
    pos = np.array([0.0, s * g.shoulder_y, g.shoulder_z]) + R @ np.array([g.upper_arm, s * g.elbow_y, 0.0])
    R = R @ _rot("x", q[INDEX[p + "ElbowYaw"]]) @ _rot("z", q[INDEX[p + "ElbowRoll"]])
    return pos + R @ np.array([g.lower_arm + g.hand_x, 0.0, 0.0])
