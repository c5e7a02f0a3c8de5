"""One get-up trial in one process: simulator and controller in lockstep, judged by ground truth.

Success (from the simulator's ground truth only, never from the controller's status): trunk
height >= 0.28 m, abs(pitch) and abs(roll) <= 15 deg, nothing but the feet touching the ground,
held for 1.0 s, starting within 20 s of the get-up's start.

time_to_start_s: from the moment the fallen robot is at rest (ground truth) to the controller's
first get-up request. time_to_stand_s: from that first request to the start of the 1 s hold.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from getup_core.engine import EngineConfig, GetUpEngine
from getup_core.joints import INDEX
from getup_core.keyframes import without_conditions
from getup_core.kinematics import ArmGeometry
from getup_core.messages import FRAME_SECONDS

from . import motion_loader
from .sim import figures as F
from .sim import scenarios as S
from .sim.factory import TrialSpec, build

HOLD_HEIGHT = 0.28
HOLD_TILT = math.radians(15)
HOLD_SECONDS = 1.0
STAND_WITHIN = 20.0
FEET = {"l_ankle", "r_ankle"}
REST_RATE = 0.35  # rad/s: the fallen torso is at rest below this (ground truth) ...
REST_FRAMES = 10  # ... for this many frames
ABLATIONS = ("conditions",)


@dataclass
class Trace:
    t: list = field(default_factory=list)
    pitch_imu: list = field(default_factory=list)
    pitch_true: list = field(default_factory=list)
    hyp_lag: list = field(default_factory=list)
    state: list = field(default_factory=list)
    keyframe: list = field(default_factory=list)
    motion: list = field(default_factory=list)


def upright_on_feet(gt) -> bool:
    return bool(gt.torso_position[2] >= HOLD_HEIGHT and abs(gt.torso_pitch) <= HOLD_TILT
            and abs(gt.torso_roll) <= HOLD_TILT and bool(gt.contact_links) and set(gt.contact_links) <= FEET)


def _failure_class(gt, status) -> str:
    p, r = math.degrees(gt.torso_pitch), math.degrees(gt.torso_roll)
    if status.state == "help":
        return "gave_up"
    cls = S.orientation_class(p, r)
    if cls in ("front", "back"):
        return f"lying_{cls}"
    if cls in ("left", "right"):
        return "lying_side"
    if gt.torso_position[2] < HOLD_HEIGHT:
        return "not_up"  # sitting, squatting or kneeling at the end
    return "not_stable"


def load_engine(ablate: tuple[str, ...] = (), first_motion: str | None = None) -> GetUpEngine:
    motions = motion_loader.load_dir()
    for a in ablate:
        if a not in ABLATIONS:
            raise ValueError(f"--ablate {a!r}: choose from {', '.join(ABLATIONS)}")
    if "conditions" in ablate:
        motions = {k: without_conditions(m) for k, m in motions.items()}
    return GetUpEngine(motions, motion_loader.limits(), EngineConfig(), ArmGeometry.from_figures(F.figures()),
                       first_motion=first_motion)


def run_trial(spec: TrialSpec, ablate: tuple[str, ...] = (), trace: Trace | None = None,
              snapshots: str | None = None, max_seconds: float = 30.0, first_motion: str | None = None) -> dict:
    engine = load_engine(ablate, first_motion)
    sim, start, cond = build(spec)
    limits = engine.limits
    sc = S.get(spec.scenario)
    try:
        frame = sim.step(_hold(start, sc))  # the first frame the controller sees
        t_rest = 0.0 if not sc.is_fall else None
        rest_run = 0
        t_first = None
        hold_from = None
        success = False
        violations = 0
        frames = int(max_seconds / FRAME_SECONDS)
        for k in range(frames):
            req, status = engine.step(frame)
            violations += limits.violations(req.angles)
            if t_first is None and status.state == "getting_up" and t_rest is not None:
                t_first = frame.time
            if t_first is None and sc.name == "standing" and k == 0:
                t_first = frame.time  # nothing to get up from: the trial starts standing
            frame = sim.step(req)
            gt = sim.ground_truth(with_com=False)
            if t_rest is None and sim.time > 0.35:
                w = np.linalg.norm(sim.client.getBaseVelocity(sim.robot)[1])
                tilt = max(abs(gt.torso_pitch), abs(gt.torso_roll))
                rest_run = rest_run + 1 if (w < REST_RATE and tilt > math.radians(45)) else 0
                if rest_run >= REST_FRAMES:
                    t_rest = sim.time - (REST_FRAMES - 1) * FRAME_SECONDS
            if trace is not None:
                _record(trace, sim, frame, gt, status, engine)
            if snapshots and k % 25 == 0:
                from .sim.render import snapshot
                snapshot(sim, Path(snapshots) / f"{spec.scenario}_{k:05d}.png",
                         label=f"{spec.scenario} t={sim.time:.2f}s {status.state} {status.motion or ''} {status.keyframe_name or ''}")
            if t_first is not None and upright_on_feet(gt):
                if hold_from is None:
                    hold_from = sim.time - FRAME_SECONDS
                if sim.time - hold_from >= HOLD_SECONDS - 1e-9 and hold_from - t_first <= STAND_WITHIN:
                    success = True
                    break
            else:
                hold_from = None
            if t_first is not None and sim.time - t_first > STAND_WITHIN + HOLD_SECONDS:
                break
        gt = sim.ground_truth()
        result = {
            "scenario": spec.scenario, "seed": spec.seed, "randomize": spec.profile,
            "slope_deg": cond.slope_deg, "friction": cond.friction, "ablate": list(ablate),
            "solver": [sim.cfg.solver_iterations, sim.cfg.solver_inner_iterations or "adaptive"],
            "solver_boosted_share": round(sim.boosted_steps / max(1, sim.physics_steps), 3),
            "physics_step_s": sim.cfg.physics_step,
            "success": success,
            "attempts": max(1, engine.status.attempt) if t_first is not None else 0,
            "time_to_start_s": None if (t_first is None or t_rest is None) else round(max(0.0, t_first - t_rest), 3),
            "time_to_stand_s": round(hold_from - t_first, 3) if success else None,
            "motions": [m for _, m in engine.log_motions],
            "aborts": list(engine.log_aborts),
            "failure": None if success else ("never_started" if t_first is None else _failure_class(gt, engine.status)),
            "limit_violations": violations,
            "frame_errors": engine.status.frame_errors,
            "final": {"height_m": round(float(gt.torso_position[2]), 3),
                      "pitch_deg": round(math.degrees(gt.torso_pitch), 1),
                      "roll_deg": round(math.degrees(gt.torso_roll), 1),
                      "contact_links": list(gt.contact_links), "state": engine.status.state},
            "sim_seconds": round(sim.time, 2),
            "condition": cond.summary(),
        }
        return result
    finally:
        sim.close()


def _hold(start, sc):
    from getup_core.messages import JointRequest
    return JointRequest(start.pose, sc.hold)


def _record(trace: Trace, sim, frame, gt, status, engine) -> None:
    trace.t.append(sim.time)
    trace.pitch_imu.append(math.degrees(frame.torso_pitch))
    trace.pitch_true.append(math.degrees(gt.torso_pitch))
    i = INDEX["LHipYawPitch"]
    hist = engine.history
    lag = math.degrees(hist[-3][i] - frame.q[i]) if len(hist) >= 3 else 0.0
    trace.hyp_lag.append(lag)
    trace.state.append(status.state)
    trace.keyframe.append(status.keyframe)
    trace.motion.append(status.motion)
