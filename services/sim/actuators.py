"""The NAO's joint actuators: delayed, compliant, torque-limited, loose, hot and worn.

Per joint (25 motors, vectorised), every physics substep:

1. **Delay.** A request acts `delay_frames` whole frames after it was sent (the DCM pipeline).
2. **Servo.** A compliant position servo, a PD law on the error beyond the dead band:
   torque = K (target - q) - D qd, capped (3.). K = full torque / saturation error (the servo's
   output reaches the joint's full torque at `saturation_error`, so a load sags the joint by
   load / K); D = K tau, with tau the joint's servo lag (B-Human's PT2 fits minus the transport
   delay, so that an unloaded step takes 30-40 ms to 63 %). Bullet applies it as a velocity motor
   whose target is the law's rest velocity K e / D and whose torque cap is |K e - D qd|: where the
   link is heavy the motor applies exactly the PD torque, where it is light the link reaches the
   rest velocity within the step (the PD law's inertia-free limit) instead of overshooting it,
   so the law is stable at a 5 ms step for every link. NAOqi's velocity limit caps the target.
3. **Torque.** The cap is stiffness x heat limit x strength x hot-winding factor x effort, falling
   linearly with speed to zero at the motor's no-load speed while the motor drives in the
   direction of motion (a DC motor's torque/speed line; full torque to brake). Stiffness is a
   torque limit (NAOqi): it lowers the cap, not K.
4. **Play.** A dead band of width `play` around the target: inside it the link is free except for
   gear friction; outside it the servo pulls the link to the near edge, so a loaded joint
   settles half the play plus load / K short, on the side of the load. At the edge, while the
   load pushes the link outward (the motor last pushed towards the target), the gear is in
   contact and the servo holds it; deciding by position alone made loaded joints cycle between
   free and engaged.
5. **Friction.** Gear friction holds an unpowered joint (stiffness 0 or inside the dead band).
6. **Heat.** `thermal`: winding and housing heated by the current; the firmware's stiffness limit
   from the reported (winding) temperature; the hot winding's lower stall torque.
7. **Wear.** Strength factor, calibration offset (the joint sits `offset` away from where its own
   sensor says it is), stuck under load (the joint does not move while the load exceeds a
   threshold), and a defective position sensor (the reading freezes).

The model is plain numpy so it can be tested without PyBullet; `Simulator` feeds it the joint
states and applies its velocity targets and torque caps with PyBullet's VELOCITY_CONTROL. The
per-substep law (steps 2-5 and the stuck joint) is one compiled loop over the joints
(`servo_law`, numba): it runs in every substep between Bullet steps, where two dozen numpy calls
on 25-vectors would cost more than the law.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numba
import numpy as np

from getup_core.joints import MOTORS, N_MOTORS

from .. import figures as F
from .profiles import AMBIENT_C, TRANSPORT_DELAY_FRAMES, Condition
from .thermal import HEAT_LIMIT_TABLE, MotorFigures, Thermal, heat_limit

EDGE_BAND = 0.2  # within this fraction of the half play from the edge, a loaded link counts as at the edge
FRICTION_FRACTION_OF_STALL = 0.03  # gear friction, as a fraction of the derived stall torque
DEFAULT_SERVO_LAG = 0.015  # s, for joints without a PT2 fit (head, arms)
MIN_SERVO_LAG = 0.010  # never faster than the 10 ms physics step can integrate
LOAD_FILTER_S = 0.02  # s, low-pass of the measured load in the servo law's inertia-free branch


@numba.njit(cache=True)
def servo_law(target, q, qd, load, half, edge, gain, inv_tau, vlim, unpowered, tau0, inv_no_load, friction,
              hold_cap, stuck_torque, may_stick, load_alpha, saturated, load_filt, v_out, cap_out, stuck_out) -> None:
    """One substep of the servo law, joint by joint: velocity target `v_out` and torque cap
    `cap_out` for PyBullet's velocity motor, `stuck_out` for the joints stuck under load.

    target: where the link is driven; half: half the play; edge: where the dead band's edge
    region starts; gain: K; inv_tau: K / D; tau0: torque at zero speed (the cap before the droop);
    load: the torque the motor applied last substep. `saturated` and `load_filt` are the law's
    state (updated in place): whether the motor was held at its cap last substep, and the applied
    torque low-passed with `load_alpha` per substep. `cap_out` must hold last substep's caps.

    The PD law torque = K e - D qd is applied in one of two ways (module docstring, step 2):
    - the motor was at its cap last substep (the link is heavy for it): target the PD's rest
      velocity K e / D with cap |K e - D qd|, so the motor applies the PD torque;
    - it reached its target (the link is light): the PD's inertia-free limit, D qd = K e - load,
      with the measured load low-passed (the inertia-free limit has no inertial torque in it),
      and the physical cap; the joint then settles load / K short of the target.
    """
    for i in range(q.shape[0]):
        was_saturated = abs(load[i]) >= 0.999 * cap_out[i]
        saturated[i] = was_saturated
        load_filt[i] += load_alpha * (load[i] - load_filt[i])
        err = target[i] - q[i]
        sign = 1.0 if err > 0.0 else (-1.0 if err < 0.0 else 0.0)
        e = err - sign * half[i]  # the error beyond the near edge of the dead band
        # Free (held by gear friction only): unpowered, or inside the dead band unless at its edge
        # with the load pushing the link out of it (the motor pushed towards the target last).
        dist = abs(err)
        held = dist >= edge[i] and load[i] * err > 0.0
        if (dist <= half[i] and not held) or unpowered[i]:
            v_out[i] = 0.0
            cap_out[i] = friction[i]
        else:
            if was_saturated:
                v = e * inv_tau[i]
                pd = abs(gain[i] * (e - qd[i] / inv_tau[i]))
            else:
                v = (e - load_filt[i] / gain[i]) * inv_tau[i]
                pd = 1e30
            v = min(max(v, -vlim[i]), vlim[i])
            # DC motor line: the torque falls with speed while the motor drives along the motion.
            droop = max(1.0 - abs(qd[i]) * inv_no_load[i], 0.0) if v * qd[i] > 0.0 else 1.0
            v_out[i] = v
            cap_out[i] = max(min(pd, tau0[i] * droop), friction[i])
        # Stuck under load: the joint holds still (with what torque it has) while the load is high.
        stuck = may_stick[i] and abs(load[i]) >= stuck_torque[i]
        stuck_out[i] = stuck
        if stuck:
            v_out[i] = 0.0
            cap_out[i] = hold_cap[i]


@numba.njit(cache=True)
def frame_constants(target, offset, lower, upper, stiffness, full, saturation, friction,
                    target_out, tau0_out, gain_out, unpowered_out, hold_cap_out) -> None:
    """The servo law's per-frame inputs: where each link is driven (the request plus the joint's
    calibration offset, within the limits), its torque cap at zero speed, the servo's gain
    (full torque / saturation error: stiffness lowers the cap, not the gain), whether it is
    unpowered, and the torque a stuck joint holds with. full: the joint's torque at stiffness 1."""
    for i in range(target.shape[0]):
        target_out[i] = min(max(target[i] + offset[i], lower[i]), upper[i])
        tau0 = stiffness[i] * full[i]
        tau0_out[i] = tau0
        gain_out[i] = full[i] / saturation[i]
        unpowered_out[i] = tau0 <= 1e-9
        hold_cap_out[i] = max(tau0, friction[i])


@dataclass
class ActuatorParams:
    """Per-joint constants of the nominal robot (from the figures)."""

    effort: np.ndarray
    velocity_limit: np.ndarray
    no_load_speed: np.ndarray
    friction: np.ndarray
    servo_lag: np.ndarray
    saturation_error: np.ndarray  # [rad] error at which the servo's torque reaches the joint's full torque
    lower: np.ndarray
    upper: np.ndarray
    motors: MotorFigures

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
            friction=np.array([FRICTION_FRACTION_OF_STALL * F.joint_level(n)["stall_torque_Nm"] for n in MOTORS]),
            servo_lag=np.array(lags),
            saturation_error=np.array([F.servo_saturation_error(n) for n in MOTORS]),
            lower=np.array([lo for lo, _ in lim]),
            upper=np.array([hi for _, hi in lim]),
            motors=MotorFigures.nominal(),
        )


# The physics step [s], the simulator's default (services/sim/simulator.py re-exports it): here because
# the servo law runs once per step and its load filter is set from it. 2.5 ms since 2026-12-21: at 5 ms
# the front's methods-off rate depended on the step (docs/physics.md, "Physics step").
PHYSICS_STEP = 0.0025


class Actuators:
    """State and per-substep law of the 25 motors."""

    def __init__(self, params: ActuatorParams, cond: Condition, frame_dt: float = 0.01,
                 physics_step: float = PHYSICS_STEP) -> None:
        self.p = params
        self.frame_dt = frame_dt
        self.delay_frames = TRANSPORT_DELAY_FRAMES + int(cond.extra_delay_frames)
        self.tau = params.servo_lag / np.asarray(cond.servo_gain)
        self.stuck_torque = np.asarray(cond.stuck_threshold) * params.effort
        self.target = np.zeros(N_MOTORS)  # request in effect (joint-sensor coordinates) [rad]
        self.stiffness_req = np.zeros(N_MOTORS)
        self.queue: deque[tuple[np.ndarray, np.ndarray]] = deque()
        self.stuck = np.zeros(N_MOTORS, bool)
        self._strength = np.asarray(cond.strength, float)
        # a joint reaches strength x effort with the stall current: a weak joint draws more per N m
        self.thermal = Thermal(params.motors, params.motors.i_stall / (self._strength * params.effort),
                               cond.start_temperature, AMBIENT_C)
        self._offset = np.asarray(cond.offset, float)
        self._half = 0.5 * np.asarray(cond.play, float)
        self._edge = self._half * (1.0 - EDGE_BAND)
        self._inv_tau = 1.0 / self.tau
        self._inv_no_load = 1.0 / params.no_load_speed
        self._may_stick = np.isfinite(self.stuck_torque)
        self._saturated = np.ones(N_MOTORS, np.bool_)  # the servo law's state (see servo_law)
        self._load_filt = np.zeros(N_MOTORS)
        self._cap = np.zeros(N_MOTORS)
        self._load_alpha = min(1.0, physics_step / LOAD_FILTER_S)
        self.reset_hold(np.zeros(N_MOTORS), np.zeros(N_MOTORS))
        self.begin_frame()

    @property
    def strength(self) -> np.ndarray:
        """The joints' strength factors (wear)."""
        return self._strength

    @property
    def temperature(self) -> np.ndarray:
        """The temperature the firmware reports (the winding's) [deg C]."""
        return self.thermal.reported

    def reset_hold(self, angles: np.ndarray, stiffness: np.ndarray) -> None:
        """Start with `angles` requested (and already in effect) at `stiffness`; empty pipeline."""
        self.target = np.clip(np.asarray(angles, float), self.p.lower, self.p.upper)
        self.stiffness_req = np.clip(np.asarray(stiffness, float), 0.0, 1.0)
        self.queue.clear()
        self._saturated[:] = True
        self._load_filt[:] = 0.0
        self._cap[:] = 0.0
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

    @property
    def full_torque(self) -> np.ndarray:
        """Each joint's torque at stiffness 1 and rest this frame: strength x hot winding x effort."""
        return self._full

    @property
    def gain(self) -> np.ndarray:
        """The servo's K this frame [N m/rad]."""
        return self._gain

    def begin_frame(self) -> None:
        """Per-frame constants of the servo law (the request in effect changes once a frame)."""
        p = self.p
        temp = self.thermal.reported
        # below the firmware's first threshold the heat limit is 1 (the request is already within [0, 1])
        cool = temp.max() <= HEAT_LIMIT_TABLE[0][0]
        self._stiffness = self.stiffness_req.copy() if cool else np.minimum(self.stiffness_req, heat_limit(temp))
        self._full = self._strength * self.thermal.torque_factor() * p.effort
        self._target, self._tau0, self._gain = np.empty(N_MOTORS), np.empty(N_MOTORS), np.empty(N_MOTORS)
        self._unpowered, self._hold_cap = np.empty(N_MOTORS, np.bool_), np.empty(N_MOTORS)
        frame_constants(self.target, self._offset, p.lower, p.upper, self._stiffness, self._full, p.saturation_error,
                        p.friction, self._target, self._tau0, self._gain, self._unpowered, self._hold_cap)

    def substep(self, q: np.ndarray, qd: np.ndarray, load: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Velocity targets and torque caps for one physics substep (call begin_frame first).

        q, qd: true joint angles and velocities; load: torque the motor applied last substep.
        """
        p = self.p
        v, cap = np.empty(N_MOTORS), self._cap
        servo_law(self._target, q, qd, load, self._half, self._edge, self._gain, self._inv_tau, p.velocity_limit,
                  self._unpowered, self._tau0, self._inv_no_load, p.friction, self._hold_cap,
                  self.stuck_torque, self._may_stick, self._load_alpha, self._saturated, self._load_filt,
                  v, cap, self.stuck)
        return v, cap.copy()

    def end_frame(self, torque_sq_mean: np.ndarray) -> None:
        """Advance the motors' heat by one frame with the frame's mean squared applied torque."""
        self.thermal.step(torque_sq_mean, self.frame_dt)
