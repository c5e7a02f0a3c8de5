"""`nao-getup table`: the required-results campaigns (issue: 50 seeds per scenario) and their table."""
from __future__ import annotations

import json
from pathlib import Path

from .evaluate import evaluate
from .sim.factory import TrialSpec

SCENARIOS = ("front", "back", "side-left", "side-right", "front-on-arm", "back-arm-stretched", "split", "sitting",
             "fall-front", "fall-back")


def _fmt(x):
    return "-" if x is None else f"{x:.2f}"


def table(trials: int = 50, seed: int = 1000, profile: str = "none", workers: int = 2, out: str = "results",
          scenarios=SCENARIOS, ablate: tuple[str, ...] = (), solver: tuple[int, int | None] | None = None,
          physics_step: float | None = None) -> str:
    rows = ["| scenario | successes | 95 % CI | within 2 attempts | time_to_stand p50 / p95 [s] | time_to_start p99 / max [s] | failures |",
            "|---|---|---|---|---|---|---|"]
    Path(out).mkdir(parents=True, exist_ok=True)
    for sc in scenarios:
        r = evaluate(TrialSpec(scenario=sc, seed=seed, profile=profile, solver=solver, physics_step=physics_step),
                     trials, workers=workers, ablate=ablate)
        tag = (profile + ("-ablate-" + "-".join(ablate) if ablate else "")
               + (f"-solver-{solver[0]}x{solver[1] or 'adaptive'}" if solver else "")
               + (f"-step-{physics_step * 1000:g}ms" if physics_step else ""))
        Path(out, f"{tag}_{sc}.json").write_text(json.dumps(r, indent=1) + "\n")
        ts, tt = r["time_to_stand_s"], r["time_to_start_s"]
        fails = ", ".join(f"{k} {v}" for k, v in r["failures"].items()) or "-"
        rows.append(f"| {sc} | {r['successes']}/{r['trials']} | {r['ci95'][0]:.2f}-{r['ci95'][1]:.2f} | "
                    f"{r['success_within_2_attempts']} | {_fmt(ts['p50'])} / {_fmt(ts['p95'])} | "
                    f"{_fmt(tt['p99'])} / {_fmt(tt['max'])} | {fails} |")
    text = "\n".join(rows) + "\n"
    Path(out, f"table_{profile}{'_ablate' if ablate else ''}.md").write_text(text)
    return text
