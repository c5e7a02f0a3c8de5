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


def bench_sim(seconds: float = 20.0, scenario: str = "fall-front", seed: int = 0) -> dict:
    """One robot, in lockstep, one core: a standing robot is pushed over and lies; the frames
    are contact-rich (falling, impacts, lying on the floor with joints held)."""
    from getup_core.messages import JointRequest
    from services.sim import scenarios as S
    from services.sim.factory import TrialSpec, build
    from services.sim.simulator import PHYSICS_STEP, SOLVER_ITERATIONS

    sim, start, _ = build(TrialSpec(scenario=scenario, seed=seed))
    try:
        req = JointRequest(start.pose, S.get(scenario).hold)
        frames = int(round(seconds / 0.01))
        step_ms = []
        t0 = time.perf_counter()
        for _ in range(frames):
            a = time.perf_counter()
            sim.step(req)
            step_ms.append((time.perf_counter() - a) * 1e3)
        wall = time.perf_counter() - t0
    finally:
        sim.close()
    return {"benchmark": "sim", "scenario": scenario, "simulated_seconds": seconds,
            "real_time_factor": round(seconds / wall, 2), "frame_step_ms": _pct(step_ms),
            "physics_step_s": PHYSICS_STEP, "solver_iterations": SOLVER_ITERATIONS,
            "target_real_time_factor": 15.0, "python": platform.python_version(), "machine": platform.machine()}


def bench_controller() -> dict:
    from services import bench_controller as bc

    return bc.run()
