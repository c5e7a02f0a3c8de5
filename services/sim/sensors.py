"""What the NAO measures: joint encoders, IMU (with the board's tilt fusion), FSRs, currents.

Noise and bias magnitudes (seeded per trial):
- joint angle: the magnetic encoder's resolution, 12 bit (0.088 deg), as noise sigma 0.1 deg;
- gyro: bias +-0.5 deg/s per axis, noise sigma 0.3 deg/s;
- accelerometer: noise sigma 0.05 m/s^2, range +-2 g (clipped, as the real sensor saturates);
- FSR: range 0..25 N (figures, NAO datasheet), noise sigma 0.1 N;
- torque (from the motor current): noise sigma 2 % of the joint's effort;
- temperature: reported in whole degrees, like the NAO.
The torso angles in the frame come from getup_core.imu_fusion, as the NAO's IMU board computes
them, never from the simulator's ground truth.
"""
from __future__ import annotations

import numpy as np

from getup_core.imu_fusion import TiltEstimator
from getup_core.joints import N_MOTORS

ANGLE_NOISE = np.radians(0.1)
GYRO_BIAS = np.radians(0.5)
GYRO_NOISE = np.radians(0.3)
ACCEL_NOISE = 0.05
ACCEL_RANGE = 2 * 9.81
FSR_RANGE = 25.0
FSR_NOISE = 0.1
TORQUE_NOISE_FRACTION = 0.02


class SensorModel:
    def __init__(self, rng: np.random.Generator, effort: np.ndarray, offset: np.ndarray,
                 defect: np.ndarray, noise: bool = True) -> None:
        self.rng = rng
        self.noise = noise
        self.effort = effort
        self.offset = offset
        self.defect = defect
        self._any_defect = bool(np.any(defect))
        self._torque_sigma = TORQUE_NOISE_FRACTION * np.asarray(effort, float)
        self.frozen: np.ndarray | None = None
        self.gyro_bias = tuple(float(b) for b in (rng.uniform(-GYRO_BIAS, GYRO_BIAS, 3) if noise else np.zeros(3)))
        self.fusion = TiltEstimator()
        self.begin_frame()

    NOISE_DRAWS = 2 * N_MOTORS + 3 + 3 + 4 + 4  # one batch of normals per frame, in this order

    def begin_frame(self) -> None:
        """Draw this frame's noise in one call (fixed order, so a seed gives the same frame)."""
        self._z = self.rng.standard_normal(self.NOISE_DRAWS) if self.noise else np.zeros(self.NOISE_DRAWS)
        self._zl = self._z.tolist()  # the same draws as floats, for the 3- and 4-vectors
        self._k = 0

    def _n(self, sigma: float | np.ndarray, size: int) -> np.ndarray:
        z = self._z[self._k:self._k + size]
        self._k += size
        return z * sigma

    def joint_angles(self, q_true: np.ndarray) -> np.ndarray:
        q = q_true - self.offset + self._n(ANGLE_NOISE, N_MOTORS)
        if self._any_defect:
            if self.frozen is None:
                self.frozen = q.copy()
            q = np.where(self.defect, self.frozen, q)
        return q

    def torque(self, applied: np.ndarray) -> np.ndarray:
        return applied + self._n(self._torque_sigma, N_MOTORS)

    def imu(self, omega_torso, specific_force) -> tuple[np.ndarray, np.ndarray, float, float]:
        """Gyro and accelerometer readings (3-vectors in the torso frame) and the fused tilt.

        Plain floats: numpy's per-call overhead dominates for 3-vectors, and this runs every frame.
        """
        z, k = self._zl, self._k
        self._k = k + 6
        b = self.gyro_bias
        gyro = (omega_torso[0] + b[0] + z[k] * GYRO_NOISE, omega_torso[1] + b[1] + z[k + 1] * GYRO_NOISE,
                omega_torso[2] + b[2] + z[k + 2] * GYRO_NOISE)
        accel = tuple(min(ACCEL_RANGE, max(-ACCEL_RANGE, specific_force[i] + z[k + 3 + i] * ACCEL_NOISE))
                      for i in range(3))
        pitch, roll = self.fusion.update(gyro, accel)
        return np.array(gyro), np.array(accel), pitch, roll

    def reset_fusion(self, specific_force: np.ndarray) -> None:
        self.fusion.reset(specific_force)

    def fsr(self, left, right) -> tuple[np.ndarray, np.ndarray]:
        """Both feet's FSR readings (FL, FR, RL, RR each) from the true forces: noise, then the
        sensor range. Plain floats for the 8 values (this runs every frame)."""
        z, k = self._zl, self._k
        self._k = k + 8
        f = left + right
        v = [min(FSR_RANGE, max(0.0, f[i] + z[k + i] * FSR_NOISE)) for i in range(8)]
        return np.array(v[:4]), np.array(v[4:])


def fsr_box(fsr_xy: np.ndarray) -> tuple[float, float, float, float]:
    """(front x, rear x, left y, right y) of the FSR rectangle from the 4x2 positions FL, FR, RL, RR."""
    return (float(fsr_xy[0, 0]), float(fsr_xy[2, 0]), 0.5 * float(fsr_xy[0, 1] + fsr_xy[2, 1]),
            0.5 * float(fsr_xy[1, 1] + fsr_xy[3, 1]))


def fsr_split(points: list[tuple[tuple[float, float], float]], box: tuple[float, float, float, float]
              ) -> tuple[float, float, float, float]:
    """Distribute contact normal forces (point (x, y) in the foot frame, force) onto the 4 FSRs
    FL, FR, RL, RR of the rectangle `box` (from `fsr_box`). Bilinear weights over the rectangle,
    the point clamped into it: a force at a corner loads that sensor only.
    """
    if not points:
        return (0.0, 0.0, 0.0, 0.0)
    x_front, x_rear, y_left, y_right = box
    fl = fr = rl = rr = 0.0
    for p, f in points:
        a = min(1.0, max(0.0, (p[0] - x_rear) / (x_front - x_rear)))  # 1 = front
        b = min(1.0, max(0.0, (p[1] - y_right) / (y_left - y_right)))  # 1 = left
        fl += f * a * b
        fr += f * a * (1 - b)
        rl += f * (1 - a) * b
        rr += f * (1 - a) * (1 - b)
    return (fl, fr, rl, rr)
