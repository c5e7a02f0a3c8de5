"""The balancer's setpoints from runs, as the thesis set them (MISSION 3.6).

For every keyframe with a balance block, the setpoint is the CoM_foot (the controller's own
estimate, kinematics.py) at the keyframe's end, averaged over the first attempts that stood, then
shifted a little in the direction the CoM moves: forward while it moves forward from the previous
keyframe's end, backward while it moves back. Mirrored runs are mirrored back (y negated), so a
motion's left and right runs pool.

    nao-getup setpoints --scenario front --motion front_fast --randomize lab --trials 40 [--write]

The runs use the engine as configured by --ablate (default: the balancer off, so the setpoints
describe the motion itself, not the balancer's last guess). Without --write it prints the table.
"""
from __future__ import annotations

import dataclasses
import math
import multiprocessing as mp
from collections import defaultdict
from pathlib import Path

import numpy as np
import yaml

from . import motion_loader
from .runner import Trace, keyframe_ends, run_trial
from .sim.factory import TrialSpec

SHIFT_MM = 5.0  # the thesis: "shifted slightly"; this many mm in the direction of motion


def _one(args):
    spec, ablate = args
    tr = Trace()
    r = run_trial(spec, ablate=ablate, trace=tr)
    return r, tr


def first_attempt_ends(result: dict, tr: Trace) -> dict[tuple[str, str], list[np.ndarray]]:
    """(motion, keyframe) -> CoM_foot at the keyframe's end, for the first attempt if it stood."""
    out: dict[tuple[str, str], list[np.ndarray]] = defaultdict(list)
    outcomes = result["attempt_outcomes"]
    if not outcomes or outcomes[0]["outcome"] != "stood":
        return out
    for i, motion, mirrored, keyframe in keyframe_ends(tr, outcomes[0]["end"]):
        out[(motion, keyframe)].append(np.array(tr.com_foot[i]) * np.array([1.0, -1.0 if mirrored else 1.0]))
    return out


def collect(spec: TrialSpec, trials: int, workers: int = 2, ablate: tuple[str, ...] = ("balancer",)) -> tuple[dict, int]:
    jobs = [(dataclasses.replace(spec, seed=spec.seed + i), ablate) for i in range(trials)]
    ends: dict = defaultdict(list)
    good = 0
    ctx = mp.get_context("spawn")
    with ctx.Pool(workers) as pool:
        for r, tr in pool.imap(_one, jobs):
            e = first_attempt_ends(r, tr)
            good += bool(e)
            for k, v in e.items():
                ends[k].extend(v)
    return ends, good


def setpoints(ends: dict, motion: str, shift_mm: float = SHIFT_MM) -> list[dict]:
    """Rows {keyframe, n, mean, setpoint} in the motion's keyframe order (balanced keyframes only)."""
    m = motion_loader.load_dir()[motion]
    rows = []
    prev_mean = None
    for kf in m.keyframes():
        vals = ends.get((motion, kf.name), [])
        mean = np.mean(vals, axis=0) if vals else None
        if kf.balance is not None and mean is not None:
            sp = mean.copy()
            if prev_mean is not None:
                sp[0] += math.copysign(shift_mm, mean[0] - prev_mean[0])
            rows.append({"keyframe": kf.name, "n": len(vals), "mean": [round(float(x), 1) for x in mean],
                         "setpoint": [round(float(sp[0]), 1), round(float(sp[1]), 1)]})
        if mean is not None:
            prev_mean = mean
    return rows


def write(motion: str, rows: list[dict]) -> Path:
    """Set setpoint_mm of the named keyframes in the motion's file (the file is rewritten as dumped)."""
    path = next(p for p in sorted(motion_loader.MOTIONS_DIR.glob("*.yaml"))
                if yaml.safe_load(p.read_text()).get("name") == motion)
    d = yaml.safe_load(path.read_text())
    by_name = {r["keyframe"]: r["setpoint"] for r in rows}

    def walk(items):
        for it in items:
            if "if" in it:
                for k in ("then", "else"):
                    walk(it.get(k, []))
                for e in it.get("elif", []):
                    walk(e["then"])
            elif it.get("name") in by_name and it.get("balance"):
                it["balance"]["setpoint_mm"] = [float(v) for v in by_name[it["name"]]]
    walk(d["keyframes"])
    path.write_text(yaml.safe_dump(d, sort_keys=False, default_flow_style=None, width=140), encoding="utf-8")
    motion_loader.load_dir()  # the result must still load
    return path
