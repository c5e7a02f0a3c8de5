"""Fall and rest detection, written once for everyone who needs it.

The engine reads it from the IMU (fused torso angles and the gyro) to know when a fall is over
and the get-up may begin; the judge and the supervisor read it from the simulator's ground
truth to decide, for the league's rules, when a robot has fallen, when it lies at rest (the
clock for "start getting up within 5 s" begins there) and when it stands. The supervisor also
runs the IMU version beside the truth, to show how far a robot's own fall detection is off.
Pure: numbers in, booleans out.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

FEET = frozenset({"l_ankle", "r_ankle"})
FALL_TILT_DEG = 45.0  # a standing robot tilted past this has fallen (engine and judge alike)


def tilt(pitch: float, roll: float) -> float:
    """The larger of |pitch| and |roll| [rad]."""
    return max(abs(pitch), abs(roll))


def tilted(pitch: float, roll: float, limit_deg: float = FALL_TILT_DEG) -> bool:
    return tilt(pitch, roll) > math.radians(limit_deg)


def upright_on_feet(height: float, pitch: float, roll: float, contacts, min_height: float = 0.28,
                    max_tilt_deg: float = 15.0) -> bool:
    """Standing, from ground truth: torso high enough, nearly vertical, nothing but the feet down."""
    lim = math.radians(max_tilt_deg)
    return bool(height >= min_height and abs(pitch) <= lim and abs(roll) <= lim
                and bool(contacts) and set(contacts) <= FEET)


def fallen(pitch: float, roll: float, contacts, limit_deg: float = FALL_TILT_DEG) -> bool:
    """A robot that was standing has fallen: tilted past the limit, or touching with more than its feet."""
    return bool(tilted(pitch, roll, limit_deg) or not set(contacts) <= FEET)


@dataclass
class RestDetector:
    """A fallen robot is at rest once its torso rate stays below `rate` [rad/s] for `frames`
    consecutive frames (and, if `min_tilt_deg` is set, it lies tilted past that), not before
    `after_s` of its time. `update` returns whether it is at rest now; `since` is the time of the
    first frame of the quiet run that made it so."""

    rate: float
    frames: int
    min_tilt_deg: float | None = None
    after_s: float = 0.0
    run: int = 0
    since: float | None = None

    def update(self, time: float, rate: float, pitch: float = 0.0, roll: float = 0.0, frame_s: float = 0.01) -> bool:
        if time < self.after_s:
            self.run = 0
            return False
        quiet = rate < self.rate and (self.min_tilt_deg is None or tilted(pitch, roll, self.min_tilt_deg))
        self.run = self.run + 1 if quiet else 0
        if self.run >= self.frames:
            if self.since is None:
                self.since = time - (self.frames - 1) * frame_s
            return True
        return False

    def reset(self) -> None:
        self.run = 0
        self.since = None
