"""`nao-getup bench controller`: getup_core's step time over recorded get-ups.

Frames are recorded from simulated get-ups (back and front, seed 0), then replayed through a
fresh engine, timing every `step`. The replay is open loop (the engine's requests are not fed
back), which is exactly the work it does per frame on the robot.
"""
from __future__ import annotations

import time

import numpy as np


def record(scenario: str, seed: int = 0, seconds: float = 7.0) -> list:
    from services.engine_setup import load_engine
    from services.loop import trial_loop
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    engine = load_engine()
    frames = []

    def controller(f):
        frames.append(f)
        return engine.step(f)

    robot = SimRobot()
    try:
        trial_loop(robot, TrialSpec(scenario=scenario, seed=seed), controller, int(seconds / 0.01))
        return frames
    finally:
        robot.close()


def run(repeats: int = 5) -> dict:
    from services.engine_setup import load_engine

    recordings = {s: record(s) for s in ("back", "front")}
    times_us = []
    states = set()
    for _ in range(repeats):
        for frames in recordings.values():
            engine = load_engine()
            for f in frames:
                a = time.perf_counter()
                _, st = engine.step(f)
                times_us.append((time.perf_counter() - a) * 1e6)
                states.add(st.state)
    t = np.asarray(times_us) / 1000.0
    return {"benchmark": "controller", "frames": int(t.size), "recordings": list(recordings),
            "states_seen": sorted(states), "step_ms": {"p50": round(float(np.percentile(t, 50)), 4),
                                                      "p99": round(float(np.percentile(t, 99)), 4),
                                                      "max": round(float(t.max()), 4)},
            "target_p99_ms": 0.3}
