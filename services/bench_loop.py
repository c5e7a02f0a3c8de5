"""`nao-getup bench loop`: the sensor-to-request latency and late frames in real time.

A router, the simulator service in real-time mode (100 Hz against the wall clock) for N robots
and one controller process per robot, on this machine, for S seconds; no supervisor, monitor or
recording, so the figure is the loop's own. The robots lie front and back in turn and are pushed
over again a while after they stand (`--falls random`), so the controllers run get-ups, not idle
stands. Latency: from the simulator's send of frame k to its receipt of the request echoing k.
A frame is late when it was published after its 10 ms slot or its answer had not arrived by the
next tick (services/simulator_service.py).
"""
from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from . import up


def run(robots: int, seconds: float, seed: int = 0) -> dict:
    from .bench import reference_loop_ms

    ref = reference_loop_ms()
    with tempfile.TemporaryDirectory(prefix="nao-bench-loop-") as d:
        system = up.build(robots, Path(d), falls="random", monitor=False, record=False, supervisor=False,
                          truth_detail=False, seed=seed)
        t0 = time.monotonic()
        summary = up.run(system, seconds + 3.0, quiet=True)  # about 3 s of start-up before frames flow
        wall = time.monotonic() - t0
    loop = summary["loop"]
    frames = loop.get("frames") or 0
    return {"benchmark": "loop", "robots": robots, "seconds": seconds, "wall_s": round(wall, 1),
            "cpus": os.cpu_count(), "frames": frames, "latency_ms": loop.get("latency_ms"),
            "late_frames": loop.get("late_frames"), "missed_requests": loop.get("missed_requests"),
            "late_share": loop.get("late_share"), "per_robot": loop.get("per_robot"),
            "controller_step_ms": {k: (v or {}).get("step_ms") for k, v in summary["controllers"].items()},
            "restarts": summary["restarts"], "reference_loop_ms": {"before": ref, "after": reference_loop_ms()}}
