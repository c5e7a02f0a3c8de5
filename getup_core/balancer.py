"""The balancer: a PID on CoM_foot (the centre of mass in the foot plane), per axis (MISSION 3.6).

Per keyframe, a `Balance` holds the CoM_foot setpoint at the keyframe's end (the current setpoint
is interpolated from the previous keyframe's), per axis the p and d gains with their boost, and
the joints the output is added to, each with a factor. Per frame and axis, with the error
e = measured - setpoint [mm] and de its change since the last frame minus the setpoint's change:

    G = min((|e| / |phi|)^theta, psi)       phi, theta, psi for e > 0 and for e < 0 separately
    kp = p + min(G, p_boost_max)            kd = d + min(G, d_boost_max)
    I += e                                  (I gain fixed at I_GAIN: a high one made robots sway)
    u = (kp * e + I_GAIN * I + kd * de / dt) * dt        [deg]
    out += clip(SMOOTHING * (u - out), -RATE, +RATE)      (the rate limit)

and every listed joint gets factor * out added to its request. The sign is B-Human's (e is
measured minus setpoint; the thesis writes C = setpoint - measured, which flips the factors):
a CoM ahead of its setpoint (e > 0) with factor +1 on AnklePitch tips the shins back.

A keyframe without a balance block leaves the balancer inactive; after more than RESET_S of
inactivity its state (I, the last CoM, the output) is reset, so a new balanced phase starts clean.
Pure: numbers in, numbers out. The engine computes CoM_foot (kinematics.py) and adds the offsets.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .joints import INDEX, MIRROR_SIGN, N_MOTORS, mirror_motor

I_GAIN = 0.02  # thesis: fixed wherever balancing is on
DT = 0.01  # the frame
RESET_S = 0.02  # inactive longer than this: reset (B-Human 2019: 20 ms)


@dataclass(frozen=True)
class BalancerConfig:
    """Output smoothing and rate limit per axis (B-Human 2019: pitch 0.4 and 1 deg/frame, roll 0.2 and 2)."""

    smoothing: tuple[float, float] = (0.4, 0.2)  # (pitch axis = CoM_foot x, roll axis = y)
    rate_deg: tuple[float, float] = (1.0, 2.0)  # per frame
    reset_s: float = RESET_S


@dataclass(frozen=True)
class Boost:
    """G = min((|e| / |phi|)^theta, psi); phi = 0 turns the boost off."""

    phi: float = 0.0  # [mm] the error at which G = 1
    theta: float = 0.0  # exponent
    psi: float = 0.0  # cap

    def gain(self, e: float) -> float:
        if self.phi == 0.0 or self.psi <= 0.0:
            return 0.0
        return min((abs(e) / abs(self.phi)) ** self.theta, self.psi)


@dataclass(frozen=True)
class Axis:
    """One axis of one keyframe: gains, boost, and the joints with their factors."""

    p: float = 0.0
    d: float = 0.0
    p_boost_max: float = 0.0
    d_boost_max: float = 0.0
    positive: Boost = field(default_factory=Boost)  # e > 0: CoM ahead of (x) / left of (y) the setpoint
    negative: Boost = field(default_factory=Boost)
    joints: tuple[tuple[str, float], ...] = ()

    @property
    def active(self) -> bool:
        return bool(self.joints)

    def gains(self, e: float) -> tuple[float, float]:
        g = (self.positive if e > 0 else self.negative).gain(e)
        return self.p + min(g, self.p_boost_max), self.d + min(g, self.d_boost_max)


@dataclass(frozen=True)
class Balance:
    """A keyframe's balancer settings; `setpoint` is CoM_foot [mm] (x, y) at the keyframe's end."""

    setpoint: tuple[float, float]
    pitch: Axis = field(default_factory=Axis)  # acts on CoM_foot x
    roll: Axis = field(default_factory=Axis)  # acts on CoM_foot y

    def mirrored(self) -> "Balance":
        """Left/right swapped: y flips, so the roll axis's boosts swap; joint factors follow each
        joint's mirror sign (and, on the roll axis, the flipped error)."""
        def joints(ax: Axis, flip: float):
            return tuple((mirror_motor(j), f * MIRROR_SIGN[j] * flip) for j, f in ax.joints)
        return Balance((self.setpoint[0], -self.setpoint[1]),
                       replace(self.pitch, joints=joints(self.pitch, 1.0)),
                       replace(self.roll, positive=self.roll.negative, negative=self.roll.positive,
                               joints=joints(self.roll, -1.0)))


class Balancer:
    """The PID state across frames. `step` returns the offsets to add to the request (MOTORS order)."""

    def __init__(self, config: BalancerConfig = BalancerConfig()) -> None:
        self.cfg = config
        self.reset()

    def reset(self) -> None:
        self.integral = np.zeros(2)
        self.last_error: np.ndarray | None = None
        self.out = np.zeros(2)  # [deg] per axis, after smoothing
        self.u = np.zeros(2)  # [deg] per axis, before smoothing (for plots)
        self.inactive_s = 0.0
        self.setpoint = np.full(2, np.nan)
        self.joints: list[tuple[tuple[str, float], ...]] = [(), ()]

    def _apply(self) -> np.ndarray:
        off = np.zeros(N_MOTORS)
        for k in (0, 1):
            o = math.radians(self.out[k])
            for j, f in self.joints[k]:
                off[INDEX[j]] += f * o
        return off

    def _smooth(self, k: int, target: float) -> None:
        step = self.cfg.smoothing[k] * (target - self.out[k])
        r = self.cfg.rate_deg[k]
        self.out[k] += min(max(step, -r), r)

    def idle(self) -> np.ndarray | float:
        """A frame without balancing: the output decays to zero through the same smoothing and
        rate limit (no jump in the request); after `reset_s` the integral and the D memory reset.
        Returns the joint offsets, or 0.0 once nothing is left to decay (most frames)."""
        self.inactive_s += DT
        if self.inactive_s > self.cfg.reset_s + 1e-9 and self.last_error is not None:
            self.integral[:] = 0.0
            self.last_error = None
            self.setpoint = np.full(2, np.nan)
        if not self.out.any():
            self.u[:] = 0.0
            return 0.0
        self.u[:] = 0.0
        for k in (0, 1):
            self._smooth(k, 0.0)
            if abs(self.out[k]) < 1e-3:
                self.out[k] = 0.0
        return self._apply()

    def step(self, bal: Balance, setpoint: np.ndarray, com_foot: np.ndarray) -> np.ndarray:
        """One balanced frame: `setpoint` is the interpolated CoM_foot setpoint [mm], `com_foot`
        the measured CoM_foot [mm]. Returns the joint offsets [rad]."""
        self.inactive_s = 0.0
        e = np.asarray(com_foot, float) - np.asarray(setpoint, float)
        de = np.zeros(2) if self.last_error is None else e - self.last_error
        self.last_error = e
        self.setpoint = np.asarray(setpoint, float)
        for k, ax in enumerate((bal.pitch, bal.roll)):
            if not ax.active:
                self.integral[k] = 0.0
                self.u[k] = 0.0
                self._smooth(k, 0.0)
                continue
            kp, kd = ax.gains(float(e[k]))
            self.integral[k] += e[k]
            self.u[k] = (kp * e[k] + I_GAIN * self.integral[k] + kd * de[k] / DT) * DT
            self._smooth(k, self.u[k])
            self.joints[k] = ax.joints
        return self._apply()


__all__ = ["Balance", "Axis", "Boost", "Balancer", "BalancerConfig", "I_GAIN"]
