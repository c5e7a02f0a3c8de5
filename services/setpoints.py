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
from .runner import EngineOptions, Trace, keyframe_ends, run_trial
from .sim.factory import TrialSpec

SHIFT_MM = 5.0  # the thesis: "shifted slightly"; this many mm in the direction of motion


def _one(args):
    spec, options = args
    tr = Trace()
    r = run_trial(spec, options, trace=tr)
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


def collect(spec: TrialSpec, trials: int, workers: int = 2,
            options: EngineOptions = EngineOptions(ablate=("balancer",))) -> tuple[dict, int]:
    jobs = [(dataclasses.replace(spec, seed=spec.seed + i), options) for i in range(trials)]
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


def _setpoint_spans(text: str, names: set[str]) -> dict[str, list[tuple[int, int]]]:
    """Keyframe name -> (start, end) character spans of its balance.setpoint_mm values in `text`
    (a name may stand in several branches, as front_fast's ReduceVel_7 does: runs pool them by
    name, so each gets the pooled setpoint).

    Found on the composed YAML node tree (which carries each node's position), so an edit can
    replace just those characters and keep the file's comments, anchors and layout. A setpoint
    that is an alias of another's shares its span."""
    root = yaml.compose(text)

    def get(node, key):
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                if k.value == key:
                    return v
        return None

    spans: dict[str, list[tuple[int, int]]] = defaultdict(list)

    def walk(seq):
        for it in seq.value if isinstance(seq, yaml.SequenceNode) else ():
            if get(it, "if") is not None:
                for k in ("then", "else"):
                    if get(it, k) is not None:
                        walk(get(it, k))
                for e in (get(it, "elif").value if get(it, "elif") is not None else ()):
                    walk(get(e, "then"))
                continue
            name, bal = get(it, "name"), get(it, "balance")
            sp = get(bal, "setpoint_mm") if bal is not None else None
            if name is not None and name.value in names and sp is not None:
                spans[name.value].append((sp.start_mark.index, sp.end_mark.index))

    walk(get(root, "keyframes"))
    return dict(spans)


def write(motion: str, rows: list[dict], directory: Path | str = motion_loader.MOTIONS_DIR) -> Path:
    """Set setpoint_mm of the named keyframes in the motion's file.

    Only the setpoint values' characters change: comments, anchors and layout stay. The edited set
    is loaded (with every other file of the directory) before it replaces the file, so a setpoint
    that does not validate never replaces a good motion file. Keyframes whose setpoints are one
    YAML alias and get different values are refused: the edit would change both."""
    directory = Path(directory)
    paths = sorted(directory.glob("*.yaml"))
    path = next((p for p in paths if (yaml.safe_load(p.read_text(encoding="utf-8")) or {}).get("name") == motion), None)
    if path is None:
        raise motion_loader.MotionError(f"{directory.name}: no motion file named {motion}")
    text = path.read_text(encoding="utf-8")
    by_name = {r["keyframe"]: [round(float(v), 1) for v in r["setpoint"]] for r in rows}
    spans = _setpoint_spans(text, set(by_name))
    missing = sorted(set(by_name) - set(spans))
    if missing:
        raise motion_loader.MotionError(f"{path.name}: {motion}: no balance.setpoint_mm in keyframe(s) {', '.join(missing)} "
                                        "written in this file (an included keyframe is written in the motion it comes from)")
    edits: dict[tuple[int, int], list[float]] = {}
    for name, name_spans in spans.items():
        for span in name_spans:
            if span in edits and edits[span] != by_name[name]:
                raise motion_loader.MotionError(f"{path.name}: {motion}: keyframe {name}: its setpoint_mm is an alias "
                                                "shared with another keyframe that gets a different value")
            edits[span] = by_name[name]
    for (start, end), v in sorted(edits.items(), reverse=True):
        text = text[:start] + f"[{v[0]}, {v[1]}]" + text[end:]
    tmp = path.with_name(f".{path.name}.new")
    tmp.write_text(text, encoding="utf-8")
    try:
        motion_loader.load_files([p for p in paths if p != path] + [tmp])  # the result must load
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
