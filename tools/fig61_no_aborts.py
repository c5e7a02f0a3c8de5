"""Figure 6.1 for one seed with the methods (the engine as it is) and without them *and without the
aborts*, so that a failing attempt goes on until the robot has fallen: how the HipYawPitch lag
grows when the torso is too far forward and the joint cannot close under the body's weight (the
thesis's mode, figures 6.1 and 6.3; docs/calibration.md, "Figure 6.1").

    .venv/bin/python tools/fig61_no_aborts.py --seed 9031 --out docs/fig61_lab_front_no_aborts.png

`tools/hipyawpitch_lag_scan.py --no-aborts` lists the seeds and their peak lags.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from services.plot import plot_traces  # noqa: E402
from services.runner import ABLATIONS, EngineOptions, run_trial  # noqa: E402
from services.sim.factory import TrialSpec  # noqa: E402
from services.trace import Trace  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=9031)
    ap.add_argument("--profile", default="lab")
    ap.add_argument("--out", default="docs/fig61_lab_front_no_aborts.png")
    args = ap.parse_args()
    spec = TrialSpec(scenario="front", seed=args.seed, profile=args.profile)
    columns = []
    for options, name in ((EngineOptions(), "with the methods"),
                          (EngineOptions(ablate=ABLATIONS, aborts=False), "methods and aborts off")):
        trace = Trace()
        r = run_trial(spec, options, trace=trace)
        first = r["attempt_outcomes"][0]
        columns.append((trace, f"{name} (first attempt: {first['outcome']}"
                               f"{', ' + first['failure_class'] if first.get('failure_class') else ''})"))
        print(name, first["outcome"], first.get("failure_class"), flush=True)
    plot_traces(columns, args.out, title=f"front seed {args.seed} ({args.profile})")
    print(args.out)


if __name__ == "__main__":
    main()
