"""The get-up engine: one sensor frame in, one joint request and a status out, every 10 ms.

States:

    starting --> standing --(tilt > 45 deg)--> falling --(at rest)--> getting_up
    getting_up --(motion done, on loaded feet within 35 deg of upright)--> settling
    settling --(1 s, and upright on loaded feet)--> standing (easing into the stand pose)
    getting_up --(motion done, not on its feet)--> getting_up (a re-decision: the next attempt) | help
    settling --(3 s without getting upright)--> getting_up (the next attempt) | help
    getting_up --(abort bounds crossed)--> aborting --(2 s)--> getting_up (next attempt) | help
    standing --(feet unloaded for 0.5 s)--> lifted --(feet loaded)--> standing
    help: soft and safe; leaves only when the robot is upright again (someone stood it up)

Every decision of a motion from the robot's state after the first is an attempt, so a robot that
a motion leaves where it started cannot loop: after `max_attempts` it asks for help.

Frame numbers. The engine keeps to the robot's clock: a frame whose number is not above the last
one (duplicated or out of order) is answered with the last request and counted (`stale_frames`);
when frames were lost (a number more than one above the last), the state machine runs once for
every missed frame on the newest frame, so timers, interpolation and waits keep pace with the
robot's time, and the gap is counted (`lost_frames`).

While getting up, a `Player` runs one motion: linear interpolation per frame from the pose at
keyframe start to its targets (exactly on target at the keyframe's end), optional blocks decided
once before they run, waits after keyframes (until a condition holds, a maximum time passes,
or the distance to the condition has grown in more than `cancel` frames), and the keyframe's
abort bounds interpolated from the previous keyframe's. `next` chains motions (back ->
from_split) within one attempt.

The engine never sees ground truth, never does I/O, and every request it returns lies inside
the joint limits. A frame with NaN or out-of-range values is rejected: the engine holds its last
request and counts the error.
"""
from __future__ import annotations

import copy
import math
from collections import deque
from dataclasses import dataclass, field, replace

import numpy as np

from . import conditions as C
from . import falls, selection
from .abort import AbortConfig, crossing, interpolate, safe_fall_request
from .balancer import Balancer, BalancerConfig
from .compensation import Compensator, Entry
from .joints import INDEX, N_MOTORS
from .keyframes import Block, Bounds, Keyframe, Motion, mirrored
from .kinematics import ArmGeometry, BodyModel, feet_reference_com_foot, measured_com_foot
from .limits import JointLimits
from .messages import FRAME_SECONDS, JointRequest, SensorFrame, Status
from .sides import SidePlan

DEG = math.degrees
_LHIP = INDEX["LHipPitch"]
HISTORY = 12  # frames of requests kept for joint errors


COM_REFERENCES = ("feet", "fused")  # EngineConfig.com_reference
DEFAULT_COM_REFERENCE = "feet"


@dataclass(frozen=True)
class EngineConfig:
    abort: AbortConfig = field(default_factory=AbortConfig)
    fall_tilt_deg: float = 45.0  # standing or settling robot beyond this: it is falling
    rest_rate_deg_s: float = 20.0  # a fallen robot is at rest when the gyro stays below this ...
    rest_frames: int = 20  # ... for this many frames
    fall_timeout_s: float = 3.0  # decide anyway after this long in 'falling'
    settle_s: float = 1.0  # hold the stand pose this long after a get-up before 'standing'
    settle_timeout_s: float = 3.0  # settling this long without getting upright: the next attempt
    settle_tilt_deg: float = 35.0  # a motion ends on the feet within this tilt: settle, else re-decide
    on_feet_grace_s: float = 0.3  # a motion's end waits this long for the feet to be loaded (FSR dips while rocking)
    lifted_s: float = 0.5  # standing with unloaded feet this long: lifted
    help_stiffness: float = 0.1
    stand_motion: str = "stand"
    max_catch_up_frames: int = 25  # lost frames caught up at most (a longer gap is counted, not replayed)
    aborts: bool = True  # False: bounds are checked and reported (`crossing`) but never abort (bound studies)
    balancer: bool = True  # the CoM_foot PID (needs a BodyModel); False = ablated
    compensation: bool = True  # joint compensation; False = ablated
    # the balancer's CoM_foot: "feet" (the soles are the reference of up where both lie flat in one
    # plane, else the fused angles; measured, docs/methods.md) or "fused" (the fused angles always)
    com_reference: str = DEFAULT_COM_REFERENCE
    balancer_config: BalancerConfig = field(default_factory=BalancerConfig)

    def __post_init__(self) -> None:
        if self.com_reference not in COM_REFERENCES:  # else estimate_com_foot would fall to "fused"
            raise ValueError(f"EngineConfig.com_reference {self.com_reference!r}: choose from {', '.join(COM_REFERENCES)}")


# The engine's plausibility bounds on a frame (wider than a NAO moves, narrower than what
# messages.SensorFrame accepts at all), and what a value outside them is called: field ->
# (low, high, problem). Joint angles [rad], gyro [rad/s], accel [m/s^2], FSRs [N].
_FRAME_BOUNDS = {"q": (-math.pi, math.pi, "joint angle out of range"),
                 "gyro": (-40.0, 40.0, "IMU value out of range"), "accel": (-60.0, 60.0, "IMU value out of range"),
                 "fsr_left": (-1.0, 100.0, "FSR value out of range"), "fsr_right": (-1.0, 100.0, "FSR value out of range")}
_FRAME_LO, _FRAME_HI = (np.concatenate([np.full(SensorFrame.SIZES[k], b[i]) for k, b in _FRAME_BOUNDS.items()])
                        for i in (0, 1))
_PITCH_MAX, _ROLL_MAX = math.pi + 1e-6, math.pi / 2 + 1e-6  # fused torso angles [rad]


def _finite(x: np.ndarray) -> np.ndarray:
    """x with NaN and infinities replaced as np.nan_to_num does; the check alone when all is
    finite (nan_to_num's own cost, about 10 us, is a large share of a controller step)."""
    return x if np.isfinite(x).all() else np.nan_to_num(x)


def _describe(c: C.Condition) -> str:
    if isinstance(c, C.All):
        return " and ".join(_describe(x) for x in c.items)
    if isinstance(c, C.Any_):
        return " or ".join(_describe(x) for x in c.items)
    name = c.var + (f"[{c.joint or c.keyframe}]" if c.joint or c.keyframe else "")
    parts = []
    if c.lo != -math.inf:
        parts.append(f">= {c.lo:g}")
    if c.hi != math.inf:
        parts.append(f"<= {c.hi:g}")
    return ("not " if c.negate else "") + name + " " + " and ".join(parts)


class Player:
    """Plays one motion frame by frame."""

    def __init__(self, motion: Motion, start: np.ndarray, prev_bounds: Bounds | None = None,
                 start_stiffness: np.ndarray | None = None) -> None:
        """start_stiffness: ease the stiffness from this over the first keyframe (else it steps)."""
        self.motion = motion
        self.ease_from = None if start_stiffness is None else np.asarray(start_stiffness, float).copy()
        self.stack: list[list] = [[motion.items, 0]]
        self.request = start.copy()
        self.stiffness = motion.stiffness.copy()
        self.bounds_prev = prev_bounds or motion.abort
        self.bounds_end = self.bounds_prev
        self.kf: Keyframe | None = None
        self.f = 0
        self.n = 1
        self.start = start.copy()
        self.target = start.copy()
        self.waiting = False
        self.wait_t = 0.0
        self.wait_grew = 0
        self.wait_last: float | None = None
        self.done = False
        self.ended_wait: str | None = None  # how the last wait ended: held, max, cancelled
        self._last_kf: Keyframe | None = None
        self.played: set[str] = set()  # keyframes started so far (the `played` condition reads it)
        # joint compensation: a function of the keyframe's entries -> target offsets [rad], set by
        # the engine (None = off); the offsets go into the keyframe targets, so the request of the
        # keyframe's last frame (the next keyframe's start) carries them on without a jump
        self.comp_fn = None
        self.comp = np.zeros(N_MOTORS)
        # the balancer's setpoint runs from the previous keyframe's end setpoint (None: from the
        # measured CoM_foot when balancing starts) to this keyframe's
        self.sp_prev: np.ndarray | None = None
        self.sp_end: np.ndarray | None = None

    # -- sequencing
    def _advance(self, obs: C.Observation) -> bool:
        while self.stack:
            top = self.stack[-1]
            items, i = top
            if i >= len(items):
                self.stack.pop()
                continue
            top[1] = i + 1
            it = items[i]
            if isinstance(it, Block):
                for br in it.branches:
                    if br.condition is None or C.holds(br.condition, obs):
                        self.stack.append([br.items, 0])
                        break
                continue
            self._start(it)
            return True
        return False

    def _start(self, kf: Keyframe) -> None:
        self.kf = kf
        self.played.add(kf.name)
        self.f = 0
        self.n = kf.frames
        self.start = self.request.copy()
        self.target = np.where(np.isnan(kf.targets), self.start, kf.targets)
        self.stiffness = np.where(np.isnan(kf.stiffness), self.stiffness, kf.stiffness)
        self.bounds_end = kf.abort or self.bounds_prev
        self.waiting = False
        self.sp_prev = self.sp_end
        self.sp_end = None if kf.balance is None else np.array(kf.balance.setpoint, float)

    def _finish(self) -> None:
        """The keyframe (and its wait) is over: its end bounds become the next one's start bounds."""
        self.bounds_prev = self.bounds_end
        self._last_kf = self.kf
        self.kf = None
        self.waiting = False

    def _wait_over(self, obs: C.Observation) -> bool:
        w = self.kf.wait
        obs.time_waited = self.wait_t
        if C.holds(w.until, obs):
            self.ended_wait = "held"
            return True
        if self.wait_t >= w.max_s - 1e-9:
            self.ended_wait = "max"
            return True
        d = C.distance(w.until, obs)
        if self.wait_last is not None and d > self.wait_last + 1e-9:
            self.wait_grew += 1
        self.wait_last = d
        if w.cancel_after is not None and self.wait_grew > w.cancel_after:
            self.ended_wait = "cancelled"
            return True
        return False

    # -- per frame
    def step(self, obs: C.Observation) -> None:
        obs.played = self.played
        for _ in range(1000):  # blocks and satisfied waits resolve within one frame
            if self.kf is None and not self._advance(obs):
                self.done = True
                return
            if self.waiting:
                if self._wait_over(obs):
                    self._finish()
                    continue
                self.wait_t += FRAME_SECONDS
                self.request = self.target + self._compensation()
                return
            self.f += 1
            a = self.f / self.n
            target = self.target + self._compensation()
            self.request = self.start + (target - self.start) * a if self.f < self.n else target
            if self.f >= self.n:
                if self.kf.wait is not None:
                    self.waiting, self.wait_t, self.wait_grew, self.wait_last = True, 0.0, 0, None
                else:
                    self._finish()
            return

    def _compensation(self) -> np.ndarray | float:
        if self.comp_fn is None or not self.kf.compensation:
            self.comp = np.zeros(N_MOTORS)
            return 0.0
        self.comp = self.comp_fn(self.kf.compensation)
        return self.comp

    def fraction(self) -> float:
        """How far the current keyframe is (1 while waiting or between keyframes)."""
        return 1.0 if self.kf is None or self.waiting else self.f / self.n

    def bounds(self) -> Bounds:
        if self.kf is None:
            return self.bounds_prev
        return interpolate(self.bounds_prev, self.bounds_end, 1.0 if self.waiting else self.f / self.n)

    def stiffness_now(self) -> np.ndarray:
        s = self.stiffness.copy()
        if self.ease_from is not None:
            if self.kf is not None and not self.waiting and self.f < self.n:
                a = self.f / self.n
                s = self.ease_from + (s - self.ease_from) * a
            elif self.kf is None or self.f >= self.n:
                self.ease_from = None
        if self.kf is not None:
            s[self.kf.off] = 0.0
        return s

    def current(self) -> Keyframe | None:
        return self.kf if self.kf is not None else self._last_kf

    def waiting_for(self) -> str | None:
        if self.kf is not None and self.waiting:
            return f"{_describe(self.kf.wait.until)} ({self.wait_t:.2f} s)"
        return None


class GetUpEngine:
    """The controller's pure core. `step(frame)` -> (JointRequest, Status)."""

    def __init__(self, motions: dict[str, Motion], limits: JointLimits, config: EngineConfig = EngineConfig(),
                 geometry: ArmGeometry = ArmGeometry(), first_motion: str | None = None,
                 body: BodyModel | None = None) -> None:
        """body: the robot's kinematic model, needed by the balancer (without it, no balancing)."""
        self.limits = limits
        self.cfg = config
        self.set_motions(motions)
        self.geometry = geometry
        if first_motion is not None and first_motion not in motions:
            raise ValueError(f"unknown motion {first_motion!r}")
        self.first_motion = first_motion  # testing aid: the first decision plays this motion
        self.body = body
        self.reset()

    def reset(self) -> None:
        """Forget the robot: the next frame starts a new life (`starting`), as after a reboot.
        Motions, limits and configuration stay; a controller service calls this when its robot
        is replaced or a new trial begins, instead of rebuilding the engine."""
        self.status = Status()
        self.history: deque[np.ndarray] = deque(maxlen=HISTORY)
        self.last: JointRequest | None = None
        self.player: Player | None = None
        self.state_t = 0.0
        self.rest = falls.RestDetector(math.radians(self.cfg.rest_rate_deg_s), self.cfg.rest_frames)
        self._new_series()
        self.last_frame_no: int | None = None
        self.unloaded_t = 0.0
        self.log_motions: list[tuple[float, str]] = []  # (time, motion) as started
        self.log_aborts: list[dict] = []
        self.time = 0.0
        self.balancer = Balancer(self.cfg.balancer_config)
        self.compensator = Compensator()
        self.com_foot: np.ndarray | None = None  # the last measured CoM_foot [mm] (None: not balancing)
        self._q = np.zeros(N_MOTORS)
        self.done_wait_s = 0.0
        self.crossing: str | None = None  # "motion/keyframe: reason" when the torso is outside this frame's bounds

    def set_motions(self, motions: dict[str, Motion]) -> None:
        """Swap in a new, already validated motion set (hot reload). The running motion plays on
        from its own copy; the next decision uses the new set."""
        if self.cfg.stand_motion not in motions:
            raise ValueError(f"motion set has no {self.cfg.stand_motion!r} motion")
        self.motions = motions
        stand = motions[self.cfg.stand_motion].keyframes()[-1]
        self.stand_pose = np.where(np.isnan(stand.targets), 0.0, stand.targets)
        self.stand_stiffness = motions[self.cfg.stand_motion].stiffness.copy()

    # ------------------------------------------------------------------ helpers
    def _obs(self, frame: SensorFrame) -> C.Observation:
        """What conditions may read this frame; joint errors are computed only when asked for."""
        return C.Observation(torso_pitch=DEG(frame.torso_pitch), torso_roll=DEG(frame.torso_roll),
                             pitch_rate=DEG(float(frame.gyro[1])), roll_rate=DEG(float(frame.gyro[0])),
                             sitting=selection.is_sitting(frame), attempt=max(1, self.status.attempt),
                             angles=np.degrees(frame.q), history=self.history)

    def _enter(self, state: str) -> None:
        self.status.state = state
        self.state_t = 0.0
        self.rest.reset()
        self.unloaded_t = 0.0
        if state not in ("getting_up", "settling"):
            self.status.keyframe = self.status.keyframe_name = self.status.waiting_for = None
            if state != "standing":
                self.status.motion = None

    def _start_motion(self, name: str, mirror: bool, start: np.ndarray, bounds: Bounds | None = None) -> None:
        m = self.motions[name]
        mirror = self.sides.mirrored(m, mirror, self.status.attempt)
        if mirror:
            m = mirrored(m)
        self.player = self._player(m, start, bounds)
        self.done_wait_s = 0.0
        self.status.motion = name + (" (mirrored)" if mirror else "")
        self.log_motions.append((self.time, self.status.motion))

    def _new_series(self, attempt: int = 0) -> None:
        """A new series of attempts (at a reboot, a fall from standing, or a robot stood up out of
        help): the attempt count, the failed motions and the sides chosen (sides.SidePlan) start
        afresh together, here and nowhere else."""
        self.status.attempt = attempt
        self.failed: list[str] = []
        self.sides = SidePlan()

    def _decide(self, frame: SensorFrame) -> None:
        choice = selection.choose(frame, self.status.attempt, self.failed, set(self.motions), self.geometry)
        if self.first_motion is not None:
            choice = selection.Choice("forced", self.first_motion, False)
            self.first_motion = None
        self.sides.decide(self.motions[choice.motion], frame, choice.mirrored, self.status.attempt)
        self.status.situation = choice.situation
        start = self.last.angles if self.last is not None else frame.q
        self._enter("getting_up")
        self._start_motion(choice.motion, choice.mirrored, self.limits.clip(start))

    def _on_feet(self, frame: SensorFrame) -> bool:
        """Weight on the feet and the torso within settle_tilt_deg of upright: the motion can settle."""
        tilt = math.radians(self.cfg.settle_tilt_deg)
        return (selection.feet_load(frame) > selection.FEET_LOADED_N and abs(frame.torso_pitch) < tilt
                and abs(frame.torso_roll) < tilt)

    def _ease_into_stand(self) -> None:
        """Play the stand motion from the last request, easing the stiffness too (no jump after a get-up)."""
        last = self.last
        start = last.angles if last is not None else self.stand_pose
        self.player = self._player(self.motions[self.cfg.stand_motion], self.limits.clip(start),
                                   start_stiffness=None if last is None else last.stiffness)

    def _player(self, motion: Motion, start: np.ndarray, bounds: Bounds | None = None,
                start_stiffness: np.ndarray | None = None) -> Player:
        p = Player(motion, start, bounds, start_stiffness)
        if self.cfg.compensation:
            p.comp_fn = self._compensate
        return p

    def _compensate(self, entries: tuple[Entry, ...]) -> np.ndarray:
        return self.compensator.step(entries, self.history, self._q)

    def _balance(self, frame: SensorFrame, p: Player | None) -> np.ndarray | float:
        """The balancer's joint offsets for this frame (0 when the keyframe does not balance).

        Between keyframes and after the motion's end (settling), the last keyframe's balance
        keeps running at its end setpoint, as B-Human's balance-out does."""
        kf = p.current() if p is not None else None
        bal = kf.balance if kf is not None and self.cfg.balancer and self.body is not None else None
        if bal is None:
            self.com_foot = None
            return self.balancer.idle()
        cf = self.estimate_com_foot(frame)
        self.com_foot = cf
        if p.sp_prev is None:
            p.sp_prev = cf.copy()
        sp = p.sp_prev + (p.sp_end - p.sp_prev) * p.fraction()  # sp_end: current()'s, set when it started
        return self.balancer.step(bal, sp, cf)

    def estimate_com_foot(self, frame: SensorFrame) -> np.ndarray:
        """CoM_foot [mm] as the balancer sees it, by the configured estimate (`com_reference`)."""
        if self.cfg.com_reference == "feet":
            return feet_reference_com_foot(self.body, frame.q, frame.torso_pitch, frame.torso_roll,
                                           float(frame.fsr_left.sum() + frame.fsr_right.sum()))[0]
        return measured_com_foot(self.body, frame.q, frame.torso_pitch, frame.torso_roll)

    def _stand_request(self, frame: SensorFrame) -> tuple[np.ndarray, np.ndarray]:
        if self.player is not None and not self.player.done:
            self.player.step(self._obs(frame))
            if not self.player.done:
                return self.player.request + self._balance(frame, self.player), self.player.stiffness_now()
        return self.stand_pose + self._balance(frame, None), self.stand_stiffness

    def _help_request(self, frame: SensorFrame) -> tuple[np.ndarray, np.ndarray]:
        """Soft where the joints are, until someone stands the robot up."""
        return frame.q.copy(), np.full(N_MOTORS, self.cfg.help_stiffness)

    def _next_attempt(self, frame: SensorFrame) -> tuple[np.ndarray, np.ndarray]:
        """A re-decision from the robot's state: it counts as the next attempt (or help after the last)."""
        st = self.status
        st.attempt += 1
        if st.attempt > self.cfg.abort.max_attempts:
            self._enter("help")
            return self._help_request(frame)
        self._decide(frame)
        return self._getting_up(frame)

    @staticmethod
    def check_frame(frame: SensorFrame) -> str | None:
        """Why a frame is unusable, or None. Values a real NAO cannot report count as errors.

        The common case (a good frame) is one concatenation and one bounds test: NaN fails every
        comparison, so `lo <= v <= hi` also rejects non-finite values. Only a bad frame takes the
        slow path that names what is wrong (numpy's per-call cost on small arrays, not the
        arithmetic, is what a controller step pays for)."""
        try:
            v = np.concatenate((frame.q, frame.gyro, frame.accel, frame.fsr_left, frame.fsr_right))
            ok = v.shape == _FRAME_LO.shape and bool(((v >= _FRAME_LO) & (v <= _FRAME_HI)).all())
        except (TypeError, ValueError):
            ok = False
        p, r = frame.torso_pitch, frame.torso_roll
        if ok and abs(p) <= _PITCH_MAX and abs(r) <= _ROLL_MAX:
            return None
        return GetUpEngine._frame_problem(frame)

    @staticmethod
    def _frame_problem(frame: SensorFrame) -> str | None:
        """The first thing wrong with a frame that failed the fast test, in words (the same
        _FRAME_BOUNDS: shapes and finiteness first, then the torso angles, then each field)."""
        vecs = {name: getattr(frame, name) for name in _FRAME_BOUNDS}
        for name, v in vecs.items():
            if np.shape(v) != (SensorFrame.SIZES[name],):
                return f"{name} has shape {np.shape(v)}, expected ({SensorFrame.SIZES[name]},)"
            if not np.all(np.isfinite(v)):
                return f"{name} is not finite"
        if not (math.isfinite(frame.torso_pitch) and math.isfinite(frame.torso_roll)):
            return "torso angles are not finite"
        if abs(frame.torso_pitch) > _PITCH_MAX or abs(frame.torso_roll) > _ROLL_MAX:
            return "torso angles out of range"
        for name, (lo, hi, problem) in _FRAME_BOUNDS.items():
            if np.any(vecs[name] < lo) or np.any(vecs[name] > hi):
                return problem
        return None

    # ------------------------------------------------------------------ the frame
    def step(self, frame: SensorFrame) -> tuple[JointRequest, Status]:
        problem = self.check_frame(frame)
        if problem is not None:
            self.status.frame_errors += 1
            if self.last is None:  # nothing safe to hold yet: stay soft where we are told nothing
                self.last = JointRequest(self.limits.clip(np.zeros(N_MOTORS)), np.zeros(N_MOTORS))
            return JointRequest(self.last.angles, self.last.stiffness, int(getattr(frame, "frame", -1))), \
                replace(self.status)
        runs = 1
        if self.last_frame_no is not None:
            gap = frame.frame - self.last_frame_no
            if gap < 1 and self.last is not None:
                self.status.stale_frames += 1
                return JointRequest(self.last.angles, self.last.stiffness, frame.frame), replace(self.status)
            if gap > 1:
                self.status.lost_frames += gap - 1
                runs = min(gap, self.cfg.max_catch_up_frames)
        self.last_frame_no = frame.frame
        self.time = frame.time
        self._q = frame.q
        req = self.last
        for _ in range(runs):
            self.state_t += FRAME_SECONDS
            angles, stiffness = self._state_machine(frame)
            angles = self.limits.clip(_finite(angles))
            stiffness = np.clip(_finite(stiffness), 0.0, 1.0)
            req = JointRequest(angles, stiffness, frame.frame)
            self.last = req
            self.history.append(angles.copy())
        return req, self._snapshot(frame)

    def _snapshot(self, frame: SensorFrame) -> Status:
        """This frame's status as a fresh object (the engine's own keeps changing). A shallow copy
        of plain fields and a few floats: about 3 us, inside the 10 ms frame."""
        st = copy.copy(self.status)
        st.frame, st.time = int(frame.frame), float(frame.time)
        b = self.balancer
        if self.com_foot is not None:
            st.com_foot = tuple(self.com_foot.tolist())
            sp = b.setpoint.tolist()
            st.setpoint = tuple(sp) if math.isfinite(sp[0]) and math.isfinite(sp[1]) else None
        else:
            st.com_foot = st.setpoint = None
        st.balance_out = tuple(b.out.tolist())
        p = self.player
        st.hip_comp = math.degrees(p.comp[_LHIP]) if p is not None else 0.0
        return st

    def _state_machine(self, frame: SensorFrame) -> tuple[np.ndarray, np.ndarray]:
        st = self.status
        pitch, roll = frame.torso_pitch, frame.torso_roll
        tilted = falls.tilted(pitch, roll, self.cfg.fall_tilt_deg)
        if st.state == "starting":
            self._new_series()
            if selection.is_upright(frame):
                # already up: ease into the stand pose (the stand motion), no get-up attempt
                self.player = self._player(self.motions[self.cfg.stand_motion], self.limits.clip(frame.q))
                self._enter("standing")
            else:
                self._enter("falling")
        if st.state in ("standing", "settling", "lifted") and tilted:
            self._enter("falling")
            self._new_series()
            self.player = None
        if st.state == "standing" and selection.feet_load(frame) <= selection.FEET_LOADED_N:
            self.unloaded_t += FRAME_SECONDS
            if self.unloaded_t >= self.cfg.lifted_s:
                self._enter("lifted")
        elif st.state == "standing":
            self.unloaded_t = 0.0
        if st.state == "lifted":
            if selection.is_upright(frame):
                self._enter("standing")
            return self._stand_request(frame)
        if st.state == "standing":
            return self._stand_request(frame)
        if st.state == "settling":
            if self.state_t >= self.cfg.settle_s and selection.is_upright(frame):
                self._ease_into_stand()
                self._enter("standing")
                return self._stand_request(frame)
            if self.state_t >= self.cfg.settle_timeout_s:
                return self._next_attempt(frame)
            return self.player.request + self._balance(frame, self.player), self.player.stiffness_now()
        if st.state == "falling":
            at_rest = self.rest.update(self.state_t, float(np.linalg.norm(frame.gyro)))
            if at_rest or self.state_t >= self.cfg.fall_timeout_s:
                st.attempt = max(1, st.attempt)
                self._decide(frame)
            else:
                return safe_fall_request(frame.q, pitch, self.cfg.abort)
        if st.state == "aborting":
            if self.state_t >= self.cfg.abort.wait_s:
                st.attempt += 1
                if st.attempt > self.cfg.abort.max_attempts:
                    self._enter("help")
                else:
                    self.last = None  # start the new attempt from where the joints are
                    self._decide(frame)
            if st.state == "aborting":
                return safe_fall_request(frame.q, pitch, self.cfg.abort)
        if st.state == "help":
            if selection.is_upright(frame):
                self._new_series(attempt=1)
                self._decide(frame)
            else:
                return self._help_request(frame)
        if st.state == "getting_up":
            return self._getting_up(frame)
        raise AssertionError(f"unhandled state {st.state}")  # pragma: no cover

    def _getting_up(self, frame: SensorFrame) -> tuple[np.ndarray, np.ndarray]:
        st = self.status
        obs = self._obs(frame)
        p = self.player
        p.step(obs)
        if p.done:
            m = p.motion
            if m.next is not None:
                self._start_motion(m.next, m.mirrored, p.request, p.bounds_prev)
                return self._getting_up(frame)
            if self._on_feet(frame):
                self._enter("settling")
                st.waiting_for = None
                return p.request + self._balance(frame, p), p.stiffness_now()
            self.done_wait_s += FRAME_SECONDS
            if self.done_wait_s < self.cfg.on_feet_grace_s:  # one frame of unloaded feet is not a verdict
                return p.request + self._balance(frame, p), p.stiffness_now()
            self.failed.append(p.motion.name)
            return self._next_attempt(frame)  # the motion left the robot off its feet
        reason = crossing(p.bounds(), frame.torso_pitch, frame.torso_roll)
        kf = p.current()
        self.crossing = None if reason is None else f"{p.motion.name}/{kf.name if kf else '-'}: {reason}"
        if not self.cfg.aborts:
            reason = None
        st.keyframe = kf.index if kf else None
        st.keyframe_name = kf.name if kf else None
        st.waiting_for = p.waiting_for()
        if reason is not None:
            st.last_abort = f"{p.motion.name}/{kf.name if kf else '-'}: {reason}"
            self.log_aborts.append({"time": round(self.time, 3), "motion": p.motion.name,
                                    "keyframe": kf.index if kf else None, "keyframe_name": kf.name if kf else None,
                                    "reason": reason})
            self.failed.append(p.motion.name)
            self._enter("aborting")
            self.balancer.reset()
            return safe_fall_request(frame.q, frame.torso_pitch, self.cfg.abort)
        return p.request + self._balance(frame, p), p.stiffness_now()
