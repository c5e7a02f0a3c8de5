"""Conditions over the robot's state, checked before a keyframe (optional blocks) or after it (waits).

A condition is a tree: `{all: [...]}`, `{any: [...]}`, or a leaf `{var: NAME, min: x, max: y,
not: false}` that holds when min <= value <= max (either bound may be left out). Variables
(units as written in motion files: degrees, degrees per second, seconds):

| var | value |
|---|---|
| torso_pitch, torso_roll | fused IMU angles [deg] |
| pitch_rate, roll_rate | their rate of change [deg/s], from the gyro |
| joint_angle | measured angle of `joint` [deg] |
| joint_error | request `frames` frames ago (default 3) minus measured, of `joint` [deg] |
| abs_joint_error | its absolute value |
| arm_error_left, arm_error_right | the largest absolute error over the shoulder and elbow joints of that arm [deg] |
| sitting | 1 if the robot sits (upright-ish torso, knees bent, weight on the feet), else 0 |
| time_waited | how long the current wait has lasted [s] |
| attempt | the get-up attempt number (1 = first) |
| played | 1 if this motion has played the keyframe named `keyframe` (in this attempt), else 0 |

For waits, `distance()` says how far the state is from satisfying a condition (0 = holds); the
wait is cancelled when that distance keeps growing (MISSION 3.5).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .joints import INDEX

VARIABLES = ("torso_pitch", "torso_roll", "pitch_rate", "roll_rate", "joint_angle", "joint_error", "abs_joint_error",
             "arm_error_left", "arm_error_right", "sitting", "time_waited", "attempt", "played")
ARM_JOINTS = {"left": ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll"),
              "right": ("RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll")}
DEFAULT_ERROR_FRAMES = 3


class ConditionError(ValueError):
    """A malformed condition; the message names the offending field (path filled in by the loader)."""


@dataclass(frozen=True)
class Leaf:
    var: str
    lo: float = -math.inf
    hi: float = math.inf
    negate: bool = False
    joint: str | None = None
    frames: int = DEFAULT_ERROR_FRAMES
    keyframe: str | None = None  # `played` only: the keyframe's name


@dataclass(frozen=True)
class All:
    items: tuple = field(default_factory=tuple)


@dataclass(frozen=True)
class Any_:
    items: tuple = field(default_factory=tuple)


Condition = Leaf | All | Any_


class Observation:
    """What conditions can see in one frame. The engine fills it; tests can build it directly."""

    def __init__(self, torso_pitch: float = 0.0, torso_roll: float = 0.0, pitch_rate: float = 0.0,
                 roll_rate: float = 0.0, errors: dict[int, "object"] | None = None, sitting: bool = False,
                 time_waited: float = 0.0, attempt: int = 1, angles=None, history=None,
                 played: frozenset[str] | set[str] = frozenset()) -> None:
        self.torso_pitch = torso_pitch  # all in degrees / deg/s / s
        self.torso_roll = torso_roll
        self.pitch_rate = pitch_rate
        self.roll_rate = roll_rate
        self.errors = errors or {}  # frames back -> MOTORS-ordered error vector [deg] (given directly) ...
        self.history = history  # ... or computed on demand from past requests [rad] and `angles`
        self.sitting = sitting
        self.time_waited = time_waited
        self.attempt = attempt
        self.angles = angles  # measured joint angles [deg], MOTORS order
        self.played = played  # names of the keyframes this motion has started (the player fills it)

    def error(self, joint: str, frames: int) -> float:
        """Request `frames` frames ago minus measured [deg]; 0 until that much history exists."""
        vec = self.errors.get(frames)
        if vec is not None:
            return float(vec[INDEX[joint]])
        k = max(frames, 1)
        if self.history is None or self.angles is None or len(self.history) < k:
            return 0.0
        i = INDEX[joint]
        return math.degrees(float(self.history[-k][i])) - float(self.angles[i])

    def value(self, leaf: Leaf) -> float:
        v = leaf.var
        if v in ("torso_pitch", "torso_roll", "pitch_rate", "roll_rate", "time_waited"):
            return float(getattr(self, v))
        if v == "attempt":
            return float(self.attempt)
        if v == "sitting":
            return 1.0 if self.sitting else 0.0
        if v == "played":
            return 1.0 if leaf.keyframe in self.played else 0.0
        if v == "joint_angle":
            return 0.0 if self.angles is None else float(self.angles[INDEX[leaf.joint]])
        if v == "joint_error":
            return self.error(leaf.joint, leaf.frames)
        if v == "abs_joint_error":
            return abs(self.error(leaf.joint, leaf.frames))
        if v in ("arm_error_left", "arm_error_right"):
            side = v.rsplit("_", 1)[1]
            return max(abs(self.error(j, leaf.frames)) for j in ARM_JOINTS[side])
        raise KeyError(v)  # unreachable: parse() rejects unknown variables


def holds(c: Condition, obs: Observation) -> bool:
    if isinstance(c, All):
        return all(holds(x, obs) for x in c.items)
    if isinstance(c, Any_):
        return any(holds(x, obs) for x in c.items)
    x = obs.value(c)
    inside = c.lo <= x <= c.hi
    return inside != c.negate


def distance(c: Condition, obs: Observation) -> float:
    """How far from holding (0 when it holds): for a leaf the gap to the nearer bound."""
    if isinstance(c, All):
        return sum(distance(x, obs) for x in c.items)
    if isinstance(c, Any_):
        return min((distance(x, obs) for x in c.items), default=0.0)
    if holds(c, obs):
        return 0.0
    x = obs.value(c)
    if c.negate:  # must leave [lo, hi]: distance to the nearer edge
        return min(abs(x - c.lo), abs(c.hi - x))
    return max(c.lo - x, x - c.hi, 0.0)


def mirror(c: Condition) -> Condition:
    """The same condition for the left/right mirrored motion."""
    if isinstance(c, All):
        return All(tuple(mirror(x) for x in c.items))
    if isinstance(c, Any_):
        return Any_(tuple(mirror(x) for x in c.items))
    var, lo, hi, joint = c.var, c.lo, c.hi, c.joint
    if var in ("torso_roll", "roll_rate"):
        lo, hi = -hi, -lo
    if var == "arm_error_left":
        var = "arm_error_right"
    elif var == "arm_error_right":
        var = "arm_error_left"
    if joint is not None:
        from .joints import MIRROR_SIGN, mirror_name

        sign = MIRROR_SIGN[joint]
        joint = mirror_name(joint)
        if var in ("joint_error", "joint_angle") and sign < 0:
            lo, hi = -hi, -lo
    return Leaf(var, lo, hi, c.negate, joint, c.frames, c.keyframe)  # keyframe names are not mirrored


def parse(d) -> Condition:
    """Build a condition from its motion-file form; raises ConditionError naming the field."""
    if not isinstance(d, dict) or not all(isinstance(k, str) for k in d):
        raise ConditionError("condition: expected a mapping with string keys")
    keys = set(d)
    if keys & {"all", "any"}:
        if len(keys) != 1:
            raise ConditionError(f"condition: 'all'/'any' must stand alone, found {sorted(keys)}")
        k = next(iter(keys))
        items = d[k]
        if not isinstance(items, list) or not items:
            raise ConditionError(f"condition.{k}: expected a non-empty list")
        parsed = []
        for i, x in enumerate(items):
            try:
                parsed.append(parse(x))
            except ConditionError as e:
                raise ConditionError(f"{k}[{i}].{e}") from None
        return All(tuple(parsed)) if k == "all" else Any_(tuple(parsed))
    allowed = {"var", "min", "max", "not", "joint", "frames", "keyframe"}
    unknown = keys - allowed
    if unknown:
        raise ConditionError(f"condition: unknown key {sorted(unknown)[0]!r}")
    var = d.get("var")
    if not isinstance(var, str) or var not in VARIABLES:
        raise ConditionError(f"condition.var: unknown variable {var!r} (one of {', '.join(VARIABLES)})")
    lo = d.get("min", -math.inf)
    hi = d.get("max", math.inf)
    for name, v in (("min", lo), ("max", hi)):
        if not isinstance(v, (int, float)) or isinstance(v, bool) or math.isnan(v):
            raise ConditionError(f"condition.{name}: expected a number, got {v!r}")
    if "min" not in d and "max" not in d:
        raise ConditionError("condition: needs 'min' and/or 'max'")
    if lo > hi:
        raise ConditionError(f"condition: min {lo} > max {hi}")
    negate = d.get("not", False)
    if not isinstance(negate, bool):
        raise ConditionError("condition.not: expected true or false")
    joint = d.get("joint")
    if var in ("joint_angle", "joint_error", "abs_joint_error"):
        if not isinstance(joint, str) or joint not in INDEX:
            raise ConditionError(f"condition.joint: unknown joint {joint!r}")
    elif joint is not None:
        raise ConditionError(f"condition.joint: not used by {var!r}")
    frames = d.get("frames", DEFAULT_ERROR_FRAMES)
    if not isinstance(frames, int) or isinstance(frames, bool) or not 0 <= frames <= 10:
        raise ConditionError("condition.frames: expected an integer 0..10")
    keyframe = d.get("keyframe")
    if var == "played":
        if not isinstance(keyframe, str) or not keyframe:
            raise ConditionError(f"condition.keyframe: expected a keyframe name, got {keyframe!r}")
    elif keyframe is not None:
        raise ConditionError(f"condition.keyframe: not used by {var!r}")
    return Leaf(var, float(lo), float(hi), negate, joint, frames, keyframe)


def keyframe_names(c: Condition) -> set[str]:
    """The keyframe names a condition's `played` leaves refer to (the loader checks they exist)."""
    if isinstance(c, (All, Any_)):
        return set().union(*(keyframe_names(x) for x in c.items))
    return {c.keyframe} if c.keyframe is not None else set()


def to_dict(c: Condition) -> dict:
    if isinstance(c, All):
        return {"all": [to_dict(x) for x in c.items]}
    if isinstance(c, Any_):
        return {"any": [to_dict(x) for x in c.items]}
    d: dict = {"var": c.var}
    if c.lo != -math.inf:
        d["min"] = c.lo
    if c.hi != math.inf:
        d["max"] = c.hi
    if c.negate:
        d["not"] = True
    if c.joint:
        d["joint"] = c.joint
    if c.frames != DEFAULT_ERROR_FRAMES:
        d["frames"] = c.frames
    if c.keyframe is not None:
        d["keyframe"] = c.keyframe
    return d


SCHEMA = {
    "$id": "condition",
    "oneOf": [
        {"type": "object", "additionalProperties": False, "required": ["all"],
         "properties": {"all": {"type": "array", "minItems": 1, "items": {"$ref": "#/definitions/condition"}}}},
        {"type": "object", "additionalProperties": False, "required": ["any"],
         "properties": {"any": {"type": "array", "minItems": 1, "items": {"$ref": "#/definitions/condition"}}}},
        {"type": "object", "additionalProperties": False, "required": ["var"],
         "properties": {"var": {"enum": list(VARIABLES)}, "min": {"type": "number"}, "max": {"type": "number"},
                        "not": {"type": "boolean"}, "joint": {"type": "string"},
                        "frames": {"type": "integer", "minimum": 0, "maximum": 10},
                        "keyframe": {"type": "string", "description": "played: the keyframe's name"}}},
    ],
}
