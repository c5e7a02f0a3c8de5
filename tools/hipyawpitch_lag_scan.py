"""The peak HipYawPitch lag of each `lab` front_fast first attempt, methods off and on, seed by
seed: where the thesis's figure 6.1 lag (15-20 deg under load) occurs, and whether the attempts
that fail are the ones that lag (issue 9 item 6, docs/calibration.md "Figure 6.1").

    .venv/bin/python tools/hipyawpitch_lag_scan.py --seed 9000 --trials 40 --workers 2
    .venv/bin/python tools/hipyawpitch_lag_scan.py --seed 9000 --trials 100 --no-aborts

`--no-aborts`: both engines never abort, so a failing attempt goes on until the robot has fallen
(how large the lag grows once an attempt continues past its abort bound).

One line per seed: seed, then for the methods-off engine (the calibration's) and the full engine
each the first attempt's outcome, its failure class, the largest |HipYawPitch request - angle|
[deg] during it (the trace's hyp_lag, as figure 6.1 plots it) and the true torso pitch [deg] when
PushingWithArmsFromGround began (what separates the methods-off attempts that stand from the
not_risen ones, docs/calibration.md; - if it never began). Judged by ground truth.
"""
from __future__ import annotations

import argparse
import dataclasses
import functools
import multiprocessing as mp
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from getup_core.failures import PUSH_KEYFRAME  # noqa: E402
from getup_core.judging import in_attempt  # noqa: E402
from services.runner import ABLATIONS, EngineOptions, run_trial  # noqa: E402
from services.sim.factory import TrialSpec  # noqa: E402
from services.trace import Trace  # noqa: E402

ENGINES = (("methods off", EngineOptions(ablate=ABLATIONS)),
           ("methods on", EngineOptions()))


def scan(seed: int, aborts: bool = True) -> list:
    """The seed's row: per engine, the first attempt's outcome, failure class and peak lag."""
    row: list = [seed]
    for _, options in ENGINES:
        options = dataclasses.replace(options, aborts=aborts)
        trace = Trace()
        # the campaigns' trial time (not a shorter cap): a slow attempt that stands is not cut off
        r = run_trial(TrialSpec(scenario="front", seed=seed, profile="lab"), options, trace=trace)
        outcome = r["attempt_outcomes"][0]
        first = [i for i, t in enumerate(trace.t) if in_attempt(t, outcome)]  # the classifier's window
        lag = np.abs(np.array(trace.hyp_lag, dtype=float)[first])
        push = [i for i in first if (trace.keyframe_name[i] or "").startswith(PUSH_KEYFRAME)]
        push_pitch = round(float(trace.pitch_true[push[0]]), 1) if push else "-"
        row += [outcome["outcome"], outcome.get("failure_class") or "-", round(float(lag.max()), 1) if lag.size else 0.0, push_pitch]
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=9000)
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-aborts", action="store_true", help="both engines never abort")
    args = ap.parse_args()
    print("seed", *(f"{name}: outcome class peak_lag_deg push_pitch_deg" for name, _ in ENGINES), sep=" | ")
    with mp.get_context("spawn").Pool(args.workers) as pool:  # as evaluate's: no forked Bullet state
        for row in pool.imap(functools.partial(scan, aborts=not args.no_aborts), range(args.seed, args.seed + args.trials)):
            print(*row, flush=True)


if __name__ == "__main__":
    main()
