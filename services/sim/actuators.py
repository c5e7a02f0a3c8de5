"""The NAO's joint actuators: delayed, rate-limited, torque-limited, loose, hot and worn.

Per joint (25 motors, vectorised), every physics substep:

1. **Delay.** A request acts `delay_frames` whole frames after it was sent (the DCM pipeline).
2. **Servo.** A velocity-level position servo: it asks for velocity (target - q) / tau, clipped
   to NAOqi's velocity limit, with tau the joint's servo lag (B-Human's PT2 fits minus the
   transport delay, so that the total request-to-response lag is 30-40 ms).
3. **Torque.** The torque that can be applied is capped at stiffness x heat limit x strength x
   effort, and falls linearly with speed to zero at the motor's no-load speed while the motor
   drives in the direction of motion (a DC motor's torque/speed line; full torque to brake).
4. **Play.** A dead band of width `play` around the target: inside it the link is free except for
   gear friction; outside it the servo pulls the link to the near edge, so a loaded joint
   settles half the play short, on the side of the load. At the edge, while the load pushes the
   link outward (the motor last pushed towards the target), the gear is in contact and the servo
   holds it; deciding by position alone made loaded joints cycle between free and engaged.
5. **Friction.** Gear friction holds an unpowered joint (stiffness 0 or inside the dead band).
6. **Heat.** Temperature rises with (torque / continuous torque)^2 and cools towards ambient;
   the available stiffness falls from 70 C (the NAO firmware's "hot" status), by 30 % at 90 C
   ("very hot"), 50 % at 110 C, to 0 at 120 C ("critically hot").
7. **Wear.** Strength factor, calibration offset (the joint sits `offset` away from where its own
   sensor says it is), stuck under load (the joint does not move while the load exceeds a
   threshold), and a defective position sensor (the reading freezes).

The model is plain numpy so it can be tested without PyBullet; `Simulator` feeds it the joint
states and applies its velocity targets and torque caps with PyBullet's VELOCITY_CONTROL. The
per-substep law (steps 2-5 and the stuck joint) is one compiled loop over the joints
(`servo_law`, numba): it runs twice per frame between Bullet steps, where two dozen numpy calls
on 25-vectors cost a tenth of the frame.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numba
import numpy as np

from getup_core.joints import MOTORS, N_MOTORS

from . import figures as F
from .profiles import AMBIENT_C, TRANSPORT_DELAY_FRAMES, Condition

# Heat model (per joint): dT/dt = HEAT_RATE * (tau / tau_cont)^2 - (T - ambient) / COOL_TIME.
# At the continuous torque the steady rise is HEAT_RATE * COOL_TIME = 50 K; holding the stall
# torque heats about 1 K/s, so a joint fighting a load for a minute gets hot.
HEAT_RATE = 50.0 / 600.0  # K/s at continuous torque
COOL_TIME = 600.0  # s
HEAT_LIMIT_TABLE = ((70.0, 1.0), (90.0, 0.7), (110.0, 0.5), (120.0, 0.0))  # (deg C, max stiffness)

EDGE_BAND = 0.2  # within this fraction of the half play from the edge, a loaded link counts as at the edge
FRICTION_FRACTION_OF_STALL = 0.03  # gear friction, as a fraction of the derived stall torque
DEFAULT_SERVO_LAG = 0.015  # s, for joints without a PT2 fit (head, arms)
MIN_SERVO_LAG = 0.010  # never faster than the 10 ms physics step can integrate


_HEAT_XS = np.array([AMBIENT_C] + [t for t, _ in HEAT_LIMIT_TABLE])
_HEAT_YS = np.array([1.0] + [s for _, s in HEAT_LIMIT_TABLE])


def heat_limit(temperature: np.ndarray) -> np.ndarray:
    """Maximum stiffness the firmware allows at a temperature (piecewise linear)."""
    return np.interp(temperature, _HEAT_XS, _HEAT_YS)


@numba.njit(cache=True)
def servo_law(target, q, qd, load, half, edge, inv_tau, vlim, unpowered, tau0, inv_no_load, friction,
              hold_cap, stuck_torque, may_stick, v_out, cap_out, stuck_out) -> None:
    """One substep of the servo law, joint by joint: velocity target `v_out` and torque cap
    `cap_out` for PyBullet's velocity motor, `stuck_out` for the joints stuck under load.

    target: where the link is driven; half: half the play; edge: where the dead band's edge
    region starts; tau0: torque at zero speed (stiffness x heat x strength x effort).
    """
    for i in range(q.shape[0]):
        err = target[i] - q[i]
        sign = 1.0 if err > 0.0 else (-1.0 if err < 0.0 else 0.0)
        v = (err - sign * half[i]) * inv_tau[i]  # towards the near edge of the dead band
        v = min(max(v, -vlim[i]), vlim[i])
        # Free (held by gear friction only): unpowered, or inside the dead band unless at its edge
        # with the load pushing the link out of it (the motor pushed towards the target last).
        dist = abs(err)
        held = dist >= edge[i] and load[i] * err > 0.0
        if (dist <= half[i] and not held) or unpowered[i]:
            v_out[i] = 0.0
            cap_out[i] = friction[i]
        else:
            # DC motor line: the torque falls with speed while the motor drives along the motion.
            droop = max(1.0 - abs(qd[i]) * inv_no_load[i], 0.0) if v * qd[i] > 0.0 else 1.0
            v_out[i] = v
            cap_out[i] = max(tau0[i] * droop, friction[i])
        # Stuck under load: the joint holds still (with what torque it has) while the load is high.
        stuck = may_stick[i] and abs(load[i]) >= stuck_torque[i]
        stuck_out[i] = stuck
        if stuck:
            v_out[i] = 0.0
            cap_out[i] = hold_cap[i]


@numba.njit(cache=True)
def frame_constants(target, offset, lower, upper, stiffness, strength, effort, friction,
                    target_out, tau0_out, unpowered_out, hold_cap_out) -> None:
    """The servo law's per-frame inputs: where each link is driven (the request plus the joint's
    calibration offset, within the limits), its torque at zero speed, whether it is unpowered, and
    the torque a stuck joint holds with."""
    for i in range(target.shape[0]):
        target_out[i] = min(max(target[i] + offset[i], lower[i]), upper[i])
        tau0 = stiffness[i] * strength[i] * effort[i]
        tau0_out[i] = tau0
        unpowered_out[i] = tau0 <= 1e-9
        hold_cap_out[i] = max(tau0, friction[i])


@numba.njit(cache=True)
def heat_step(temperature, torque, continuous_torque, dt) -> None:
    """Advance the joint temperatures in place by `dt` with the mean applied torque (see HEAT_RATE)."""
    for i in range(temperature.shape[0]):
        x = torque[i] / continuous_torque[i]
        temperature[i] += dt * (HEAT_RATE * x * x - (temperature[i] - AMBIENT_C) / COOL_TIME)


@dataclass
class ActuatorParams:
    """Per-joint constants of the nominal robot (from the figures)."""

    effort: np.ndarray
    velocity_limit: np.ndarray
    no_load_speed: np.ndarray
    continuous_torque: np.ndarray
    friction: np.ndarray
    servo_lag: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    @classmethod
    def nominal(cls) -> "ActuatorParams":
        lags = []
        for name in MOTORS:
            lag = F.pt2_lag(name)
            lags.append(DEFAULT_SERVO_LAG if lag is None
                        else max(MIN_SERVO_LAG, lag - TRANSPORT_DELAY_FRAMES * 0.01))
        lim = [F.limits(n) for n in MOTORS]
        return cls(
            effort=np.array([F.effort(n) for n in MOTORS]),
            velocity_limit=np.array([F.velocity_limit(n) for n in MOTORS]),
            no_load_speed=np.array([F.no_load_speed(n) for n in MOTORS]),
            continuous_torque=np.array([F.continuous_torque(n) for n in MOTORS]),
            friction=np.array([FRICTION_FRACTION_OF_STALL * F.joint_level(n)["stall_torque_Nm"] for n in MOTORS]),
            servo_lag=np.array(lags),
            lower=np.array([lo for lo, _ in lim]),
            upper=np.array([hi for _, hi in lim]),
        )


class Actuators:
    """State and per-substep law of the 25 motors."""

    def __init__(self, params: ActuatorParams, cond: Condition, frame_dt: float = 0.01) -> None:
        self.p = params
        self.frame_dt = frame_dt
        self.delay_frames = TRANSPORT_DELAY_FRAMES + int(cond.extra_delay_frames)
        self.tau = params.servo_lag / np.asarray(cond.servo_gain)
        self.temperature = np.asarray(cond.start_temperature, float).copy()
        self.stuck_torque = np.asarray(cond.stuck_threshold) * params.effort
        self.target = np.zeros(N_MOTORS)  # request in effect (joint-sensor coordinates) [rad]
        self.stiffness_req = np.zeros(N_MOTORS)
        self.queue: deque[tuple[np.ndarray, np.ndarray]] = deque()
        self.stuck = np.zeros(N_MOTORS, bool)
        self._strength = np.asarray(cond.strength, float)
        self._offset = np.asarray(cond.offset, float)
        self._half = 0.5 * np.asarray(cond.play, float)
        self._edge = self._half * (1.0 - EDGE_BAND)
        self._inv_tau = 1.0 / self.tau
        self._inv_no_load = 1.0 / params.no_load_speed
        self._may_stick = np.isfinite(self.stuck_torque)
        self.reset_hold(np.zeros(N_MOTORS), np.zeros(N_MOTORS))
        self.begin_frame()

    def reset_hold(self, angles: np.ndarray, stiffness: np.ndarray) -> None:
        """Start with `angles` requested (and already in effect) at `stiffness`; empty pipeline."""
        self.target = np.clip(np.asarray(angles, float), self.p.lower, self.p.upper)
        self.stiffness_req = np.clip(np.asarray(stiffness, float), 0.0, 1.0)
        self.queue.clear()
        for _ in range(self.delay_frames):
            self.queue.append((self.target.copy(), self.stiffness_req.copy()))

    def command(self, angles: np.ndarray, stiffness: np.ndarray) -> None:
        """A new request enters the pipeline; the oldest one takes effect. Clipped to the limits."""
        a = np.minimum(np.maximum(np.asarray(angles, float), self.p.lower), self.p.upper)
        s = np.minimum(np.maximum(np.asarray(stiffness, float), 0.0), 1.0)
        self.queue.append((a, s))
        self.target, self.stiffness_req = self.queue.popleft()

    @property
    def stiffness_effective(self) -> np.ndarray:
        """Stiffness in effect this frame: the request, limited by the heat (set by begin_frame)."""
        return self._stiffness

    def begin_frame(self) -> None:
        """Per-frame constants of the servo law (the request in effect changes once a frame)."""
        p = self.p
        # below the firmware's first threshold the heat limit is 1 (the request is already within [0, 1])
        cool = self.temperature.max() <= HEAT_LIMIT_TABLE[0][0]
        self._stiffness = self.stiffness_req.copy() if cool else np.minimum(self.stiffness_req, heat_limit(self.temperature))
        self._target, self._tau0 = np.empty(N_MOTORS), np.empty(N_MOTORS)
        self._unpowered, self._hold_cap = np.empty(N_MOTORS, np.bool_), np.empty(N_MOTORS)
        frame_constants(self.target, self._offset, p.lower, p.upper, self._stiffness, self._strength, p.effort,
                        p.friction, self._target, self._tau0, self._unpowered, self._hold_cap)

    def substep(self, q: np.ndarray, qd: np.ndarray, load: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Velocity targets and torque caps for one physics substep (call begin_frame first).

        q, qd: true joint angles and velocities; load: torque the motor applied last substep.
        """
        p = self.p
        v, cap = np.empty(N_MOTORS), np.empty(N_MOTORS)
        servo_law(self._target, q, qd, load, self._half, self._edge, self._inv_tau, p.velocity_limit,
                  self._unpowered, self._tau0, self._inv_no_load, p.friction, self._hold_cap,
                  self.stuck_torque, self._may_stick, v, cap, self.stuck)
        return v, cap

    def end_frame(self, torque_mean: np.ndarray) -> None:
        """Advance the heat model by one frame with the mean applied torque of that frame."""
        heat_step(self.temperature, np.asarray(torque_mean, float), self.p.continuous_torque, self.frame_dt)
