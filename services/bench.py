"""Benchmarks (not tests): the simulator's real-time factor and the controller's step time.

Figures are percentiles over many frames; run them on a quiet machine and repeat, they are
not assertions.
"""
from __future__ import annotations

import platform
import time

import numpy as np


def _pct(xs, ps=(50, 99)) -> dict:
    a = np.asarray(xs, float)
    out = {f"p{p}": round(float(np.percentile(a, p)), 4) for p in ps}
    out["max"] = round(float(a.max()), 4)
    return out


def _pin_one_core() -> int | None:
    """Run on one core (the target is 'one robot on one core'); returns the core or None."""
    import os

    try:
        core = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {core})
        return core
    except (AttributeError, OSError):
        return None


def bench_sim(seconds: float = 10.0, scenario: str = "fall-front", seed: int = 0, repeats: int = 5) -> dict:
    """One robot, in lockstep, on one core: a standing robot is pushed over and lies; the frames
    are contact-rich (falling, impacts, lying on the floor with joints held). Repeated, because
    this VM's neighbours make single runs swing by +-30 %."""
    from getup_core.messages import JointRequest
    from services.sim import scenarios as S
    from services.sim.factory import TrialSpec, build
    from services.sim.simulator import PHYSICS_STEP, SOLVER_ITERATIONS

    core = _pin_one_core()
    rtfs, step_ms = [], []
    for r in range(repeats):
        sim, start, _ = build(TrialSpec(scenario=scenario, seed=seed + r))
        try:
            req = JointRequest(start.pose, S.get(scenario).hold)
            frames = int(round(seconds / 0.01))
            t0 = time.perf_counter()
            for _ in range(frames):
                a = time.perf_counter()
                sim.step(req)
                step_ms.append((time.perf_counter() - a) * 1e3)
            rtfs.append(seconds / (time.perf_counter() - t0))
        finally:
            sim.close()
    return {"benchmark": "sim", "scenario": scenario, "simulated_seconds_per_run": seconds, "runs": repeats,
            "real_time_factor_median": round(float(np.median(rtfs)), 2),
            "real_time_factor_runs": [round(x, 2) for x in rtfs],
            "real_time_factor_of_median_frame": round(10.0 / float(np.median(step_ms)), 2),
            "frame_step_ms": _pct(step_ms), "pinned_core": core,
            "physics_step_s": PHYSICS_STEP, "solver_iterations": SOLVER_ITERATIONS,
            "target_real_time_factor": 15.0, "python": platform.python_version(), "machine": platform.machine()}


def bench_physics(seconds: float = 4.0) -> dict:
    """Why the physics step is 5 ms: the same lying and falling trials at 2, 5 and 10 ms.

    'chatter' is the largest per-joint RMS joint velocity [rad/s] over the last 3 s, while the
    robot lies (or has fallen) and holds its pose: an honest contact model keeps it near zero.
    """
    from getup_core.messages import JointRequest
    from services.sim import scenarios as S
    from services.sim.factory import TrialSpec, build

    rows = []
    for dt in (0.002, 0.005, 0.01):
        for scenario in ("back", "front", "fall-front"):
            sim, start, _ = build(TrialSpec(scenario=scenario, seed=3, physics_step=dt))
            try:
                req = JointRequest(start.pose, S.get(scenario).hold)
                frames = int(round(seconds / 0.01))
                qd = []
                t0 = time.perf_counter()
                for k in range(frames):
                    sim.step(req)
                    if k >= frames - 300:
                        qd.append(sim.joint_states()[1])
                wall = time.perf_counter() - t0
                gt = sim.ground_truth()
                rms = np.sqrt((np.asarray(qd) ** 2).mean(0))
                rows.append({"physics_step_s": dt, "scenario": scenario, "real_time_factor": round(seconds / wall, 2),
                             "chatter_rad_s": round(float(rms.max()), 3),
                             "final_pitch_deg": round(float(np.degrees(gt.torso_pitch)), 1),
                             "final_height_m": round(float(gt.torso_position[2]), 3)})
            finally:
                sim.close()
    return {"benchmark": "physics", "rows": rows}


def bench_controller() -> dict:
    from services import bench_controller as bc

    return bc.run()
