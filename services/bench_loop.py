"""`nao-getup bench loop`: the sensor-to-request latency and late frames in real time.

A router, the simulator service in real-time mode (100 Hz against the wall clock) for N robots
and one controller process per robot, on this machine, for S seconds; no supervisor, monitor or
recording, so the figure is the loop's own. The robots lie front and back in turn and are pushed
over again a while after they stand (`--falls random`), so the controllers run get-ups, not idle
stands. Latency: from the simulator's send of frame k to its receipt of the request echoing k.
A frame is late when it was published after its 10 ms slot or its answer had not arrived by the
next tick (services/simulator_service.py).

A canary process runs beside it, sleeping 1 ms at a time and noting every gap over 5 ms: a stall
of the machine (this VM's hypervisor or neighbours), not of the services. `machine_stalls` counts
them and how many of the listed late frames fell in or just after one.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

from . import up


CANARY = """
import json, sys, time
end = time.monotonic() + float(sys.argv[1]); prev = time.monotonic(); gaps = []
while prev < end:
    time.sleep(0.001)
    now = time.monotonic()
    if now - prev > 0.005:
        gaps.append((prev, now))
    prev = now
print(json.dumps(gaps))
"""


def _explained(late: list, gaps: list, before: float = 0.02, after: float = 0.1) -> int:
    """Late frames that fall in or just after a stall the canary saw (a stall of the machine: the
    canary is another process that only sleeps 1 ms at a time)."""
    return sum(1 for x in late if any(a - before <= x[3] <= b + after for a, b in gaps))


def run(robots: int, seconds: float, seed: int = 0, sim_processes: int = 1, pipeline: bool = True,
        rt_priority: int | None = None) -> dict:
    import json
    import subprocess
    import sys

    from .bench import host, reference_loop_ms

    ref = reference_loop_ms()
    with tempfile.TemporaryDirectory(prefix="nao-bench-loop-") as d:
        system = up.build(robots, Path(d), falls="random", monitor=False, record=False, supervisor=False,
                          truth_detail=False, seed=seed, sim_processes=sim_processes, pipeline=pipeline,
                          rt_priority=rt_priority)
        canary = subprocess.Popen([sys.executable, "-c", CANARY, str(seconds + 5.0)], stdout=subprocess.PIPE, text=True)
        t0 = time.monotonic()
        summary = up.run(system, seconds + 3.0, quiet=True)  # about 3 s of start-up before frames flow
        wall = time.monotonic() - t0
        gaps = json.loads(canary.communicate(timeout=30)[0] or "[]")
    loop = summary["loop"]
    frames = loop.get("frames") or 0
    late = [x for v in (loop.get("per_robot") or {}).values() for x in (v.get("first_late") or [])]
    for v in (loop.get("per_robot") or {}).values():
        v["first_late"] = [x[:3] for x in (v.get("first_late") or [])[:20]]
    return {"benchmark": "loop", "robots": robots, "sim_processes": sim_processes, "pipeline": pipeline,
            "rt_priority": rt_priority, "seconds": seconds, "wall_s": round(wall, 1),
            "host": host(), "frames": frames, "latency_ms": loop.get("latency_ms"),
            "late_frames": loop.get("late_frames"), "missed_requests": loop.get("missed_requests"),
            "late_share": loop.get("late_share"), "lost_frames": loop.get("lost_frames"),
            "lost_share": loop.get("lost_share"),
            "machine_stalls": {"count": len(gaps), "max_ms": round(max((b - a for a, b in gaps), default=0) * 1e3, 1),
                               "over_10ms": sum(1 for a, b in gaps if b - a > 0.01),
                               "late_or_missed_listed": len(late), "of_which_during_a_stall": _explained(late, gaps)},
            "per_robot": loop.get("per_robot"),
            "controller_step_ms": {k: (v or {}).get("step_ms") for k, v in summary["controllers"].items()},
            "restarts": summary["restarts"], "cpu": summary.get("cpu"),
            "reference_loop_ms": {"before": ref, "after": reference_loop_ms()}}


def headline(out: dict) -> str:
    """The run in one line, after its JSON: what a reader compares between runs."""
    from .up import format_cpu

    lat = out.get("latency_ms") or {}
    lost = out.get("lost_share")
    line = (f"bench loop: {out['robots']} robot(s) in {out['sim_processes']} simulator process(es)"
            + ("" if out.get("pipeline", True) else " (no pipeline)")
            + (f" (--rt-priority {out['rt_priority']})" if out.get("rt_priority") is not None else "") + ", "
            f"{out['frames']} frames in a {out['seconds']:g} s run; latency p50 {lat.get('p50')} / p99 {lat.get('p99')} ms; "
            f"late {out['late_frames']}, missed {out['missed_requests']}, lost {out['lost_frames']}"
            + (f" ({100 * lost:.2f} %)" if lost is not None else ""))
    cpu = format_cpu(out.get("cpu"))
    return line + (f"; CPU {cpu}" if cpu else "")


TARGET_LATE_SHARE = 0.001  # issue 11: "< 0.1 % late frames" (late or missed, of all frames)


def capacity(max_robots: int, seconds: float, sim_processes: int = 1, seed: int = 0, progress=None,
             pipeline: bool = True, rt_priority: int | None = None) -> dict:
    """How many robots this machine runs in real time: `run` with 1, 2, ... robots (each with
    min(sim_processes, robots) simulator processes) until a run misses the target, so the answer
    to "how many can" is measured, not estimated. One run per count: the VM's hour moves it, so
    the answer holds for the hour it was measured in (`reference_loop_ms` in every run)."""
    runs = []
    best = 0
    for n in range(1, max_robots + 1):
        out = run(n, seconds, seed=seed, sim_processes=min(sim_processes, n), pipeline=pipeline, rt_priority=rt_priority)
        met = out["late_share"] is not None and out["late_share"] < TARGET_LATE_SHARE
        runs.append({"robots": n, "sim_processes": out["sim_processes"], "met": met, "late_share": out["late_share"],
                     "lost_share": out["lost_share"], "latency_ms": out["latency_ms"],
                     "cpu_cores": (out.get("cpu") or {}).get("total_cores"), "machine_stalls": out["machine_stalls"],
                     "reference_loop_ms": out["reference_loop_ms"]})
        if progress is not None:
            progress(headline(out) + ("" if met else f"  -> misses the target ({TARGET_LATE_SHARE:.1%} late)"))
        if not met:
            break
        best = n
    return {"benchmark": "loop capacity", "seconds": seconds, "sim_processes": sim_processes, "pipeline": pipeline,
            "rt_priority": rt_priority,
            "target_late_share": TARGET_LATE_SHARE, "robots_in_real_time": best, "runs": runs,
            "host": out["host"]}

