"""The abort bounds from data (MISSION 3.4, issue 10 item 5): how each keyframe's torso bound
separates attempts that stood from attempts that failed.

Trials run with the aborts switched off (the bounds are still evaluated every frame), so every
first attempt plays to its end and the judge (ground truth) says whether it stood. Per bound:
- false aborts: first attempts that stood, but whose torso crossed this bound first (the bound
  would have aborted a get-up that was going to succeed);
- caught: failed first attempts whose torso crossed this bound first (an abort, as intended);
- missed falls (per motion): failed first attempts that never crossed a bound.
Also, per keyframe end, the torso pitch range over the attempts that stood, which is where a bound
may sit without a false abort.

    nao-getup bounds --scenario front --randomize lab --trials 100 [--json FILE]
"""
from __future__ import annotations

import dataclasses
import multiprocessing as mp
from collections import Counter, defaultdict

from .runner import EngineOptions, Trace, keyframe_ends, run_trial
from .sim.factory import TrialSpec


def _one(args):
    spec, options = args
    tr = Trace()
    r = run_trial(spec, dataclasses.replace(options, aborts=False), trace=tr)
    return r, tr


def first_attempt(result: dict, tr: Trace) -> dict | None:
    """The first attempt's outcome, its first crossing (bound key or None) and its keyframe-end pitches."""
    if not result["attempt_outcomes"]:
        return None
    a = result["attempt_outcomes"][0]
    first = next((c.split(": ")[0] for t, c in zip(tr.t, tr.crossing) if c and t <= a["end"] + 1e-6), None)
    ends = {f"{motion}/{keyframe}": tr.pitch_imu[i] for i, motion, _, keyframe in keyframe_ends(tr, a["end"])}
    return {"stood": a["outcome"] == "stood", "motion": a["motion"], "first_crossing": first, "ends": ends,
            "seed": result["seed"]}


def study(spec: TrialSpec, trials: int, workers: int = 2, options: EngineOptions = EngineOptions()) -> dict:
    """The bounds' false aborts and missed falls over `trials` seeds, run with aborts off."""
    jobs = [(dataclasses.replace(spec, seed=spec.seed + i), options) for i in range(trials)]
    attempts = []
    ctx = mp.get_context("spawn")
    with ctx.Pool(workers) as pool:
        for r, tr in pool.imap(_one, jobs):
            a = first_attempt(r, tr)
            if a is not None:
                attempts.append(a)
    false_aborts = Counter(a["first_crossing"] for a in attempts if a["stood"] and a["first_crossing"])
    caught = Counter(a["first_crossing"] for a in attempts if not a["stood"] and a["first_crossing"])
    missed = [a["seed"] for a in attempts if not a["stood"] and not a["first_crossing"]]
    pitch = defaultdict(list)
    for a in attempts:
        if a["stood"]:
            for k, v in a["ends"].items():
                pitch[k].append(v)
    bounds = sorted(set(false_aborts) | set(caught))
    return {"scenario": spec.scenario, "randomize": spec.profile, "seed": spec.seed, "trials": trials,
            "ablate": list(options.ablate), "first_attempts": len(attempts),
            "stood": sum(a["stood"] for a in attempts), "failed": sum(not a["stood"] for a in attempts),
            "bounds": {b: {"false_aborts": false_aborts.get(b, 0), "caught": caught.get(b, 0)} for b in bounds},
            "false_aborts_total": sum(false_aborts.values()), "caught_total": sum(caught.values()),
            "missed_falls": len(missed), "missed_fall_seeds": missed,
            "stood_pitch_at_keyframe_end": {k: {"min": round(min(v), 1), "max": round(max(v), 1), "n": len(v)}
                                            for k, v in sorted(pitch.items())}}


def format_table(out: dict) -> str:
    lines = [f"{out['scenario']} on {out['randomize']}, {out['trials']} trials from seed {out['seed']}, aborts off: "
             f"{out['stood']} first attempts stood, {out['failed']} failed; false aborts {out['false_aborts_total']}, "
             f"caught {out['caught_total']}, missed falls {out['missed_falls']}",
             "", "| bound (motion/keyframe) | false aborts | caught |", "|---|---|---|"]
    for b, v in out["bounds"].items():
        lines.append(f"| {b} | {v['false_aborts']} | {v['caught']} |")
    return "\n".join(lines) + "\n"
