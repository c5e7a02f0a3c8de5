"""Would a seed stand if the engine knew the truth? A diagnosis, not a method.

    .venv/bin/python tools/truth_oracle.py --scenario front --randomize dr 7132 7088 7037 7120
    .venv/bin/python tools/truth_oracle.py --oracle angles --randomize dr --seed 7000 --trials 200

Replays each seed's trial twice, as `nao-getup run` does: once as the engine runs it, once with
one of the engine's estimates replaced by the simulator's ground truth of the same frame:
- `com_foot` (the default): the balancer's CoM_foot estimate (Simulator.true_com_foot);
- `angles`: the frame's fused torso pitch and roll (Simulator.true_angles), for everything the
  engine reads them for: conditions and waits, abort bounds, fall and rest decisions, and the
  balancer's CoM_foot where the soles are not its reference;
- `angles_decisions`: the same, except that the balancer's CoM_foot keeps the fused angles.
Where the oracle run stands and the engine's does not, that estimate, not the motion or the
robot, is what failed (docs/methods.md, "CoM_foot" and "The dr front's tip-backs and the tilt
estimate"). The controller never sees ground truth; this tool patches it in one process to ask
the question. With --trials, seeds SEED..SEED+TRIALS-1 run on --workers processes and a last
line counts the first attempts that stood each way.
"""
from __future__ import annotations

import argparse
import dataclasses
import multiprocessing as mp
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from getup_core.engine import GetUpEngine  # noqa: E402
from services.engine_setup import EngineOptions  # noqa: E402
from services.robot import SimRobot  # noqa: E402
from services.runner import run_trial  # noqa: E402
from services.sim.factory import TrialSpec  # noqa: E402

ORACLES = ("com_foot", "angles", "angles_decisions")


def _outcomes(r: dict) -> str:
    out = ", ".join(a["outcome"] for a in r["attempt_outcomes"])
    aborts = "; ".join(f"{x['keyframe_name']} {x['reason']}" for x in r["aborts"])
    return out + (f" (aborts: {aborts})" if aborts else "")


def _patch(on_frame, estimate=None):
    """Route every frame SimRobot returns through on_frame(robot, frame) (and, if given, replace
    GetUpEngine.estimate_com_foot); returns the function that undoes both."""
    step, reset, original = SimRobot.step, SimRobot.reset, GetUpEngine.estimate_com_foot
    SimRobot.step = lambda self, req: on_frame(self, step(self, req))
    SimRobot.reset = lambda self, spec: on_frame(self, reset(self, spec))
    if estimate is not None:
        GetUpEngine.estimate_com_foot = estimate
    return lambda: (setattr(SimRobot, "step", step), setattr(SimRobot, "reset", reset),
                    setattr(GetUpEngine, "estimate_com_foot", original))


def with_true_com_foot():
    """Patch SimRobot and GetUpEngine so that the engine reads the truth of the frame it is given."""
    last: dict = {}

    def keep(robot, frame):
        last["cf"] = np.asarray(robot.sim.true_com_foot(), float)
        return frame
    return _patch(keep, lambda self, frame: last["cf"].copy())


def with_true_angles(decisions_only: bool = False, fused: dict | None = None):
    """Patch SimRobot so that every frame carries the simulator's true torso pitch and roll in
    place of the fused ones; with decisions_only, GetUpEngine's CoM_foot estimate is handed the
    fused angles back (the frame it sees is otherwise the true-angle one). `fused` (optional, the
    caller's dict) receives the last frame's fused (pitch, roll) as "angles"."""
    estimate = GetUpEngine.estimate_com_foot
    fused = {} if fused is None else fused

    def swap(robot, frame):
        fused["angles"] = (frame.torso_pitch, frame.torso_roll)
        p, r = robot.sim.true_angles()
        return dataclasses.replace(frame, torso_pitch=float(p), torso_roll=float(r))

    def fused_estimate(self, frame):
        p, r = fused["angles"]
        return estimate(self, dataclasses.replace(frame, torso_pitch=p, torso_roll=r))
    return _patch(swap, fused_estimate if decisions_only else None)


PATCHES = {"com_foot": with_true_com_foot, "angles": with_true_angles,
           "angles_decisions": lambda: with_true_angles(decisions_only=True)}


def compare(job: tuple) -> tuple[int, dict, dict]:
    """(seed, the engine's trial, the oracle's trial) for one (spec, oracle, options) job."""
    spec, oracle, options = job
    engine_run = run_trial(spec, options)
    undo = PATCHES[oracle]()
    try:
        oracle_run = run_trial(spec, options)
    finally:
        undo()
    return spec.seed, engine_run, oracle_run


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("seeds", type=int, nargs="*")
    ap.add_argument("--scenario", default="front")
    ap.add_argument("--randomize", default="dr")
    ap.add_argument("--oracle", default="com_foot", choices=ORACLES)
    ap.add_argument("--seed", type=int, default=None, help="with --trials: the first of a block of seeds")
    ap.add_argument("--trials", type=int, default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--motions", default=None, metavar="DIR", help="another motion set than motions/")
    a = ap.parse_args(argv)
    seeds = list(a.seeds)
    if a.trials is not None:
        first = 1000 if a.seed is None else a.seed
        seeds += list(range(first, first + a.trials))
    if not seeds:
        print("truth_oracle: give seeds, or --seed and --trials", file=sys.stderr)
        return 2
    if a.motions is not None and not Path(a.motions).is_dir():
        print(f"truth_oracle: --motions {a.motions}: no such directory", file=sys.stderr)
        return 2
    options = EngineOptions(motions_dir=a.motions)
    jobs = [(TrialSpec(scenario=a.scenario, seed=s, profile=a.randomize), a.oracle, options) for s in seeds]
    stood = [0, 0]
    with mp.get_context("spawn").Pool(max(1, min(a.workers, len(jobs)))) as pool:
        try:
            for seed, engine_run, oracle_run in pool.imap(compare, jobs):
                stood[0] += bool(engine_run["first_attempt_success"])
                stood[1] += bool(oracle_run["first_attempt_success"])
                print(f"seed {seed}: estimate: {_outcomes(engine_run)} | true {a.oracle}: {_outcomes(oracle_run)}",
                      flush=True)
        except (KeyError, ValueError) as e:  # an unknown scenario or profile, a bad motion file
            print(f"truth_oracle: {e}", file=sys.stderr)
            return 2
    print(f"first attempts stood: {stood[0]} of {len(jobs)} as the engine runs, {stood[1]} of {len(jobs)} "
          f"with the true {a.oracle}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
