"""One trial at several physics steps, side by side: how far each step's joint angles and torso
pitch drift from the finest step's, frame by frame (issue 9 item 7, docs/calibration.md "Numerics").

    .venv/bin/python tools/compare_physics_steps.py --scenario back --seed 9000 --profile lab

The controller is the methods-off engine (the calibration's), the same seed and the same requests
logic at every step; only the simulator's step changes. Printed every 0.1 s from the get-up's start up to --until: per step,
the largest |joint angle - finest step's| over all 25 joints [deg] and the torso pitch
[deg], and at the end each step's attempt outcomes.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from services.engine_setup import EngineOptions, load_engine  # noqa: E402
from services.loop import trial_loop  # noqa: E402
from services.robot import SimRobot  # noqa: E402
from services.runner import run_trial  # noqa: E402
from services.report import ABLATED  # noqa: E402
from services.sim.factory import TrialSpec  # noqa: E402


def trajectory(spec: TrialSpec, until: float) -> tuple[list[float], list[np.ndarray], list[float]]:
    """(times since the get-up started, measured joint angles [deg], torso pitch [deg]) every frame
    from the first frame getting up until `until` s after it. Aligned on the start because the rest
    detector that starts the get-up fires a few frames earlier or later at another step (the fall
    settles differently); compared by wall time, that shift alone looks like a 10 deg difference
    in every moving joint."""
    engine = load_engine(EngineOptions(ablate=ABLATED))
    times, qs, pitch = [], [], []
    start: list[float] = []

    def observe(k, frame, req, status, gt) -> bool:
        if not start and status.state == "getting_up":
            start.append(gt.time)
        if start:
            times.append(gt.time - start[0])
            qs.append(np.degrees(np.asarray(frame.q)))
            pitch.append(math.degrees(gt.torso_pitch))
        return bool(start) and gt.time - start[0] >= until

    trial_loop(SimRobot(), spec, engine.step, int((until + 5.0) / 0.01), observe)
    print(f"{spec.physics_step * 1000:g} ms: the get-up starts at {start[0] if start else float('nan'):.2f} s")
    return times, qs, pitch


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="back")
    ap.add_argument("--seed", type=int, default=9000)
    ap.add_argument("--profile", default="lab")
    ap.add_argument("--steps", default="0.005,0.0025,0.002,0.001", help="physics steps [s], the finest is the reference")
    ap.add_argument("--until", type=float, default=2.5, help="seconds after the get-up started compared")
    a = ap.parse_args(argv)
    steps = sorted((float(s) for s in a.steps.split(",")), reverse=True)
    runs = {s: trajectory(TrialSpec(scenario=a.scenario, seed=a.seed, profile=a.profile, physics_step=s), a.until)
            for s in steps}
    ref = runs[steps[-1]]
    n = min(len(r[0]) for r in runs.values())
    print("t since start [s]  " + "  ".join(f"{s * 1000:g} ms: max|dq| pitch" for s in steps))
    for i in range(0, n, 10):
        cells = [f"{np.max(np.abs(runs[s][1][i] - ref[1][i])):14.1f} {runs[s][2][i]:6.1f}" for s in steps]
        print(f"{ref[0][i]:17.2f}  " + "  ".join(cells))
    for s in steps:
        r = run_trial(TrialSpec(scenario=a.scenario, seed=a.seed, profile=a.profile, physics_step=s), EngineOptions(ablate=ABLATED))
        print(f"{s * 1000:g} ms:", ", ".join(o["outcome"] for o in r["attempt_outcomes"]), r.get("failure_class") or "")
    return 0


if __name__ == "__main__":
    sys.exit(main())
