"""Abort: per-keyframe torso bounds, and the safe fall that follows a crossing (MISSION 3.4).

Bounds are given for the end of each keyframe and interpolated linearly from the previous
keyframe's over the keyframe's duration (during a wait they stay at the keyframe's end values).
They are set wide enough that crossing them means this attempt cannot succeed. On abort every
joint goes to 20 % stiffness and the head tilts away from the side the robot falls to (falling
forwards: head back; backwards: head forward), the robot waits, then tries again.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .joints import INDEX, N_MOTORS
from .keyframes import Bounds

HEAD_PROTECT = math.radians(25.0)


@dataclass(frozen=True)
class AbortConfig:
    stiffness: float = 0.2
    wait_s: float = 2.0
    head_stiffness: float = 0.5
    max_attempts: int = 4


def interpolate(prev: Bounds, end: Bounds, progress: float) -> Bounds:
    t = min(1.0, max(0.0, progress))

    def lerp(a, b):
        return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)

    return Bounds(lerp(prev.pitch, end.pitch), lerp(prev.roll, end.roll))


def crossing(bounds: Bounds, pitch: float, roll: float) -> str | None:
    """A reason string if the torso is outside the bounds, else None."""
    d = math.degrees
    if pitch < bounds.pitch[0]:
        return f"pitch {d(pitch):.0f} < {d(bounds.pitch[0]):.0f} deg"
    if pitch > bounds.pitch[1]:
        return f"pitch {d(pitch):.0f} > {d(bounds.pitch[1]):.0f} deg"
    if roll < bounds.roll[0]:
        return f"roll {d(roll):.0f} < {d(bounds.roll[0]):.0f} deg"
    if roll > bounds.roll[1]:
        return f"roll {d(roll):.0f} > {d(bounds.roll[1]):.0f} deg"
    return None


def safe_fall_request(measured: np.ndarray, pitch: float, cfg: AbortConfig) -> tuple[np.ndarray, np.ndarray]:
    """Angles and stiffness while falling after an abort: soft everywhere, head away from the fall."""
    angles = measured.copy()
    stiff = np.full(N_MOTORS, cfg.stiffness)
    angles[INDEX["HeadYaw"]] = 0.0
    angles[INDEX["HeadPitch"]] = -HEAD_PROTECT if pitch > 0 else HEAD_PROTECT
    stiff[INDEX["HeadYaw"]] = stiff[INDEX["HeadPitch"]] = cfg.head_stiffness
    return angles, stiff
