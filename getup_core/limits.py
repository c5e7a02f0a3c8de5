"""Joint limits: no request ever leaves them.

The core does not read files: the shell builds `JointLimits` from the robot figures and hands
it to the controller (`JointLimits.from_figures(figures_dict)`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .joints import MOTORS


@dataclass(frozen=True)
class JointLimits:
    lower: np.ndarray  # [rad], MOTORS order
    upper: np.ndarray

    @classmethod
    def from_figures(cls, figures: dict) -> "JointLimits":
        joints = figures["joints"]
        lo = np.array([float(joints[n]["lower"]) for n in MOTORS])
        hi = np.array([float(joints[n]["upper"]) for n in MOTORS])
        return cls(lo, hi)

    def clip(self, angles: np.ndarray) -> np.ndarray:
        return np.minimum(np.maximum(angles, self.lower), self.upper)

    def violations(self, angles: np.ndarray, tol: float = 1e-9) -> int:
        """How many angles lie outside the limits (0 for every request the core sends)."""
        return int(np.count_nonzero((angles < self.lower - tol) | (angles > self.upper + tol)))

    def contains(self, index: int, angle: float, tol: float = 1e-9) -> bool:
        return self.lower[index] - tol <= angle <= self.upper[index] + tol
