"""Campaigns: many seeded trials in parallel, with a progress bar and a summary.

`evaluate(spec, trials, workers)` runs seeds spec.seed, spec.seed+1, ... and aggregates, per
trial: success rate with a Wilson 95 % interval, success within 2 attempts, time_to_stand (mean,
p50, p95 over successful trials), time_to_start (p50, p99, max), how failed trials ended; per
attempt (the judge's outcomes, so a retry cannot hide a failed attempt): the first-attempt rate
with its interval, the attempts in all, the per-attempt rate (stood attempts over all attempts,
the thesis's 91.4 % measure), falls after standing, and the failure classes of failed attempts.
"""
from __future__ import annotations

import dataclasses
import math
import multiprocessing as mp
from collections import Counter

import numpy as np

from .engine_setup import EngineOptions
from .provenance import provenance
from .runner import run_trial
from .sim.factory import TrialSpec


def wilson(successes: int, n: int, z: float = 1.96) -> list[float]:
    """Wilson score interval for a binomial proportion."""
    if n == 0:
        return [0.0, 1.0]
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return [round(max(0.0, centre - half), 4), round(min(1.0, centre + half), 4)]


def _one(args):
    spec, options = args
    return run_trial(spec, options)


def _pct(xs, ps):
    if not xs:
        return {f"p{p}": None for p in ps}
    return {f"p{p}": round(float(np.percentile(xs, p)), 3) for p in ps}


def summarize(results: list[dict]) -> dict:
    n = len(results)
    ok = [r for r in results if r["success"]]
    attempts = [a for r in results for a in r.get("attempt_outcomes", [])]
    stood = sum(1 for a in attempts if a["outcome"] == "stood")
    first_ok = sum(1 for r in results if r.get("first_attempt_success"))
    stand = [r["time_to_stand_s"] for r in ok]
    start = [r["time_to_start_s"] for r in results if r["time_to_start_s"] is not None]
    out = {
        "trials": n, "successes": len(ok), "success_rate": round(len(ok) / n, 4) if n else 0.0,
        "ci95": wilson(len(ok), n),
        "success_within_2_attempts": sum(1 for r in ok if r["attempts"] <= 2),
        "time_to_stand_s": {"mean": round(float(np.mean(stand)), 3) if stand else None, **_pct(stand, (50, 95))},
        "time_to_start_s": {**_pct(start, (50, 99)), "max": round(float(max(start)), 3) if start else None},
        "failures": dict(Counter(r["failure"] for r in results if not r["success"])),
        "limit_violations": sum(r["limit_violations"] for r in results),
        "first_attempt_successes": first_ok,
        "first_attempt_rate": round(first_ok / n, 4) if n else 0.0,
        "first_attempt_ci95": wilson(first_ok, n),
        "attempts_total": len(attempts),
        "per_attempt_rate": round(stood / len(attempts), 4) if attempts else 0.0,
        "per_attempt_ci95": wilson(stood, len(attempts)),
        "fell_after_standing": sum(1 for a in attempts if a["outcome"] == "fell_after_standing"),
        "attempt_outcomes": dict(Counter(a["outcome"] for a in attempts)),
        "failure_classes": dict(Counter(a["failure_class"] for a in attempts if a["outcome"] != "stood")),
        "first_attempt_failure_classes": dict(Counter(r["failure_class"] for r in results if r.get("failure_class"))),
    }
    return out


def evaluate(spec: TrialSpec, trials: int, workers: int = 2, options: EngineOptions = EngineOptions(),
             progress: bool = True) -> dict:
    """`trials` seeds from spec.seed with the engine `options` describe (recorded in the summary:
    the ablations, the CoM_foot reference and a variant motion set)."""
    from tqdm import tqdm

    jobs = [(dataclasses.replace(spec, seed=spec.seed + i), options) for i in range(trials)]
    results = []
    if workers <= 1:
        it = map(_one, jobs)
        results = list(tqdm(it, total=trials, desc=spec.scenario, disable=not progress))
    else:
        ctx = mp.get_context("spawn")
        with ctx.Pool(workers) as pool:
            for r in tqdm(pool.imap(_one, jobs), total=trials, desc=spec.scenario, disable=not progress):
                results.append(r)
    results.sort(key=lambda r: r["seed"])
    return {"scenario": spec.scenario, "randomize": spec.profile, "seed": spec.seed, **options.summary(),
            **summarize(results), "provenance": provenance(spec, options, trials), "results": results}
