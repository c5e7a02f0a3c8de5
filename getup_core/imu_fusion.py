"""Torso pitch and roll from gyro and accelerometer: a complementary filter on the up vector.

A NAO's IMU board reports fused torso angles; the simulator runs this filter to produce them,
so the controller never sees ground truth. The filter keeps the world "up" direction in the
torso frame, rotates it with the gyro every frame, and pulls it towards the measured specific
force only while that is close to 1 g (not during impacts or a free fall).

Angles from the up vector u (world up in torso coordinates), chosen so that lying states are
monotonic: pitch = atan2(-u_x, u_z) in (-180, 180] (+90 deg = lying on the front, beyond 90 =
head lower than hips), roll = atan2(u_y, hypot(u_x, u_z)) in [-90, 90] (+90 = on the right side).
"""
from __future__ import annotations

import math

import numpy as np

G = 9.81


def angles_from_up(u: np.ndarray) -> tuple[float, float]:
    """(pitch, roll) [rad] from the world-up unit vector expressed in the torso frame."""
    pitch = math.atan2(-u[0], u[2])
    roll = math.atan2(u[1], math.hypot(u[0], u[2]))
    return pitch, roll


class TiltEstimator:
    """Complementary filter. `time_constant` [s] sets how fast the accelerometer corrects drift."""

    def __init__(self, dt: float = 0.01, time_constant: float = 0.4, accept: float = 0.15) -> None:
        self.dt = dt
        self.gain = dt / time_constant
        self.accept = accept  # accept the accelerometer when | |a| - g | < accept * g
        self.up: np.ndarray | None = None

    def reset(self, accel: np.ndarray) -> None:
        n = float(np.linalg.norm(accel))
        self.up = np.asarray(accel, float) / n if n > 1e-6 else np.array([0.0, 0.0, 1.0])

    def update(self, gyro: np.ndarray, accel: np.ndarray) -> tuple[float, float]:
        if self.up is None:
            self.reset(accel)
        up = self.up
        # A vector fixed in the world, seen from a frame rotating with omega: du/dt = -omega x u.
        w = np.asarray(gyro, float)
        angle = float(np.linalg.norm(w)) * self.dt
        if angle > 1e-12:
            k = -w / np.linalg.norm(w)
            up = (up * math.cos(angle) + np.cross(k, up) * math.sin(angle)
                  + k * float(np.dot(k, up)) * (1.0 - math.cos(angle)))
        n = float(np.linalg.norm(accel))
        if abs(n - G) < self.accept * G:
            up = up + self.gain * (np.asarray(accel, float) / n - up)
        up = up / np.linalg.norm(up)
        self.up = up
        return angles_from_up(up)
