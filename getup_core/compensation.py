"""Joint compensation (MISSION 3.7): a lagging joint's error moved into other joints' targets.

Each keyframe may list entries {joint, min, max, targets: {other joint: factor}, predict}. Every
frame, the lag of `joint` is the request from `delay` frames earlier (default 3: the 30-40 ms a
command takes to show in the measurement) minus the measured angle. Its size is ramped between
the thresholds and capped (B-Human 2019's rule):

    c = max * clamp((lag - min) / (max - min), 0, 1)      [deg]

so nothing happens below `min` (no jitter around a worn, non-linear joint), and never more than
`max` (no strange poses). The range is signed: min and max share a sign (min may be 0), and an
entry acts only on lags of that sign, so a joint's two directions can be compensated differently
(a HipYawPitch left too open, lag > 0, is the thesis's case). factor * c is added to the keyframe *targets* of the other joints (not
to one frame's request), so the interpolation carries the correction to the keyframe's end. With
`predict`, the lag is also extrapolated three frames from its change, and the one nearer to zero
is used: a joint that has started to catch up gets less help (B-Human 2019).

Main use: HipYawPitch lag into the hip pitches (HipYawPitch rotates about an axis with a pitch
component, so a HipYawPitch left too open leaves the legs pitched too little).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from .joints import INDEX, MIRROR_SIGN, N_MOTORS, mirror_motor

DELAY_FRAMES = 3


@dataclass(frozen=True)
class Entry:
    joint: str
    min_deg: float
    max_deg: float
    targets: tuple[tuple[str, float], ...]
    predict: bool = False

    def correction(self, lag_deg: float) -> float:
        """The capped, ramped correction [deg] for a lag [deg]."""
        ramp = (lag_deg - self.min_deg) / (self.max_deg - self.min_deg)
        return self.max_deg * min(max(ramp, 0.0), 1.0)

    def mirrored(self) -> "Entry":
        s = MIRROR_SIGN[self.joint]  # the lag flips with the joint's sign (and the range with it); each
        # target's factor follows the target's sign and the range's
        return Entry(mirror_motor(self.joint), s * self.min_deg, s * self.max_deg,
                     tuple((mirror_motor(t), f * s * MIRROR_SIGN[t]) for t, f in self.targets), self.predict)


def lag(history: deque, q: np.ndarray, joint: str, delay: int = DELAY_FRAMES) -> float | None:
    """Request from `delay` frames earlier minus the measured angle [deg], or None (too little history).

    history[-1] is the request answered by the frame just measured; history[-delay] is `delay`
    requests back."""
    if len(history) < delay:
        return None
    i = INDEX[joint]
    return math.degrees(history[-delay][i] - q[i])


class Compensator:
    """Turns a keyframe's entries into target offsets [rad] (MOTORS order), frame by frame."""

    def __init__(self, delay: int = DELAY_FRAMES) -> None:
        self.delay = delay
        self.last_lag: dict[int, float] = {}
        self._entries: tuple[Entry, ...] | None = None

    def step(self, entries: tuple[Entry, ...], history: deque, q: np.ndarray) -> np.ndarray:
        """This frame's target offsets [rad] for a keyframe's entries (a new keyframe: fresh memory)."""
        if entries is not self._entries:
            self.last_lag.clear()
            self._entries = entries
        off = np.zeros(N_MOTORS)
        for k, e in enumerate(entries):
            g = lag(history, q, e.joint, self.delay)
            if g is None:
                continue
            used = g
            if e.predict and k in self.last_lag:
                pred = g + 3.0 * (g - self.last_lag[k])
                if abs(pred) < abs(g):  # catching up: the prediction is nearer to zero
                    used = 0.0 if pred * g < 0 else pred
            self.last_lag[k] = g
            c = math.radians(e.correction(used))
            for t, f in e.targets:
                off[INDEX[t]] += f * c
        return off


__all__ = ["Entry", "Compensator", "lag", "DELAY_FRAMES"]
