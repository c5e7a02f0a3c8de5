"""Keyframe motions: the data model, its validation, mirroring and the JSON Schema for editors.

A motion file (motions/*.yaml, read by the shell, handed here as a dict) holds one motion:

    name: back                      # unique
    description: ...
    source: where the numbers come from
    next: from_split                # optional follow-up motion
    mirror: alternate               # none | alternate (every other attempt runs left/right mirrored)
    stiffness: {head: 0.2, arms: 0.6, legs: 0.9}   # at motion start; limbs, 'arms', 'legs' or joints
    abort: {pitch: [-120, 120], roll: [-60, 60]}    # bounds at motion start [deg]
    keyframes:
      - name: sit_up                # a keyframe ...
        duration: 0.3               # [s], at least one 10 ms frame
        head: [yaw, pitch]          # targets [deg]; null = hold the joint's request at the keyframe's
                                    # start (the previous target and its compensation offset)
        left_arm: [6 values]  right_arm: [6]  left_leg: [6]  right_leg: [6]
        joints: {LHipPitch: -40}    # single targets (override the limb lists)
        off: [RShoulderPitch]       # these joints get stiffness 0 for this keyframe
        stiffness: {left_arm: 1.0}  # changes that persist for the rest of the motion
        abort: {pitch: [-80, 50], roll: [-50, 50]}  # bounds at the end of this keyframe
        wait: {until: CONDITION, max: 1.0, cancel: 8}  # wait after it (cancel: null = never)
        balance:                    # the balancer in this keyframe (balancer.py)
          setpoint_mm: [x, y]       # CoM_foot setpoint at the keyframe's end
          pitch: {p: 1, d: 2, p_boost_max: 1, d_boost_max: 0, positive: [phi, theta, psi],
                  negative: [phi, theta, psi], joints: {LAnklePitch: 1.0, ...}}
          roll: {...}               # the same for CoM_foot y
        compensation:               # joint compensation (compensation.py)
          - {joint: LHipYawPitch, min: 1, max: 10, targets: {LHipPitch: 1.0}, predict: false}
      - if: CONDITION               # ... or an optional block, decided once, before it runs
        then: [keyframes...]
        elif: [{if: CONDITION, then: [...]}, ...]
        else: [keyframes...]
      - include: {motion: front_fast, from: ArmPushing_3, to: Stand_11}
                                    # ... or another motion's top-level items, from the keyframe
                                    # named `from` through `to` (default: its last item), spliced
                                    # in as if written here (resolve_includes, before parsing)

Leg lists are [HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll]; arm lists
[ShoulderPitch, ShoulderRoll, ElbowYaw, ElbowRoll, WristYaw, Hand]. The right leg's HipYawPitch
is the left one's motor: it must be null or equal to the left value. Conditions: see conditions.py.
"""
from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass, replace

import numpy as np

from . import conditions as C
from .balancer import Axis, Balance, Boost
from .compensation import Entry
from .joints import ARMS, INDEX, LEGS, LIMBS, MOTORS, N_MOTORS, mirror_motor, mirror_vector
from .limits import JointLimits

FRAME = 0.01
ARM_ORDER = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw", "Hand")
LEG_ORDER = ("HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")
LIMB_LISTS = {"head": ("HeadYaw", "HeadPitch"),
              "left_arm": tuple("L" + j for j in ARM_ORDER), "right_arm": tuple("R" + j for j in ARM_ORDER),
              "left_leg": tuple("L" + j for j in LEG_ORDER), "right_leg": tuple("R" + j for j in LEG_ORDER)}
STIFFNESS_GROUPS = {**LIMBS, "arms": ARMS, "legs": LEGS, "all": tuple(MOTORS)}
SIDED_MOTORS = tuple(j for j in MOTORS if mirror_motor(j) != j)  # the motors a mirror moves to the other side

MOTION_FIELDS = {  # field -> (JSON Schema, description); the validator and the schema both use these
    "name": ({"type": "string", "pattern": "^[a-z][a-z0-9_]*$"}, "unique motion name"),
    "description": ({"type": "string"}, "what the motion is for"),
    "source": ({"type": "string"}, "where its numbers come from"),
    "next": ({"type": ["string", "null"]}, "motion that follows"),
    "mirror": ({"enum": ["none", "alternate"]}, "alternate: every other attempt runs mirrored"),
    "spare_when_hot": ({"enum": list(SIDED_MOTORS)}, "a left/right joint the motion leans on: the first attempt "
                       "runs mirrored when it is derated-hot and clearly hotter than its mirror joint"),
    "stiffness": ({"$ref": "#/definitions/stiffness"}, "stiffness at motion start"),
    "abort": ({"$ref": "#/definitions/bounds"}, "torso bounds at motion start [deg]"),
    "keyframes": ({"type": "array", "minItems": 1, "items": {"$ref": "#/definitions/item"}}, "keyframes and blocks"),
}
MOTION_REQUIRED = ("name", "keyframes")
KEYFRAME_FIELDS = {
    "name": ({"type": "string"}, "label shown in status and reports"),
    "duration": ({"type": "number", "minimum": FRAME}, "seconds, at least one 10 ms frame"),
    **{k: ({"type": "array", "minItems": len(v), "maxItems": len(v), "items": {"type": ["number", "null"]}},
           f"targets [deg] for {', '.join(v)}; null = hold the request at the keyframe's start") for k, v in LIMB_LISTS.items()},
    "joints": ({"type": "object", "additionalProperties": {"type": "number"}}, "single joint targets [deg]"),
    "off": ({"type": "array", "items": {"type": "string"}}, "joints without stiffness during this keyframe"),
    "stiffness": ({"$ref": "#/definitions/stiffness"}, "stiffness changes that persist"),
    "abort": ({"$ref": "#/definitions/bounds"}, "torso bounds at the end of this keyframe [deg]"),
    "wait": ({"type": "object", "additionalProperties": False, "required": ["until"],
              "properties": {"until": {"$ref": "#/definitions/condition"}, "max": {"type": "number", "minimum": 0},
                             "cancel": {"type": ["integer", "null"], "minimum": 1}}},
             "wait after the keyframe until the condition holds"),
    "balance": ({"$ref": "#/definitions/balance"}, "the balancer's setpoint, gains and joints (balancer.py)"),
    "compensation": ({"type": "array", "items": {"$ref": "#/definitions/compensation"}},
                     "joint compensation entries (compensation.py)"),
}
KEYFRAME_REQUIRED = ("duration",)
DEFAULT_WAIT_MAX = 1.0
DEFAULT_WAIT_CANCEL = 8


class MotionError(ValueError):
    """A motion file problem; the message names file, motion, keyframe index and field. It is always
    one line: a control character that a corrupted file put into a key or a name is shown escaped
    (found by tests/test_motion_fuzz.py: a joint key "\\n" broke the line)."""

    def __init__(self, message: str) -> None:
        super().__init__("".join(c if c.isprintable() else repr(c)[1:-1] for c in str(message)))


@dataclass(frozen=True)
class Bounds:
    pitch: tuple[float, float]  # [rad]
    roll: tuple[float, float]

    def mirrored(self) -> "Bounds":
        return Bounds(self.pitch, (-self.roll[1], -self.roll[0]))


@dataclass(frozen=True)
class Wait:
    until: C.Condition
    max_s: float = DEFAULT_WAIT_MAX
    cancel_after: int | None = DEFAULT_WAIT_CANCEL  # grow-counter threshold; None = never cancel


@dataclass(frozen=True)
class Keyframe:
    name: str
    index: int  # position in the file, depth first (for status and reports)
    duration: float
    targets: np.ndarray  # [rad], NaN = keep
    off: np.ndarray  # bool, stiffness 0 during this keyframe
    stiffness: np.ndarray  # persisting changes, NaN = unchanged
    abort: Bounds | None = None
    wait: Wait | None = None
    balance: Balance | None = None
    compensation: tuple[Entry, ...] = ()

    @property
    def frames(self) -> int:
        return max(1, int(round(self.duration / FRAME)))


@dataclass(frozen=True)
class Branch:
    condition: C.Condition | None  # None = else
    items: tuple


@dataclass(frozen=True)
class Block:
    index: int
    branches: tuple[Branch, ...]


@dataclass(frozen=True)
class Motion:
    name: str
    items: tuple
    stiffness: np.ndarray
    abort: Bounds
    next: str | None = None
    mirror: str = "none"
    spare_when_hot: str | None = None  # see selection.spare_side
    description: str = ""
    source: str = ""
    mirrored: bool = False

    def keyframes(self):
        """All keyframes in file order (every branch)."""
        def walk(items):
            for it in items:
                if isinstance(it, Keyframe):
                    yield it
                else:
                    for br in it.branches:
                        yield from walk(br.items)
        return list(walk(self.items))


DEFAULT_BOUNDS = Bounds((math.radians(-180), math.radians(180)), (math.radians(-90), math.radians(90)))


# ------------------------------------------------------------------------------------ parsing
class _Ctx:
    def __init__(self, source: str, motion: str = "?") -> None:
        self.source = source
        self.motion = motion
        self.counter = 0

    def err(self, where: str, msg: str) -> MotionError:
        return MotionError(f"{self.source}: motion {self.motion}: {where}: {msg}")


def _number(v, ctx: _Ctx, where: str) -> float:
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
        raise ctx.err(where, f"expected a number, got {v!r}")
    return float(v)


def _stiffness(d, ctx: _Ctx, where: str) -> np.ndarray:
    out = np.full(N_MOTORS, np.nan)
    if not isinstance(d, dict):
        raise ctx.err(where, "expected a mapping of limb or joint -> stiffness 0..1")
    if not all(isinstance(k, str) for k in d):
        raise ctx.err(where, "limb and joint names must be strings")
    for key in sorted(d, key=lambda k: (k not in STIFFNESS_GROUPS, k)):  # groups first, joints override
        v = _number(d[key], ctx, f"{where}.{key}")
        if not 0.0 <= v <= 1.0:
            raise ctx.err(f"{where}.{key}", f"stiffness {v} outside 0..1")
        if key in STIFFNESS_GROUPS:
            for j in STIFFNESS_GROUPS[key]:
                out[INDEX[j]] = v
        elif key in INDEX:
            out[INDEX[key]] = v
        else:
            raise ctx.err(f"{where}.{key}", f"unknown limb or joint {key!r}")
    return out


def _bounds(d, ctx: _Ctx, where: str) -> Bounds:
    if not isinstance(d, dict) or not d or not all(isinstance(x, str) for x in d) or set(d) - {"pitch", "roll"}:
        raise ctx.err(where, "expected {pitch: [min, max], roll: [min, max]}")
    vals = {}
    for k in ("pitch", "roll"):
        v = d.get(k, [-180 if k == "pitch" else -90, 180 if k == "pitch" else 90])
        if not isinstance(v, list) or len(v) != 2:
            raise ctx.err(f"{where}.{k}", "expected [min, max] in degrees")
        lo, hi = (_number(x, ctx, f"{where}.{k}") for x in v)
        if lo >= hi:
            raise ctx.err(f"{where}.{k}", f"min {lo} >= max {hi}")
        vals[k] = (math.radians(lo), math.radians(hi))
    return Bounds(vals["pitch"], vals["roll"])


def _condition(d, ctx: _Ctx, where: str) -> C.Condition:
    try:
        return C.parse(d)
    except C.ConditionError as e:
        raise ctx.err(where, str(e)) from None


_BOOST = {"type": "array", "minItems": 3, "maxItems": 3, "items": {"type": "number"},
          "description": "[phi mm, theta, psi]: boost = min((|e|/|phi|)^theta, psi); phi 0 = off"}
_AXIS_FIELDS = {"p": {"type": "number", "minimum": 0}, "d": {"type": "number", "minimum": 0},
                "p_boost_max": {"type": "number", "minimum": 0}, "d_boost_max": {"type": "number", "minimum": 0},
                "positive": _BOOST, "negative": _BOOST,
                "joints": {"type": "object", "additionalProperties": {"type": "number"}}}
_ENTRY_FIELDS = {"joint": {"type": "string"}, "min": {"type": "number"}, "max": {"type": "number"},
                 "targets": {"type": "object", "additionalProperties": {"type": "number"}},
                 "predict": {"type": "boolean"}}


def _joint_factors(d, ctx: _Ctx, where: str) -> tuple[tuple[str, float], ...]:
    if not isinstance(d, dict):
        raise ctx.err(where, "expected a mapping of joint -> factor")
    out = []
    for j, f in d.items():
        if not isinstance(j, str) or j not in INDEX:
            raise ctx.err(f"{where}.{j}", f"unknown joint {j!r}")
        if j == "RHipYawPitch":
            raise ctx.err(f"{where}.{j}", "use LHipYawPitch (one motor)")
        out.append((j, _number(f, ctx, f"{where}.{j}")))
    return tuple(out)


def _fields(d, allowed, ctx: _Ctx, where: str, what: str) -> dict:
    if not isinstance(d, dict) or not all(isinstance(k, str) for k in d):
        raise ctx.err(where, f"expected {what}")
    unknown = set(d) - set(allowed)
    if unknown:
        raise ctx.err(f"{where}.{sorted(unknown)[0]}", f"unknown field (expected {', '.join(allowed)})")
    return d


def _boost(v, ctx: _Ctx, where: str) -> Boost:
    if not isinstance(v, list) or len(v) != 3:
        raise ctx.err(where, "expected [phi mm, theta, psi]")
    phi, theta, psi = (_number(x, ctx, where) for x in v)
    if theta < 0 or psi < 0:
        raise ctx.err(where, "theta and psi must be >= 0")
    return Boost(phi, theta, psi)


def _axis(d, ctx: _Ctx, where: str) -> Axis:
    d = _fields(d, _AXIS_FIELDS, ctx, where, "{p, d, p_boost_max, d_boost_max, positive, negative, joints}")
    kw = {}
    for k in ("p", "d", "p_boost_max", "d_boost_max"):
        if k in d:
            kw[k] = _number(d[k], ctx, f"{where}.{k}")
            if kw[k] < 0:
                raise ctx.err(f"{where}.{k}", "must be >= 0")
    for k in ("positive", "negative"):
        if k in d:
            kw[k] = _boost(d[k], ctx, f"{where}.{k}")
    kw["joints"] = _joint_factors(d.get("joints", {}), ctx, f"{where}.joints")
    return Axis(**kw)


def _balance(d, ctx: _Ctx, where: str) -> Balance:
    d = _fields(d, ("setpoint_mm", "pitch", "roll"), ctx, where, "{setpoint_mm: [x, y], pitch: {...}, roll: {...}}")
    sp = d.get("setpoint_mm")
    if not isinstance(sp, list) or len(sp) != 2:
        raise ctx.err(f"{where}.setpoint_mm", "expected [x, y] in mm")
    x, y = (_number(v, ctx, f"{where}.setpoint_mm") for v in sp)
    if abs(x) > 300 or abs(y) > 300:
        raise ctx.err(f"{where}.setpoint_mm", f"[{x}, {y}] mm is not inside a NAO's reach (|x|, |y| <= 300)")
    return Balance((x, y), _axis(d.get("pitch", {}), ctx, f"{where}.pitch"), _axis(d.get("roll", {}), ctx, f"{where}.roll"))


def _compensation(lst, ctx: _Ctx, where: str) -> tuple[Entry, ...]:
    if not isinstance(lst, list):
        raise ctx.err(where, "expected a list of {joint, min, max, targets, predict}")
    out = []
    for k, d in enumerate(lst):
        w = f"{where}[{k}]"
        d = _fields(d, _ENTRY_FIELDS, ctx, w, "{joint, min, max, targets, predict}")
        for f in ("joint", "max", "targets"):
            if f not in d:
                raise ctx.err(w, f"missing field {f!r}")
        j = d["joint"]
        if not isinstance(j, str) or j not in INDEX:
            raise ctx.err(f"{w}.joint", f"unknown joint {j!r}")
        if j == "RHipYawPitch":
            raise ctx.err(f"{w}.joint", "use LHipYawPitch (one motor)")
        lo = _number(d.get("min", 0.0), ctx, f"{w}.min")
        hi = _number(d["max"], ctx, f"{w}.max")
        if not (0 <= lo < hi or hi < lo <= 0):
            raise ctx.err(w, f"expected min and max of one sign with |min| < |max| [deg], got min {lo}, max {hi}")
        targets = _joint_factors(d["targets"], ctx, f"{w}.targets")
        if not targets:
            raise ctx.err(f"{w}.targets", "expected at least one joint")
        if any(t == j for t, _ in targets):
            raise ctx.err(f"{w}.targets", f"{j} cannot compensate itself")
        predict = d.get("predict", False)
        if not isinstance(predict, bool):
            raise ctx.err(f"{w}.predict", "expected true or false")
        out.append(Entry(j, lo, hi, targets, predict))
    return tuple(out)


def _keyframe(d: dict, ctx: _Ctx, where: str, limits: JointLimits | None) -> Keyframe:
    index = ctx.counter
    ctx.counter += 1
    where = f"keyframe {index}" + (f" ({d['name']})" if isinstance(d.get("name"), str) else "")
    if not all(isinstance(k, str) for k in d):
        raise ctx.err(where, "field names must be strings")
    unknown = set(d) - set(KEYFRAME_FIELDS)
    if unknown:
        raise ctx.err(where, f"unknown field {sorted(unknown)[0]!r}")
    for f in KEYFRAME_REQUIRED:
        if f not in d:
            raise ctx.err(where, f"missing field {f!r}")
    duration = _number(d["duration"], ctx, f"{where}.duration")
    if duration < FRAME - 1e-9:
        raise ctx.err(f"{where}.duration", f"{duration} s is shorter than one 10 ms frame")
    targets = np.full(N_MOTORS, np.nan)
    for limb, names in LIMB_LISTS.items():
        if limb not in d:
            continue
        vals = d[limb]
        if not isinstance(vals, list) or len(vals) != len(names):
            raise ctx.err(f"{where}.{limb}", f"expected a list of {len(names)} angles (null = keep)")
        for j, v in zip(names, vals):
            if v is None:
                continue
            a = math.radians(_number(v, ctx, f"{where}.{limb}.{j}"))
            if j == "RHipYawPitch":
                left = targets[INDEX["LHipYawPitch"]]
                if not (math.isnan(left) or abs(left - a) < 1e-6):
                    raise ctx.err(f"{where}.{limb}.RHipYawPitch",
                                  "must equal LHipYawPitch (one motor) or be null")
                continue
            targets[INDEX[j]] = a
    joints = d.get("joints") or {}
    if not isinstance(joints, dict):
        raise ctx.err(f"{where}.joints", "expected a mapping of joint -> angle [deg]")
    for j, v in joints.items():
        if not isinstance(j, str) or j not in INDEX or j == "RHipYawPitch":
            raise ctx.err(f"{where}.joints.{j}", f"unknown joint {j!r}" if j not in INDEX else "use LHipYawPitch (one motor)")
        targets[INDEX[j]] = math.radians(_number(v, ctx, f"{where}.joints.{j}"))
    if limits is not None:
        for i in np.flatnonzero(~np.isnan(targets)):
            if not limits.contains(i, targets[i], tol=math.radians(0.01)):
                raise ctx.err(f"{where}.{MOTORS[i]}", f"angle {math.degrees(targets[i]):.2f} deg outside the joint limits "
                              f"{math.degrees(limits.lower[i]):.2f}..{math.degrees(limits.upper[i]):.2f}")
        targets = np.where(np.isnan(targets), np.nan, limits.clip(np.nan_to_num(targets)))
    off = np.zeros(N_MOTORS, bool)
    off_list = d.get("off") or []
    if not isinstance(off_list, list):
        raise ctx.err(f"{where}.off", "expected a list of joint names")
    for j in off_list:
        if not isinstance(j, str) or j not in INDEX:
            raise ctx.err(f"{where}.off", f"unknown joint {j!r}")
        off[INDEX[j]] = True
    stiff = _stiffness(d["stiffness"], ctx, f"{where}.stiffness") if "stiffness" in d else np.full(N_MOTORS, np.nan)
    abort = _bounds(d["abort"], ctx, f"{where}.abort") if "abort" in d else None
    wait = None
    if "wait" in d:
        w = d["wait"]
        if (not isinstance(w, dict) or not all(isinstance(x, str) for x in w) or "until" not in w
                or set(w) - {"until", "max", "cancel"}):
            raise ctx.err(f"{where}.wait", "expected {until: CONDITION, max: seconds, cancel: count or null}")
        mx = _number(w.get("max", DEFAULT_WAIT_MAX), ctx, f"{where}.wait.max")
        if mx < 0:
            raise ctx.err(f"{where}.wait.max", "must be >= 0")
        cancel = w.get("cancel", DEFAULT_WAIT_CANCEL)
        if cancel is not None and (not isinstance(cancel, int) or isinstance(cancel, bool) or cancel < 1):
            raise ctx.err(f"{where}.wait.cancel", "expected a positive integer or null")
        wait = Wait(_condition(w["until"], ctx, f"{where}.wait.until"), mx, cancel)
    return Keyframe(name=str(d.get("name", f"kf{index}")), index=index, duration=duration, targets=targets,
                    off=off, stiffness=stiff, abort=abort, wait=wait,
                    balance=_balance(d["balance"], ctx, f"{where}.balance") if d.get("balance") is not None else None,
                    compensation=_compensation(d["compensation"], ctx, f"{where}.compensation")
                    if d.get("compensation") is not None else ())


def _items(lst, ctx: _Ctx, where: str, limits) -> tuple:
    if not isinstance(lst, list) or not lst:
        raise ctx.err(where, "expected a non-empty list of keyframes")
    out = []
    for it in lst:
        if not isinstance(it, dict):
            raise ctx.err(f"keyframe {ctx.counter}", "expected a mapping")
        if "include" in it:
            raise ctx.err(f"keyframe {ctx.counter} (include)", "an include is resolved with the motion set it names "
                          "(resolve_includes; the loader does it)")
        out.append(_block(it, ctx, limits) if "if" in it else _keyframe(it, ctx, where, limits))
    return tuple(out)


def _block(d: dict, ctx: _Ctx, limits) -> Block:
    index = ctx.counter
    where = f"keyframe {index} (block)"
    if not all(isinstance(k, str) for k in d):
        raise ctx.err(where, "field names must be strings")
    unknown = set(d) - {"if", "then", "elif", "else"}
    if unknown:
        raise ctx.err(where, f"unknown field {sorted(unknown)[0]!r}")
    if "then" not in d:
        raise ctx.err(where, "missing field 'then'")
    branches = [Branch(_condition(d["if"], ctx, f"{where}.if"), _items(d["then"], ctx, f"{where}.then", limits))]
    elifs = d.get("elif") or []
    if not isinstance(elifs, list):
        raise ctx.err(f"{where}.elif", "expected a list of {if: CONDITION, then: [...]}")
    for k, e in enumerate(elifs):
        if not isinstance(e, dict) or not all(isinstance(x, str) for x in e) or set(e) != {"if", "then"}:
            raise ctx.err(f"{where}.elif[{k}]", "expected {if: CONDITION, then: [...]}")
        branches.append(Branch(_condition(e["if"], ctx, f"{where}.elif[{k}].if"),
                               _items(e["then"], ctx, f"{where}.elif[{k}].then", limits)))
    if "else" in d:
        branches.append(Branch(None, _items(d["else"], ctx, f"{where}.else", limits)))
    return Block(index, tuple(branches))


INCLUDE_FIELDS = {"motion": "the motion whose items are taken", "from": "the first keyframe taken (a top-level keyframe's name)",
                  "to": "the last item taken (a top-level keyframe's name; default: the motion's last item)"}


def resolve_includes(docs: dict[str, dict], sources: dict[str, str] | None = None) -> dict[str, dict]:
    """The motion files' dicts (by motion name) with every `include` item replaced by the items it
    names, so that two motions can share a section (the retry `front` plays front_fast's swing and
    backups) from one text: an edit to it reaches both, where a copy would drift. Resolved before
    parsing, so the parsed motion is the one a verbatim copy gives. Includes may nest; a cycle, an
    unknown motion or keyframe, or a malformed include raises MotionError with file, motion and item."""
    sources = sources or {}
    done: dict[str, list] = {}

    def err(name: str, where: str, msg: str) -> MotionError:
        return MotionError(f"{sources.get(name, '<motion>')}: motion {name}: {where}: {msg}")

    def items_of(name: str, stack: tuple) -> list:
        if name in done:
            return done[name]
        d = docs[name]
        lst = d.get("keyframes") if isinstance(d, dict) else None
        out = expand(lst, name, "motion.keyframes", stack + (name,)) if isinstance(lst, list) else lst
        done[name] = out
        return out

    def expand(lst: list, name: str, where: str, stack: tuple) -> list:
        out = []
        for k, it in enumerate(lst):
            here = f"{where}[{k}]"
            if isinstance(it, dict) and "include" in it:
                out.extend(copy.deepcopy(take(it, name, here + " (include)", stack)))
            elif isinstance(it, dict) and "if" in it:
                block = dict(it)
                for key in ("then", "else"):
                    if isinstance(block.get(key), list):
                        block[key] = expand(block[key], name, f"{here}.{key}", stack)
                if isinstance(block.get("elif"), list):
                    block["elif"] = [{**e, "then": expand(e["then"], name, f"{here}.elif[{j}].then", stack)}
                                     if isinstance(e, dict) and isinstance(e.get("then"), list) else e
                                     for j, e in enumerate(block["elif"])]
                out.append(block)
            else:
                out.append(it)
        return out

    def take(it: dict, name: str, where: str, stack: tuple) -> list:
        inc = it["include"]
        if set(it) != {"include"} or not isinstance(inc, dict) or not all(isinstance(x, str) for x in inc):
            raise err(name, where, "expected {include: {motion: NAME, from: KEYFRAME, to: KEYFRAME}} and nothing else")
        unknown = set(inc) - set(INCLUDE_FIELDS)
        if unknown:
            raise err(name, where, f"unknown field {sorted(unknown)[0]!r}")
        if not isinstance(inc.get("motion"), str) or not isinstance(inc.get("from"), str):
            raise err(name, where, "needs motion and from (names)")
        other = inc["motion"]
        if other not in docs:
            raise err(name, where, f"unknown motion {other!r}")
        if other in stack:
            raise err(name, where, f"includes itself through {' -> '.join(stack + (other,))}")
        items = items_of(other, stack)
        if not isinstance(items, list):
            raise err(name, where, f"motion {other!r} has no keyframes list")
        names = [x.get("name") if isinstance(x, dict) and "if" not in x else None for x in items]
        if inc["from"] not in names:
            raise err(name, where, f"motion {other!r} has no top-level keyframe {inc['from']!r}")
        first = names.index(inc["from"])
        last = len(items) - 1
        if "to" in inc:
            if not isinstance(inc["to"], str) or inc["to"] not in names[first:]:
                raise err(name, where, f"motion {other!r} has no top-level keyframe {inc['to']!r} after {inc['from']!r}")
            last = first + names[first:].index(inc["to"])
        return items[first:last + 1]

    out = {}
    for name, d in docs.items():
        items = items_of(name, ())
        out[name] = {**d, "keyframes": items} if isinstance(d, dict) and isinstance(items, list) else d
    return out


def parse_motion(d, source: str = "<motion>", limits: JointLimits | None = None) -> Motion:
    """Validate and build one motion from its file dict; raises MotionError with its location."""
    ctx = _Ctx(source)
    if not isinstance(d, dict):
        raise MotionError(f"{source}: expected a mapping with a motion")
    if isinstance(d.get("name"), str):
        ctx.motion = d["name"]
    if not all(isinstance(k, str) for k in d):
        raise ctx.err("motion", "field names must be strings")
    unknown = set(d) - set(MOTION_FIELDS)
    if unknown:
        raise ctx.err("motion", f"unknown field {sorted(unknown)[0]!r}")
    for f in MOTION_REQUIRED:
        if f not in d:
            raise ctx.err("motion", f"missing field {f!r}")
    if not isinstance(d["name"], str) or not re.fullmatch(r"[a-z][a-z0-9_]*", d["name"]):
        raise ctx.err("motion.name", "expected a lower-case identifier")
    mirror = d.get("mirror", "none")
    if mirror not in ("none", "alternate"):
        raise ctx.err("motion.mirror", f"expected none or alternate, got {mirror!r}")
    spare = d.get("spare_when_hot")
    if spare is not None and spare not in SIDED_MOTORS:
        raise ctx.err("motion.spare_when_hot", f"expected a left or right joint name, got {spare!r}")
    nxt = d.get("next")
    if nxt is not None and not isinstance(nxt, str):
        raise ctx.err("motion.next", "expected a motion name or null")
    stiff = _stiffness(d.get("stiffness", {}), ctx, "motion.stiffness")
    stiff = np.where(np.isnan(stiff), 0.5, stiff)
    abort = _bounds(d["abort"], ctx, "motion.abort") if "abort" in d else DEFAULT_BOUNDS
    items = _items(d["keyframes"], ctx, "motion.keyframes", limits)
    _check_played(items, ctx)
    return Motion(name=d["name"], items=items, stiffness=stiff, abort=abort, next=nxt, mirror=mirror,
                  spare_when_hot=spare,
                  description=str(d.get("description", "")), source=str(d.get("source", "")))


def _check_played(items: tuple, ctx: _Ctx) -> None:
    """A `played` condition must name a keyframe of this motion (a typo would never hold). One walk
    collects the keyframe names and every condition with where it sits; the check follows."""
    names: set[str] = set()
    found: list[tuple[C.Condition, str]] = []

    def walk(lst) -> None:
        for it in lst:
            if isinstance(it, Block):
                for k, br in enumerate(it.branches):
                    if br.condition is not None:  # else has none
                        found.append((br.condition, f"keyframe {it.index} (block).{'if' if k == 0 else f'elif[{k - 1}].if'}"))
                    walk(br.items)
            else:
                names.add(it.name)
                if it.wait is not None:
                    found.append((it.wait.until, f"keyframe {it.index} ({it.name}).wait.until"))
    walk(items)
    for cond, where in found:
        missing = sorted(C.keyframe_names(cond) - names)
        if missing:
            raise ctx.err(where, f"played: no keyframe {missing[0]!r} in this motion")


def check_references(motions: dict[str, Motion], sources: dict[str, str]) -> None:
    """Every `next` must name a loaded motion."""
    for name, m in motions.items():
        if m.next is not None and m.next not in motions:
            raise MotionError(f"{sources.get(name, '?')}: motion {name}: motion.next: unknown motion {m.next!r}")


# ------------------------------------------------------------------------------------ mirroring
def _mirror_mask(v: np.ndarray) -> np.ndarray:
    out = np.empty_like(v)
    for i, name in enumerate(MOTORS):
        out[INDEX[mirror_motor(name)]] = v[i]
    return out


def _mirror_items(items) -> tuple:
    out = []
    for it in items:
        if isinstance(it, Keyframe):
            out.append(replace(it, targets=mirror_vector(it.targets), off=_mirror_mask(it.off),
                               stiffness=_mirror_mask(it.stiffness),
                               abort=it.abort.mirrored() if it.abort else None,
                               balance=it.balance.mirrored() if it.balance else None,
                               compensation=tuple(e.mirrored() for e in it.compensation),
                               wait=replace(it.wait, until=C.mirror(it.wait.until)) if it.wait else None))
        else:
            out.append(Block(it.index, tuple(Branch(None if b.condition is None else C.mirror(b.condition),
                                                    _mirror_items(b.items)) for b in it.branches)))
    return tuple(out)


def mirrored(m: Motion) -> Motion:
    """The same motion with left and right swapped (roll bounds and roll conditions negated)."""
    return replace(m, items=_mirror_items(m.items), stiffness=_mirror_mask(m.stiffness),
                   abort=m.abort.mirrored(), mirrored=not m.mirrored)


def _strip(items) -> tuple:
    out = []
    for it in items:
        if isinstance(it, Keyframe):
            out.append(replace(it, wait=None))
        else:
            default = [b for b in it.branches if b.condition is None]
            if default:
                out.extend(_strip(default[0].items))
    return tuple(out)


def without_conditions(m: Motion) -> Motion:
    """The ablated motion: no waits, and every optional block reduced to its else branch (or
    dropped when it has none), i.e. the plain keyframe sequence of the nominal path."""
    return replace(m, items=_strip(m.items))


# ------------------------------------------------------------------------------------ schema
def json_schema() -> dict:
    """JSON Schema (draft 7) of a motion file, generated from the field tables above."""
    stiff_keys = sorted(STIFFNESS_GROUPS) + list(MOTORS)
    return {
        "$schema": "http://json-schema.org/draft-07/schema#",
        "title": "nao-getup motion file",
        "type": "object",
        "additionalProperties": False,
        "required": list(MOTION_REQUIRED),
        "properties": {k: {**s, "description": desc} for k, (s, desc) in MOTION_FIELDS.items()},
        "definitions": {
            "stiffness": {"type": "object", "additionalProperties": False,
                          "properties": {k: {"type": "number", "minimum": 0, "maximum": 1} for k in stiff_keys}},
            "bounds": {"type": "object", "additionalProperties": False,
                       "properties": {k: {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number"}}
                                      for k in ("pitch", "roll")}},
            "condition": {k: v for k, v in C.SCHEMA.items() if k != "$id"},
            "axis": {"type": "object", "additionalProperties": False, "properties": _AXIS_FIELDS},
            "balance": {"type": "object", "additionalProperties": False, "required": ["setpoint_mm"],
                        "properties": {"setpoint_mm": {"type": "array", "minItems": 2, "maxItems": 2,
                                                       "items": {"type": "number"}},
                                       "pitch": {"$ref": "#/definitions/axis"}, "roll": {"$ref": "#/definitions/axis"}}},
            "compensation": {"type": "object", "additionalProperties": False, "required": ["joint", "max", "targets"],
                             "properties": _ENTRY_FIELDS},
            "keyframe": {"type": "object", "additionalProperties": False, "required": list(KEYFRAME_REQUIRED),
                         "properties": {k: {**s, "description": desc} for k, (s, desc) in KEYFRAME_FIELDS.items()}},
            "block": {"type": "object", "additionalProperties": False, "required": ["if", "then"],
                      "properties": {"if": {"$ref": "#/definitions/condition"},
                                     "then": {"type": "array", "items": {"$ref": "#/definitions/item"}},
                                     "elif": {"type": "array", "items": {
                                         "type": "object", "additionalProperties": False, "required": ["if", "then"],
                                         "properties": {"if": {"$ref": "#/definitions/condition"},
                                                        "then": {"type": "array", "items": {"$ref": "#/definitions/item"}}}}},
                                     "else": {"type": "array", "items": {"$ref": "#/definitions/item"}}}},
            "include": {"type": "object", "additionalProperties": False, "required": ["include"],
                        "properties": {"include": {"type": "object", "additionalProperties": False,
                                                   "required": ["motion", "from"],
                                                   "properties": {k: {"type": "string", "description": v}
                                                                  for k, v in INCLUDE_FIELDS.items()}}}},
            "item": {"oneOf": [{"$ref": "#/definitions/keyframe"}, {"$ref": "#/definitions/block"},
                               {"$ref": "#/definitions/include"}]},
        },
    }


__all__ = ["Motion", "Keyframe", "Block", "Branch", "Wait", "Bounds", "MotionError", "parse_motion", "resolve_includes",
           "check_references", "mirrored", "without_conditions", "json_schema", "DEFAULT_BOUNDS"]
