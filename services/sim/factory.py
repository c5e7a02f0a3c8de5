"""Build a ready-to-run simulated trial from a scenario name, a seed and a profile.

One seed makes the whole trial: it is split (numpy SeedSequence) into independent streams for
the robot's condition, the start perturbation and the sensor noise, so that choosing another
profile does not change how the robot is posed, and vice versa.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from getup_core.joints import MOTORS

from . import scenarios as S
from .profiles import PROFILES, Condition, draw
from .simulator import SimConfig, Simulator
from .world import World

MAX_SLOPE_DEG = 10.0


def check_solver(iterations: int, inner: int | None) -> None:
    """The solver override's sane range (inner None: adaptive); raises ValueError saying what is
    wrong (callers name the input)."""
    if not (1 <= iterations <= 500 and (inner is None or 1 <= inner <= 20)):
        raise ValueError("iterations must be 1..500 and inner iterations 1..20")


@dataclass
class TrialSpec:
    scenario: str = "back"
    seed: int = 0
    profile: str = "none"
    slope_deg: float | None = None  # overrides the profile's slope
    slope_dir: str | float | None = None  # 'downhill', 'uphill' or degrees relative to the head
    friction: float | None = None  # overrides the profile's friction
    step_height: float = 0.0
    sensor_noise: bool = True
    physics_step: float | None = None
    pushes: tuple = ()  # (time [s], 'front' | 'back'[, impulse N s]): by default the thesis's bottle
    solver: tuple[int, int | None] | None = None  # (solver iterations, non-contact inner iterations or None: adaptive)
    # ((class, fraction), ...): another effort fraction of stall than figures.EFFORT_FRACTION_OF_STALL
    # for a joint class, to rerun the calibration's identification scans (docs/calibration.md)
    effort_fraction: tuple = ()

    def validate(self) -> None:
        S.get(self.scenario)
        if self.profile not in PROFILES:
            raise ValueError(f"unknown randomization profile {self.profile!r} (choose from {', '.join(PROFILES)})")
        if self.slope_deg is not None and (not math.isfinite(self.slope_deg) or abs(self.slope_deg) > MAX_SLOPE_DEG):
            raise ValueError(f"--slope-deg {self.slope_deg}: the slope must be within +-{MAX_SLOPE_DEG:g} degrees")
        if self.friction is not None and (not math.isfinite(self.friction) or self.friction < 0):
            raise ValueError(f"--friction {self.friction}: friction must be a non-negative number")
        if isinstance(self.slope_dir, str) and self.slope_dir not in ("downhill", "uphill"):
            raise ValueError(f"--slope-dir {self.slope_dir!r}: choose downhill or uphill")
        if self.solver is not None:
            try:
                check_solver(*self.solver)
            except ValueError as e:
                raise ValueError(f"--solver {','.join(str(x) for x in self.solver if x is not None)}: {e}") from None
        from services import figures as F

        for cls, f in self.effort_fraction:
            if cls not in F.EFFORT_CLASSES:
                raise ValueError(f"--effort-fraction {cls}={f}: unknown class {cls!r} (choose from {', '.join(F.EFFORT_CLASSES)})")
            if not (isinstance(f, (int, float)) and math.isfinite(f) and 0.3 <= f <= 1.0):
                raise ValueError(f"--effort-fraction {cls}={f}: the fraction of stall must be within 0.3..1.0")
        for t, side, *rest in self.pushes:
            if side not in ("front", "back") or not (math.isfinite(t) and t >= 0):
                raise ValueError(f"--push {t}:{side}: expected TIME:front or TIME:back with TIME >= 0")
            if rest and not (math.isfinite(rest[0]) and 0 < rest[0] <= 20):
                raise ValueError(f"push impulse {rest[0]}: must be within (0, 20] N s")


def slope_direction_deg(d: str | float | None) -> float | None:
    if d is None:
        return None
    if d == "downhill":
        return 0.0
    if d == "uphill":
        return 180.0
    return float(d)


def _override_effort(cond: Condition, override: dict[str, float]) -> None:
    """Another effort fraction for some joint classes, applied as strength (the cap is strength x
    effort, so the torque, the speed line and the heat per N m are those of the other fraction; only
    the simulated current sensor keeps the nominal scale)."""
    from services import figures as F

    for i, name in enumerate(MOTORS):
        cond.strength[i] *= F.effort(name, override) / F.effort(name)
    cond.effort_fraction = dict(override)


def build(spec: TrialSpec) -> tuple[Simulator, S.Start, Condition]:
    """Simulator with the robot posed and settled; sim.time == 0 at return."""
    spec.validate()
    ss = np.random.SeedSequence(spec.seed)
    rng_cond, rng_start, rng_noise = (np.random.default_rng(s) for s in ss.spawn(3))
    from services import figures as F

    cond = draw(spec.profile, rng_cond, list(F.figures()["meta"]["link_order"]))
    if spec.slope_deg is not None:
        cond.slope_deg = float(spec.slope_deg)
    sd = slope_direction_deg(spec.slope_dir)
    if sd is not None:
        cond.slope_dir_deg = sd
    if spec.friction is not None:
        cond.friction = float(spec.friction)
    if spec.effort_fraction:
        _override_effort(cond, dict(spec.effort_fraction))
    from .world import Push

    world = World(friction=cond.friction, slope_deg=cond.slope_deg, slope_dir_deg=cond.slope_dir_deg,
                  step_height=spec.step_height,
                  pushes=[Push(float(t), side, *(float(x) for x in rest)) for t, side, *rest in spec.pushes])
    cfg = SimConfig(condition=cond, world=world, seed=spec.seed, sensor_noise=spec.sensor_noise)
    if spec.physics_step is not None:
        cfg.physics_step = spec.physics_step
    if spec.solver is not None:
        it, inner = spec.solver
        cfg.solver_iterations = int(it)
        cfg.solver_inner_iterations = None if inner is None else int(inner)
    sim = Simulator(cfg, rng=rng_noise)
    start = S.setup(sim, S.get(spec.scenario), rng_start)
    return sim, start, cond
