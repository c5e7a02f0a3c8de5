"""`nao-getup bench controller`: getup_core's step time over recorded get-ups.

Frames are recorded from simulated get-ups (back and front, seed 0), then replayed through a
fresh engine, timing every `step`. The replay is open loop (the engine's requests are not fed
back), which is exactly the work it does per frame on the robot.

Two figures: `step_ms`, the replay back to back (hot caches: the code's own cost), and
`paced_step_ms`, where every PACE_EVERY-th step follows a 10 ms sleep as in the 100 Hz service
and only those steps are timed. On this VM a step after 10 ms idle costs several times a hot one
(caches and the idle vCPU), and that is the cost the controller service pays on every frame.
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


PACE_S = 0.01  # the frame period the service idles between steps
PACE_EVERY = 2  # time every other step, after a PACE_S sleep (the others keep the engine's timeline)


def paced(recordings: dict) -> np.ndarray:
    """Step times [ms] of every PACE_EVERY-th frame, each after a PACE_S sleep: the service's case."""
    from services.engine_setup import load_engine

    out = []
    for frames in recordings.values():
        engine = load_engine()
        for k, f in enumerate(frames):
            if k % PACE_EVERY:
                engine.step(f)
                continue
            time.sleep(PACE_S)
            a = time.perf_counter()
            engine.step(f)
            out.append((time.perf_counter() - a) * 1e3)
    return np.asarray(out)


def run(repeats: int = 5) -> dict:
    from services.bench import _pct, host, reference_loop_ms
    from services.engine_setup import load_engine

    ref = reference_loop_ms()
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
    tp = paced(recordings)
    return {"benchmark": "controller", "frames": int(t.size), "recordings": list(recordings),
            "states_seen": sorted(states), "step_ms": _pct(t),
            "paced_frames": int(tp.size), "paced_step_ms": _pct(tp), "target_p99_ms": 0.3,
            "host": host(), "reference_loop_ms": {"before": ref, "after": reference_loop_ms()}}
