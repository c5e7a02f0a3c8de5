"""One get-up trial in one process: simulator and controller in lockstep, judged by ground truth.

The judge (getup_core/judging.py) is fed the simulator's ground truth and the controller's status
every frame and gives every attempt an outcome; the failure classifier (getup_core/failures.py)
names the mode of every failed attempt from its frames. Success is never the controller's opinion
of itself.
"""
from __future__ import annotations

import math
from pathlib import Path

from getup_core.compensation import lag
from getup_core.failures import AttemptFrames
from getup_core.joints import INDEX
from getup_core.judging import Judge, JudgeConfig

from .sim import scenarios as S
from .engine_setup import ABLATIONS, EngineOptions, load_engine  # noqa: F401  (re-exported)
from .loop import trial_loop
from .trace import Trace, keyframe_ends  # noqa: F401  (re-exported)
from .robot import SimRobot
from .sim.factory import TrialSpec

MAX_SECONDS = 35.0  # the judge decides sooner: a stand within 20 s, its 1 s hold and the 3 s watch


def _failure_class(gt, status) -> str:
    """What the robot is doing at the end of a failed trial (coarse; per attempt: failure classes)."""
    p, r = math.degrees(gt.torso_pitch), math.degrees(gt.torso_roll)
    if status.state == "help":
        return "gave_up"
    cls = S.orientation_class(p, r)
    if cls in ("front", "back"):
        return f"lying_{cls}"
    if cls in ("left", "right"):
        return "lying_side"
    if gt.torso_position[2] < JudgeConfig().hold_height:
        return "not_up"  # sitting, squatting or kneeling at the end
    return "not_stable"


def run_trial(spec: TrialSpec, options: EngineOptions = EngineOptions(), trace: Trace | None = None,
              snapshots: str | None = None, max_seconds: float = MAX_SECONDS) -> dict:
    """One trial of `spec` with the engine `options` describe (ablations, aborts, motion set...)."""
    engine = load_engine(options)
    robot = SimRobot()
    limits = engine.limits
    sc = S.get(spec.scenario)
    judge = Judge(start="standing" if sc.name == "standing" else ("falling" if sc.is_fall else "lying"))
    frames = AttemptFrames()
    shots: list[Path] = []
    violations = 0
    if snapshots:
        from .sim.render import SNAPSHOT_EVERY_FRAMES, contact_sheet, sheet_path, snapshot

    def observe(k, frame, req, status, gt) -> bool:
        nonlocal violations
        violations += limits.violations(req.angles)
        judge.step(gt, status)
        frames.add(gt, frame, req, status)
        if trace is not None:
            _record(trace, robot.sim, frame, gt, status, engine)
        if snapshots and k % SNAPSHOT_EVERY_FRAMES == 0:
            label = f"{spec.scenario} t={robot.sim.time:.2f}s {status.state} {status.motion or ''} {status.keyframe_name or ''}"
            shots.append(snapshot(robot.sim, Path(snapshots) / f"{spec.scenario}_{k:05d}.png", label=label))
        return judge.done

    try:
        trial_loop(robot, spec, engine.step, int(max_seconds / 0.01), observe)
        if shots:  # drawn after the loop, so the sheet changes no trial
            contact_sheet(shots, sheet_path(snapshots, spec.scenario))
        sim, cond = robot.sim, robot.condition
        judge.finish()
        outcomes = frames.name(judge.outcomes())
        gt = sim.ground_truth()
        success = judge.success
        result = {
            "scenario": spec.scenario, "seed": spec.seed, "randomize": spec.profile,
            "slope_deg": cond.slope_deg, "friction": cond.friction, "ablate": list(options.ablate),
            "solver": [sim.cfg.solver_iterations, sim.cfg.solver_inner_iterations or "adaptive"],
            "solver_boosted_share": round(sim.boosted_steps / max(1, sim.physics_steps), 3),
            "physics_step_s": sim.cfg.physics_step,
            "success": success,
            "attempts": len(outcomes),
            "first_attempt_success": bool(outcomes) and outcomes[0]["outcome"] == "stood",
            "attempt_outcomes": outcomes,
            "failure_class": None if not outcomes or outcomes[0]["outcome"] == "stood" else outcomes[0]["failure_class"],
            "time_to_start_s": judge.time_to_start(),
            "time_to_stand_s": judge.time_to_stand(),
            "motions": [m for _, m in engine.log_motions],
            "aborts": list(engine.log_aborts),
            "failure": None if success else ("never_started" if judge.t_first is None else _failure_class(gt, engine.status)),
            "limit_violations": violations,
            "frame_errors": engine.status.frame_errors,
            "final": {"height_m": round(float(gt.torso_position[2]), 3),
                      "pitch_deg": round(math.degrees(gt.torso_pitch), 1),
                      "roll_deg": round(math.degrees(gt.torso_roll), 1),
                      "contact_links": list(gt.contact_links), "state": engine.status.state},
            "final_temperature_C": {name: int(round(float(sim.act.temperature[INDEX[name]])))
                                  for name in ("LKneePitch", "RKneePitch", "LAnklePitch", "RAnklePitch", "LHipYawPitch")},
            "sim_seconds": round(sim.time, 2),
            "condition": cond.summary(),
        }
        return result
    finally:
        robot.close()


def _record(trace: Trace, sim, frame, gt, status, engine) -> None:
    trace.t.append(sim.time)
    trace.pitch_imu.append(math.degrees(frame.torso_pitch))
    trace.pitch_true.append(math.degrees(gt.torso_pitch))
    hyp = lag(engine.history, frame.q, "LHipYawPitch")  # as compensation sees it
    trace.hyp_lag.append(0.0 if hyp is None else hyp)
    trace.state.append(status.state)
    trace.keyframe.append(status.keyframe)
    trace.motion.append(status.motion)
    trace.keyframe_name.append(status.keyframe_name)
    trace.attempt.append(status.attempt)
    trace.com_foot.append(tuple(float(v) for v in engine.estimate_com_foot(frame)))  # the balancer's estimate
    trace.com_foot_true.append(tuple(float(v) for v in sim.true_com_foot()))
    trace.setpoint.append(tuple(float(v) for v in engine.balancer.setpoint))
    trace.balance_out.append(status.balance_out)
    trace.crossing.append(engine.crossing if status.state == "getting_up" else None)
    trace.hip_comp.append(status.hip_comp)
