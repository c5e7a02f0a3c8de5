"""Would a seed stand if the balancer knew the true CoM_foot? A diagnosis, not a method.

    .venv/bin/python tools/com_foot_oracle.py --scenario front --randomize dr 7132 7088 7037 7120

Replays each seed's trial twice, as `nao-getup run` does: once as the engine runs it, once with
the engine's CoM_foot estimate replaced by the simulator's ground truth of the same frame
(Simulator.true_com_foot). Where the second stands and the first does not, the estimate, not the
motion or the robot, is what failed (docs/methods.md, "CoM_foot"). The controller never sees
ground truth; this tool patches it in one process to ask the question.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from getup_core.engine import GetUpEngine  # noqa: E402
from services.engine_setup import EngineOptions  # noqa: E402
from services.robot import SimRobot  # noqa: E402
from services.runner import run_trial  # noqa: E402
from services.sim.factory import TrialSpec  # noqa: E402


def _outcomes(r: dict) -> str:
    out = ", ".join(a["outcome"] for a in r["attempt_outcomes"])
    aborts = "; ".join(f"{x['keyframe_name']} {x['reason']}" for x in r["aborts"])
    return out + (f" (aborts: {aborts})" if aborts else "")


def with_true_com_foot():
    """Patch SimRobot and GetUpEngine so that the engine reads the truth of the frame it is given."""
    last: dict = {}
    step, reset, estimate = SimRobot.step, SimRobot.reset, GetUpEngine.estimate_com_foot

    def keep(self, frame):
        last["cf"] = np.asarray(self.sim.true_com_foot(), float)
        return frame
    SimRobot.step = lambda self, req: keep(self, step(self, req))
    SimRobot.reset = lambda self, spec: keep(self, reset(self, spec))
    GetUpEngine.estimate_com_foot = lambda self, frame: last["cf"].copy()
    return lambda: (setattr(SimRobot, "step", step), setattr(SimRobot, "reset", reset),
                    setattr(GetUpEngine, "estimate_com_foot", estimate))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("seeds", type=int, nargs="+")
    ap.add_argument("--scenario", default="front")
    ap.add_argument("--randomize", default="dr")
    a = ap.parse_args(argv)
    for seed in a.seeds:
        spec = TrialSpec(scenario=a.scenario, seed=seed, profile=a.randomize)
        engine_run = run_trial(spec, EngineOptions())
        undo = with_true_com_foot()
        try:
            oracle_run = run_trial(spec, EngineOptions())
        finally:
            undo()
        print(f"seed {seed}: estimate: {_outcomes(engine_run)} | true CoM_foot: {_outcomes(oracle_run)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
