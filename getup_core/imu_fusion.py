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
        self.up: tuple[float, float, float] | None = None  # world up in the torso frame

    def reset(self, accel) -> None:
        ax, ay, az = (float(v) for v in accel)
        n = math.sqrt(ax * ax + ay * ay + az * az)
        self.up = (ax / n, ay / n, az / n) if n > 1e-6 else (0.0, 0.0, 1.0)

    def update(self, gyro, accel) -> tuple[float, float]:
        """One frame: rotate the up vector with the gyro, then correct it towards the accelerometer.

        Written with plain floats: it runs every 10 ms and numpy's per-call overhead dominates
        for 3-vectors.
        """
        if self.up is None:
            self.reset(accel)
        ux, uy, uz = self.up
        wx, wy, wz = (float(v) for v in gyro)
        wn = math.sqrt(wx * wx + wy * wy + wz * wz)
        angle = wn * self.dt
        if angle > 1e-12:
            # Rodrigues rotation about k = -w/|w| by angle (du/dt = -w x u for a world-fixed u).
            kx, ky, kz = -wx / wn, -wy / wn, -wz / wn
            c, s = math.cos(angle), math.sin(angle)
            dot = kx * ux + ky * uy + kz * uz
            cx, cy, cz = ky * uz - kz * uy, kz * ux - kx * uz, kx * uy - ky * ux
            ux, uy, uz = (ux * c + cx * s + kx * dot * (1 - c), uy * c + cy * s + ky * dot * (1 - c),
                          uz * c + cz * s + kz * dot * (1 - c))
        ax, ay, az = (float(v) for v in accel)
        n = math.sqrt(ax * ax + ay * ay + az * az)
        if abs(n - G) < self.accept * G:
            g = self.gain
            ux, uy, uz = ux + g * (ax / n - ux), uy + g * (ay / n - uy), uz + g * (az / n - uz)
        m = math.sqrt(ux * ux + uy * uy + uz * uz)
        ux, uy, uz = ux / m, uy / m, uz / m
        self.up = (ux, uy, uz)
        return math.atan2(-ux, uz), math.atan2(uy, math.hypot(ux, uz))
