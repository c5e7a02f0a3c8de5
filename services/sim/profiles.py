"""Randomization profiles: every range the simulator draws from, in this one place.

A profile turns a seed into a `Condition`: the robot's wear and the world it lies in. The
nominal robot (profile `none`) is a new NAO V5 as the figures describe it; the others make it
weaker, slower, looser, hotter and the ground less kind. Nothing here ever makes the robot
stronger than the figures, except `dr`'s motor strength up to x1.1 (the motor datasheet's
+-8 % stall tolerance rounded), which stays inside the 80 %-of-stall bound.

| profile | what it draws |
|---|---|
| none   | nominal robot; friction 0.7 (turf-like); play at B-Human's reference values; no slope |
| dr     | friction 0.4-1.2, link masses x0.9-1.1, trunk CoM +-1 cm, motor strength x0.8-1.1, servo gain x0.85-1.15, joint offsets +-2 deg, extra delay 0-2 frames, slope 0-2 deg any direction, play 0-3 deg |
| lab    | the thesis's lab: a used NAO V5 of 2018 (strength, play, offsets, a worn HipYawPitch, warm legs) on one of three fields (friction, a slight slope): the LAB_* ranges below |
| demo   | the thesis's two-day demo: the lab's used robot and fields, with the legs as hot as play makes them (knees and ankle pitches 70-110 C): it replaces the former `worn` profile |
| stress | friction 0.25-1.5, strength 0.7-1.0, slope 0-3 deg any direction, one arm blocked (its shoulder pitch does not move) and that arm's elbow-roll sensor defective with probability 0.5 |
| naoqi_effort | sensitivity check, not a robot condition: the nominal robot with every joint's torque at rest capped at NAOqi's URDF effort instead of 80 % of stall (strength = NAOqi effort / effort) |

The start pose perturbation and the sensor noise are drawn by the scenario from the same seed,
under every profile including `none`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from getup_core.joints import INDEX, MOTORS, N_MOTORS

PROFILES = ("none", "lab", "demo", "dr", "stress", "naoqi_effort")

DEFAULT_FRICTION = 0.7  # turf-like; B-Human-derived soleFriction 0.7 (figures, foot_sole.friction_hints)
TRANSPORT_DELAY_FRAMES = 2  # DCM timed-command pipeline: a request acts two frames later
AMBIENT_C = 30.0  # joint temperature of a robot that has just been switched on, inside its shell

# Play [deg] of a new robot: B-Human jointPlayProvider reference values (figures, joint_play).
NOMINAL_PLAY_DEG = {"HipPitch": 1.4, "KneePitch": 1.4, "AnklePitch": 1.0}
NOMINAL_PLAY_OTHER_DEG = 0.5


@dataclass
class Condition:
    """The robot's state of wear and the world, drawn once per trial."""

    profile: str = "none"
    friction: float = DEFAULT_FRICTION
    slope_deg: float = 0.0
    slope_dir_deg: float = 0.0  # 0 = the robot's head points downhill, 180 = uphill
    mass_scale: dict[str, float] = field(default_factory=dict)  # link -> factor
    trunk_com_shift: np.ndarray = field(default_factory=lambda: np.zeros(3))
    strength: np.ndarray = field(default_factory=lambda: np.ones(N_MOTORS))
    servo_gain: np.ndarray = field(default_factory=lambda: np.ones(N_MOTORS))
    offset: np.ndarray = field(default_factory=lambda: np.zeros(N_MOTORS))  # [rad] true = measured + offset
    play: np.ndarray = field(default_factory=lambda: np.zeros(N_MOTORS))  # [rad] full dead band width
    extra_delay_frames: int = 0
    stuck_threshold: np.ndarray = field(default_factory=lambda: np.full(N_MOTORS, np.inf))  # load as a fraction of effort; 0 = blocked
    sensor_defect: np.ndarray = field(default_factory=lambda: np.zeros(N_MOTORS, bool))  # frozen reading
    start_temperature: np.ndarray = field(default_factory=lambda: np.full(N_MOTORS, AMBIENT_C))
    field_name: str | None = None  # the lab's field, by name
    effort_fraction: dict = field(default_factory=dict)  # a scan's override (factory.TrialSpec.effort_fraction)

    def summary(self) -> dict:
        """The notable parts, for reports."""
        out = {"profile": self.profile, "field": self.field_name, "friction": round(self.friction, 3),
               "slope_deg": round(self.slope_deg, 2), "slope_dir_deg": round(self.slope_dir_deg, 1),
               "extra_delay_frames": self.extra_delay_frames}
        stuck = [MOTORS[i] for i in range(N_MOTORS) if np.isfinite(self.stuck_threshold[i])]
        if stuck:
            out["stuck_under_load"] = stuck
        defects = [MOTORS[i] for i in range(N_MOTORS) if self.sensor_defect[i]]
        if defects:
            out["sensor_defect"] = defects
        weak = {MOTORS[i]: round(float(self.strength[i]), 2) for i in range(N_MOTORS) if self.strength[i] < 0.9}
        if weak:
            out["weak_joints"] = weak
        hot = {MOTORS[i]: round(float(self.start_temperature[i]), 1) for i in range(N_MOTORS)
               if self.start_temperature[i] > 60}
        if hot:
            out["hot_joints_C"] = hot
        if self.effort_fraction:
            out["effort_fraction"] = dict(self.effort_fraction)
        return out


def nominal_play() -> np.ndarray:
    out = np.full(N_MOTORS, np.radians(NOMINAL_PLAY_OTHER_DEG))
    for i, name in enumerate(MOTORS):
        for base, v in NOMINAL_PLAY_DEG.items():
            if name.endswith(base):
                out[i] = np.radians(v)
    return out


def _joints(*suffixes: str) -> list[int]:
    return [i for i, n in enumerate(MOTORS) if any(n.endswith(s) for s in suffixes)]


# The thesis's lab (MISSION 4): used NAO V5s of 2018 on three fields. Every range, its source or
# its reason, is in docs/calibration.md ("The lab and demo profiles").
LAB_STRENGTH = (0.92, 1.0)  # per joint: the motor datasheet's stall tolerance (+-8 %), below nominal only
LAB_HYP_STRENGTH = (0.75, 1.0)  # HipYawPitch: the thesis's worn hip (one motor for both legs, often worn)
LAB_PLAY_DEG = {"HipPitch": (1.0, 2.5), "KneePitch": (1.0, 6.0), "AnklePitch": (0.5, 3.0), "HipYawPitch": (1.0, 6.0)}
LAB_PLAY_OTHER_DEG = (0.5, 2.0)
LAB_OFFSET_DEG = 1.5  # +- joint calibration residual
LAB_LEG_TEMPERATURE_C = (30.0, 45.0)  # a lab test: warm legs, far below the firmware's 70 C
# (name, friction range): the project room's flattened turf, a new turf, the test-match field piece
LAB_FIELDS = (("project_room", (0.6, 0.8)), ("new_turf", (0.8, 1.0)), ("test_field", (0.7, 0.9)))
LAB_SLOPE_DEG = 0.2  # at most, any direction: a field is not a plane


# The thesis's two-day demo (MISSION 4): the lab's used robots, played hot. The leg temperatures
# are a moment of `nao-getup play --getups 40 --walk-seconds 60` (get-ups between walking) after
# 20-40 get-ups, when the knees and ankles are over 70 C and most of the time over 100 C.
DEMO_TEMPERATURE_C = ((("KneePitch", "AnklePitch"), (70.0, 110.0)), (("HipPitch",), (45.0, 65.0)),
                      (("HipYawPitch", "HipRoll", "AnkleRoll"), (35.0, 50.0)))


def _used_robot(c: Condition, rng: np.random.Generator) -> None:
    """A used NAO V5 (2018): weaker, looser and warm from use (LAB_* ranges)."""
    c.strength = rng.uniform(*LAB_STRENGTH, N_MOTORS)
    hyp = INDEX["LHipYawPitch"]
    c.strength[hyp] = rng.uniform(*LAB_HYP_STRENGTH)
    c.play = np.radians(rng.uniform(*LAB_PLAY_OTHER_DEG, N_MOTORS))
    for i, name in enumerate(MOTORS):
        for base, (lo, hi) in LAB_PLAY_DEG.items():
            if name.endswith(base):
                c.play[i] = np.radians(rng.uniform(lo, hi))
    c.offset = np.radians(rng.uniform(-LAB_OFFSET_DEG, LAB_OFFSET_DEG, N_MOTORS))
    for i in _joints("HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"):
        c.start_temperature[i] = float(rng.uniform(*LAB_LEG_TEMPERATURE_C))


def _field(c: Condition, rng: np.random.Generator) -> None:
    """One of the lab's three fields (LAB_FIELDS) and its unevenness."""
    name, (lo, hi) = LAB_FIELDS[int(rng.integers(len(LAB_FIELDS)))]
    c.field_name = name
    c.friction = float(rng.uniform(lo, hi))
    c.slope_deg = float(rng.uniform(0.0, LAB_SLOPE_DEG))
    c.slope_dir_deg = float(rng.uniform(-180.0, 180.0))


def draw(profile: str, rng: np.random.Generator, links: list[str]) -> Condition:
    """Draw a Condition for `profile` from `rng`. Raises ValueError for an unknown profile."""
    if profile not in PROFILES:
        raise ValueError(f"unknown randomization profile {profile!r} (choose from {', '.join(PROFILES)})")
    c = Condition(profile=profile, play=nominal_play())
    if profile == "none":
        return c
    if profile == "naoqi_effort":
        from .. import figures as F

        c.strength = np.array([F.joint(n)["effort_urdf"] / F.effort(n) for n in MOTORS])
        return c
    if profile == "dr":
        c.friction = float(rng.uniform(0.4, 1.2))
        c.mass_scale = {ln: float(rng.uniform(0.9, 1.1)) for ln in links}
        c.trunk_com_shift = rng.uniform(-0.01, 0.01, 3)
        c.strength = rng.uniform(0.8, 1.1, N_MOTORS)
        c.servo_gain = rng.uniform(0.85, 1.15, N_MOTORS)
        c.offset = np.radians(rng.uniform(-2.0, 2.0, N_MOTORS))
        c.extra_delay_frames = int(rng.integers(0, 3))
        c.slope_deg = float(rng.uniform(0.0, 2.0))
        c.slope_dir_deg = float(rng.uniform(-180.0, 180.0))
        c.play = np.radians(rng.uniform(0.0, 3.0, N_MOTORS))
    elif profile == "lab":
        _used_robot(c, rng)
        _field(c, rng)
    elif profile == "demo":
        _used_robot(c, rng)
        _field(c, rng)
        for names, (lo, hi) in DEMO_TEMPERATURE_C:
            for i in _joints(*names):
                c.start_temperature[i] = float(rng.uniform(lo, hi))
    elif profile == "stress":
        c.friction = float(rng.uniform(0.25, 1.5))
        c.strength = rng.uniform(0.7, 1.0, N_MOTORS)
        c.slope_deg = float(rng.uniform(0.0, 3.0))
        c.slope_dir_deg = float(rng.uniform(-180.0, 180.0))
        side = "L" if rng.uniform() < 0.5 else "R"
        c.stuck_threshold[INDEX[side + "ShoulderPitch"]] = 0.0  # blocked: never moves
        if rng.uniform() < 0.5:
            c.sensor_defect[INDEX[side + "ElbowRoll"]] = True
    return c
