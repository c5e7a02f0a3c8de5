"""What a physics step costs in wall time: the same trial run alternately at two steps in one
process, so that the machine's drift hits both alike (docs/benchmarks.md, "The 2.5 ms step").

    .venv/bin/python tools/physics_step_cost.py --scenario back --seed 7 --pairs 3

Prints the seconds per trial at each step and their ratio, pair by pair. The trial is the whole
closed loop (simulator, controller, judge), as a campaign runs it; `nao-getup bench sim` gives
the simulator's own real-time factor at the default step.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from services.runner import run_trial  # noqa: E402
from services.sim.factory import TrialSpec  # noqa: E402


def seconds(scenario: str, seed: int, step: float) -> float:
    start = time.perf_counter()
    run_trial(TrialSpec(scenario=scenario, seed=seed, physics_step=step))
    return time.perf_counter() - start


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="back")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--steps", default="0.005,0.0025", help="the reference step, then the one costed [s]")
    args = ap.parse_args()
    ref, new = (float(x) for x in args.steps.split(","))
    seconds(args.scenario, args.seed, ref)  # warm up: imports, numba, Bullet's caches
    for _ in range(args.pairs):
        a, b = seconds(args.scenario, args.seed, ref), seconds(args.scenario, args.seed, new)
        print(f"{ref * 1000:g} ms {a:.2f} s, {new * 1000:g} ms {b:.2f} s, ratio {b / a:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
