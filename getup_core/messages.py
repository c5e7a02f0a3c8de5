"""The messages between the robot, the controller, the supervisor and the monitor, as plain data
(B-Human's "representations").

A SensorFrame is what a NAO's DCM delivers every 10 ms; a JointRequest is what the controller
sends back, echoing the frame number it answers. Status is what the controller says it is doing,
GroundTruth what only the simulator knows, SupervisorEvent and RefereeState what the supervisor
decides under the league's rules. Vectors are numpy float64 arrays in `joints.MOTORS` order;
angles in radians.

Every message converts to and from a plain dict (msgpack on the bus, JSON on disk), and
`from_dict` is the one place a message from outside is checked: types, lengths, finite values
and ranges. A bad message raises ValueError with one line naming the message and the field, so
a service can log it, drop it and count it. SCHEMA_VERSION rides in every encoded message.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from .joints import N_MOTORS

FRAME_SECONDS = 0.01  # the DCM cycle
SCHEMA_VERSION = 1
STATES = ("starting", "standing", "falling", "getting_up", "aborting", "settling", "lifted", "help", "hold")


# ---------------------------------------------------------------------- field checks
def _mapping(d, what: str) -> dict:
    if not isinstance(d, dict):
        raise ValueError(f"{what}: not a mapping")
    return d


def _get(d: dict, key: str, what: str):
    if key not in d:
        raise ValueError(f"{what}: missing field {key!r}")
    return d[key]


def _vec(d: dict, key: str, size: int, lo: float, hi: float, what: str, finite: bool = True) -> np.ndarray:
    v = _get(d, key, what)
    if not isinstance(v, (list, tuple, np.ndarray)) or any(isinstance(x, (bool, str, bytes)) or x is None for x in v):
        raise ValueError(f"{what}: field {key!r} is not a list of numbers")
    try:
        arr = np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{what}: field {key!r} is not numeric") from None
    if arr.shape != (size,):
        raise ValueError(f"{what}: field {key!r} has shape {arr.shape}, expected ({size},)")
    ok = np.isfinite(arr)
    if finite and not np.all(ok):
        raise ValueError(f"{what}: field {key!r} has a non-finite value")
    a = arr[ok]
    if a.size and (a.min() < lo or a.max() > hi):
        raise ValueError(f"{what}: field {key!r} out of range [{lo:g}, {hi:g}]")
    return arr


_NUMBER_TYPES = frozenset({float, int, np.float64})


def _vecs(d: dict, spec: tuple, what: str, finite: bool = True) -> dict[str, np.ndarray]:
    """Several vectors at once (key, size, lo, hi): one numpy conversion and one range check for
    all of them, so a 100 Hz frame decodes in microseconds; on failure the field is found and named."""
    flat: list = []
    for key, size, _, _ in spec:
        v = _get(d, key, what)
        if type(v) not in (list, tuple) or not set(map(type, v)) <= _NUMBER_TYPES:
            if isinstance(v, np.ndarray) and v.dtype == np.float64:
                v = v.tolist()
            else:
                raise ValueError(f"{what}: field {key!r} is not a list of numbers")
        if len(v) != size:
            raise ValueError(f"{what}: field {key!r} has shape ({len(v)},), expected ({size},)")
        flat += v
    try:
        arr = np.array(flat, dtype=np.float64)
    except OverflowError:
        arr = None
    lo, hi = _bounds(spec)
    if arr is None or not np.all((arr >= lo) & (arr <= hi)):  # NaN fails too
        for key, size, a, b in spec:  # name the field
            _vec(d, key, size, a, b, what, finite)
        if arr is None:
            raise ValueError(f"{what}: a value is out of range")
    out, i = {}, 0
    for key, size, _, _ in spec:
        out[key] = arr[i:i + size]
        i += size
    return out


_BOUNDS: dict = {}


def _bounds(spec: tuple) -> tuple[np.ndarray, np.ndarray]:
    b = _BOUNDS.get(spec)
    if b is None:
        lo = np.concatenate([np.full(size, a) for _, size, a, _ in spec])
        hi = np.concatenate([np.full(size, z) for _, size, _, z in spec])
        b = _BOUNDS[spec] = (lo, hi)
    return b


def _num(d: dict, key: str, lo: float, hi: float, what: str) -> float:
    v = _get(d, key, what)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{what}: field {key!r} is not a number")
    v = float(v)
    if not math.isfinite(v) or not lo <= v <= hi:
        raise ValueError(f"{what}: field {key!r} = {v!r} is not finite in [{lo:g}, {hi:g}]")
    return v


def _int(d: dict, key: str, lo: int, hi: int, what: str) -> int:
    v = _get(d, key, what)
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise ValueError(f"{what}: field {key!r} is not an integer in [{lo}, {hi}]")
    return int(v)


def _str(d: dict, key: str, what: str, optional: bool = False, choices: tuple | None = None, max_len: int = 200):
    v = d.get(key) if optional else _get(d, key, what)
    if v is None and optional:
        return None
    if not isinstance(v, str) or len(v) > max_len:
        raise ValueError(f"{what}: field {key!r} is not a string of at most {max_len} characters")
    if choices is not None and v not in choices:
        raise ValueError(f"{what}: field {key!r} = {v!r} is not one of {', '.join(choices)}")
    return v


def _bool(d: dict, key: str, what: str, default: bool = False) -> bool:
    v = d.get(key, default)
    if not isinstance(v, bool):
        raise ValueError(f"{what}: field {key!r} is not true or false")
    return v


def _floats(a) -> list[float]:
    return [float(x) for x in a]


ANGLE_MAX = 2 * math.pi
TIME_MAX = 1e7  # [s], about four months of frames


# ---------------------------------------------------------------------- sensor frame
@dataclass
class SensorFrame:
    """One 10 ms sensor frame. No ground truth: torso angles come from the IMU fusion."""

    frame: int
    time: float
    q: np.ndarray  # measured joint angles (after play and sensor errors, with noise) [rad]
    q_request: np.ndarray  # echo of the request the joints are executing [rad]
    stiffness: np.ndarray  # stiffness in effect [0..1] (after heat limitation)
    torque: np.ndarray  # estimated joint torque from the motor current [N m]
    temperature: np.ndarray  # [deg C]
    gyro: np.ndarray  # angular velocity in the torso frame [rad/s], 3
    accel: np.ndarray  # specific force at the IMU in the torso frame [m/s^2], 3
    torso_pitch: float  # fused IMU estimate [rad], + = leaning/lying forward
    torso_roll: float  # fused IMU estimate [rad], + = leaning/lying to the right
    fsr_left: np.ndarray  # 4 force sensors [N]: FL, FR, RL, RR
    fsr_right: np.ndarray

    VECTORS = ("q", "q_request", "stiffness", "torque", "temperature", "gyro", "accel", "fsr_left", "fsr_right")
    SIZES = {"q": N_MOTORS, "q_request": N_MOTORS, "stiffness": N_MOTORS, "torque": N_MOTORS,
             "temperature": N_MOTORS, "gyro": 3, "accel": 3, "fsr_left": 4, "fsr_right": 4}
    # what a NAO's sensors can report at all (wider than the engine's own plausibility check)
    RANGES = {"q": (-ANGLE_MAX, ANGLE_MAX), "q_request": (-ANGLE_MAX, ANGLE_MAX), "stiffness": (0.0, 1.0),
              "torque": (-100.0, 100.0), "temperature": (-50.0, 250.0), "gyro": (-100.0, 100.0),
              "accel": (-500.0, 500.0), "fsr_left": (-10.0, 500.0), "fsr_right": (-10.0, 500.0)}

    def to_dict(self) -> dict:
        d = {"frame": int(self.frame), "time": float(self.time),
             "torso_pitch": float(self.torso_pitch), "torso_roll": float(self.torso_roll)}
        for k in self.VECTORS:
            d[k] = getattr(self, k).tolist() if isinstance(getattr(self, k), np.ndarray) else _floats(getattr(self, k))
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "SensorFrame":
        """Build a frame from a decoded dict; raises ValueError naming the bad field."""
        what = "sensor frame"
        _mapping(d, what)
        for f in fields(cls):
            _get(d, f.name, what)
        kw = _vecs(d, cls.SPEC, what)
        kw["frame"] = _int(d, "frame", 0, 2**62, what)
        kw["time"] = _num(d, "time", 0.0, TIME_MAX, what)
        kw["torso_pitch"] = _num(d, "torso_pitch", -math.pi - 1e-6, math.pi + 1e-6, what)
        kw["torso_roll"] = _num(d, "torso_roll", -math.pi - 1e-6, math.pi + 1e-6, what)
        return cls(**kw)


SensorFrame.SPEC = tuple((k, SensorFrame.SIZES[k], *SensorFrame.RANGES[k]) for k in SensorFrame.VECTORS)


# ---------------------------------------------------------------------- joint request
@dataclass
class JointRequest:
    """What the controller asks of the 25 motors for the next frame.

    frame: the number of the sensor frame this request answers (-1: not an answer, e.g. the
    simulator's own hold or the controller's safe hold when frames stopped). The simulator uses
    it for lockstep and for the sensor-to-request latency."""

    angles: np.ndarray  # [rad], MOTORS order
    stiffness: np.ndarray  # [0..1]
    frame: int = -1

    SPEC = (("angles", N_MOTORS, -ANGLE_MAX, ANGLE_MAX), ("stiffness", N_MOTORS, 0.0, 1.0))

    def to_dict(self) -> dict:
        return {"frame": int(self.frame), "angles": np.asarray(self.angles, np.float64).tolist(),
                "stiffness": np.asarray(self.stiffness, np.float64).tolist()}

    @classmethod
    def from_dict(cls, d: dict) -> "JointRequest":
        what = "joint request"
        _mapping(d, what)
        v = _vecs(d, cls.SPEC, what)
        angles, stiffness = v["angles"], v["stiffness"]
        frame = _int(d, "frame", -1, 2**62, what) if "frame" in d else -1
        return cls(angles, stiffness, frame)


# ---------------------------------------------------------------------- status
@dataclass
class Status:
    """What the controller is doing; published for monitors (never used to judge success).
    The engine returns a fresh copy every frame, so a consumer may keep it."""

    state: str = "starting"
    motion: str | None = None
    keyframe: int | None = None
    keyframe_name: str | None = None
    waiting_for: str | None = None
    attempt: int = 0
    last_abort: str | None = None
    situation: str | None = None
    frame_errors: int = 0
    stale_frames: int = 0  # duplicated or out-of-order frame numbers, answered with the last request
    lost_frames: int = 0  # frame numbers skipped over
    frame: int = -1  # the sensor frame this status belongs to
    time: float = 0.0  # that frame's time [s]
    # diagnostics for figure 6.1 (None while not balancing)
    com_foot: tuple[float, float] | None = None  # the measured CoM_foot [mm]
    setpoint: tuple[float, float] | None = None  # the balancer's setpoint [mm]
    balance_out: tuple[float, float] | None = None  # the balancer's output [deg] (pitch, roll)
    hip_comp: float = 0.0  # compensation added to LHipPitch's target [deg]

    def to_dict(self) -> dict:
        d = dict(self.__dict__)
        for k in ("com_foot", "setpoint", "balance_out"):
            v = d[k]
            d[k] = None if v is None or not all(math.isfinite(x) for x in v) else [float(x) for x in v]
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "Status":
        what = "status"
        _mapping(d, what)
        kw = {"state": _str(d, "state", what, choices=STATES)}
        for k in ("motion", "keyframe_name", "waiting_for", "last_abort", "situation"):
            kw[k] = _str(d, k, what, optional=True)
        kw["keyframe"] = None if d.get("keyframe") is None else _int(d, "keyframe", 0, 10_000, what)
        for k in ("attempt", "frame_errors", "stale_frames", "lost_frames"):
            kw[k] = _int(d, k, 0, 2**62, what)
        kw["frame"] = _int(d, "frame", -1, 2**62, what) if "frame" in d else -1
        kw["time"] = _num(d, "time", 0.0, TIME_MAX, what) if "time" in d else 0.0
        for k in ("com_foot", "setpoint", "balance_out"):
            kw[k] = None if d.get(k) is None else tuple(_vec(d, k, 2, -1e4, 1e4, what))
        kw["hip_comp"] = _num(d, "hip_comp", -180.0, 180.0, what) if "hip_comp" in d else 0.0
        return cls(**kw)


# ---------------------------------------------------------------------- ground truth
@dataclass
class GroundTruth:
    """What only the simulator knows; for the supervisor and evaluation, never for the controller."""

    time: float
    torso_position: np.ndarray  # torso frame origin in the world [m]; z is height above the floor
    torso_quaternion: np.ndarray  # (x, y, z, w), world from torso
    torso_pitch: float  # [rad], relative to true vertical (gravity), same convention as SensorFrame
    torso_roll: float
    com: np.ndarray  # whole-body centre of mass in the world [m]
    contact_links: tuple[str, ...] = field(default_factory=tuple)  # robot links touching the ground
    torso_angular_velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))  # world frame [rad/s]
    frame: int = -1  # the sensor frame this truth belongs to
    com_foot: tuple[float, float] | None = None  # the true CoM_foot [mm] (figure 6.1), when asked for
    disturbed: bool = False  # a push acts on the robot this frame (the attempt rule allows a third attempt)

    def to_dict(self) -> dict:
        return {"frame": int(self.frame), "time": float(self.time), "torso_position": _floats(self.torso_position),
                "torso_quaternion": _floats(self.torso_quaternion),
                "torso_pitch": float(self.torso_pitch), "torso_roll": float(self.torso_roll),
                "com": _floats(self.com), "contact_links": list(self.contact_links),
                "torso_angular_velocity": _floats(self.torso_angular_velocity),
                "com_foot": None if self.com_foot is None else _floats(self.com_foot),
                "disturbed": bool(self.disturbed)}

    @classmethod
    def from_dict(cls, d: dict) -> "GroundTruth":
        what = "ground truth"
        _mapping(d, what)
        links = _get(d, "contact_links", what)
        if not isinstance(links, (list, tuple)) or len(links) > 64 or not all(isinstance(x, str) and len(x) < 64 for x in links):
            raise ValueError(f"{what}: field 'contact_links' is not a list of link names")
        return cls(time=_num(d, "time", 0.0, TIME_MAX, what),
                   torso_position=_vec(d, "torso_position", 3, -1e4, 1e4, what),
                   torso_quaternion=_vec(d, "torso_quaternion", 4, -1.0 - 1e-6, 1.0 + 1e-6, what),
                   torso_pitch=_num(d, "torso_pitch", -math.pi - 1e-6, math.pi + 1e-6, what),
                   torso_roll=_num(d, "torso_roll", -math.pi - 1e-6, math.pi + 1e-6, what),
                   com=_vec(d, "com", 3, -1e4, 1e4, what, finite=False), contact_links=tuple(links),
                   torso_angular_velocity=_vec(d, "torso_angular_velocity", 3, -1e3, 1e3, what),
                   frame=_int(d, "frame", -1, 2**62, what) if "frame" in d else -1,
                   com_foot=None if d.get("com_foot") is None else tuple(_vec(d, "com_foot", 2, -1e5, 1e5, what)),
                   disturbed=_bool(d, "disturbed", what))


# ---------------------------------------------------------------------- supervisor
EVENT_KINDS = ("fall", "fall_imu", "started", "attempt", "stood", "penalty", "returned", "controller_lost",
               "controller_back", "disturbed")


@dataclass
class SupervisorEvent:
    """One decision of the supervisor about one robot."""

    robot: str
    time: float  # the robot's simulated time [s]
    kind: str  # EVENT_KINDS
    detail: str = ""
    penalty_s: float = 0.0  # for 'penalty'

    def to_dict(self) -> dict:
        return {"robot": self.robot, "time": float(self.time), "kind": self.kind, "detail": self.detail,
                "penalty_s": float(self.penalty_s)}

    @classmethod
    def from_dict(cls, d: dict) -> "SupervisorEvent":
        what = "supervisor event"
        _mapping(d, what)
        return cls(robot=_str(d, "robot", what, max_len=64), time=_num(d, "time", 0.0, TIME_MAX, what),
                   kind=_str(d, "kind", what, choices=EVENT_KINDS), detail=_str(d, "detail", what, max_len=500),
                   penalty_s=_num(d, "penalty_s", 0.0, 3600.0, what))


ROBOT_STATES = ("playing", "fallen", "getting_up", "penalized")


@dataclass
class RobotReferee:
    state: str = "playing"  # ROBOT_STATES
    penalized_until: float | None = None  # the robot's time [s]
    falls: int = 0
    penalties: int = 0

    def to_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass
class RefereeState:
    """The game controller's view: every robot's state under the rules in force."""

    time: float
    rules: str
    robots: dict[str, RobotReferee] = field(default_factory=dict)
    team_penalties: int = 0

    def to_dict(self) -> dict:
        return {"time": float(self.time), "rules": self.rules, "team_penalties": int(self.team_penalties),
                "robots": {k: v.to_dict() for k, v in self.robots.items()}}

    @classmethod
    def from_dict(cls, d: dict) -> "RefereeState":
        what = "referee state"
        _mapping(d, what)
        robots = _get(d, "robots", what)
        if not isinstance(robots, dict) or len(robots) > 256:
            raise ValueError(f"{what}: field 'robots' is not a mapping of at most 256 robots")
        out = {}
        for name, r in robots.items():
            w = f"{what}: robot {name!r}"
            if not isinstance(name, str):
                raise ValueError(f"{what}: a robot name is not a string")
            _mapping(r, w)
            until = r.get("penalized_until")
            out[name] = RobotReferee(state=_str(r, "state", w, choices=ROBOT_STATES),
                                     penalized_until=None if until is None else _num(r, "penalized_until", 0.0, TIME_MAX, w),
                                     falls=_int(r, "falls", 0, 2**31, w), penalties=_int(r, "penalties", 0, 2**31, w))
        return cls(time=_num(d, "time", 0.0, TIME_MAX, what), rules=_str(d, "rules", what, max_len=32),
                   robots=out, team_penalties=_int(d, "team_penalties", 0, 2**31, what))


MESSAGES = {"sensor_frame": SensorFrame, "joint_request": JointRequest, "getup_status": Status,
            "ground_truth": GroundTruth, "supervisor_event": SupervisorEvent, "referee_state": RefereeState}
