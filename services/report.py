"""`nao-getup table`: campaigns and their tables: every get-up scenario on one profile, or a
preset (`--preset calibration`: the thesis's figures the robot is calibrated to, and the ones it
is validated against; `--preset numerics`: the calibration at other numerics)."""
from __future__ import annotations

import json
import sys
from dataclasses import dataclass, replace
from pathlib import Path

from getup_core.engine import DEFAULT_COM_REFERENCE

from . import provenance as P
from .engine_setup import EngineOptions
from .evaluate import evaluate
from .sim.factory import TrialSpec

SCENARIOS = ("front", "back", "side-left", "side-right", "front-on-arm", "front-arm-stretched", "back-arm-stretched", "split", "sitting",
             "fall-front", "fall-back")


HEADER = ("| scenario | trials stood | 95 % CI | first attempt | 95 % CI | per attempt | within 2 | fell after standing "
          "| time_to_stand p50 / p95 [s] | time_to_start p99 / max [s] | failed attempts by class |")
RULE = "|---|---|---|---|---|---|---|---|---|---|---|"


def _fmt(x):
    return "-" if x is None else f"{x:.2f}"


def _ci(c) -> str:
    return f"{c[0]:.2f}-{c[1]:.2f}"


def row(label: str, r: dict) -> str:
    """One table row from a campaign summary (services.evaluate)."""
    ts, tt = r["time_to_stand_s"], r["time_to_start_s"]
    classes = ", ".join(f"{k} {v}" for k, v in sorted(r["failure_classes"].items(), key=lambda kv: -kv[1])) or "-"
    stood = round(r["per_attempt_rate"] * r["attempts_total"])
    return (f"| {label} | {r['successes']}/{r['trials']} | {_ci(r['ci95'])} | {r['first_attempt_successes']}/{r['trials']} | "
            f"{_ci(r['first_attempt_ci95'])} | {stood}/{r['attempts_total']} ({r['per_attempt_rate']:.2f}) | "
            f"{r['success_within_2_attempts']} | {r['fell_after_standing']} | {_fmt(ts['p50'])} / {_fmt(ts['p95'])} | "
            f"{_fmt(tt['p99'])} / {_fmt(tt['max'])} | {classes} |")


def table(trials: int = 50, seed: int = 1000, profile: str = "none", workers: int = 2, out: str = "results",
          scenarios=SCENARIOS, options: EngineOptions = EngineOptions(),
          solver: tuple[int, int | None] | None = None, physics_step: float | None = None) -> str:
    rows = [HEADER, RULE]
    ablate = options.ablate
    Path(out).mkdir(parents=True, exist_ok=True)
    for sc in scenarios:
        r = evaluate(TrialSpec(scenario=sc, seed=seed, profile=profile, solver=solver, physics_step=physics_step),
                     trials, workers=workers, options=options)
        tag = (profile + ("-ablate-" + "-".join(ablate) if ablate else "")
               + (f"-solver-{solver[0]}x{solver[1] or 'adaptive'}" if solver else "")
               + (f"-step-{physics_step * 1000:g}ms" if physics_step else ""))
        Path(out, f"{tag}_{sc}.json").write_text(json.dumps(r, indent=1) + "\n")
        rows.append(row(sc, r))
    text = "\n".join(rows) + "\n"
    Path(out, f"table_{profile}{'_ablate' if ablate else ''}.md").write_text(text)
    return text


# ---------------------------------------------------------------------------- presets
@dataclass(frozen=True)
class PresetRow:
    """One campaign of a preset table and what the thesis measured for it."""

    label: str
    scenario: str
    profile: str
    kind: str  # "fit" (a calibration target: first-attempt rate within `target`) or "validation"
    thesis: str  # what the thesis measured, as it reports it
    ablate: tuple[str, ...] = ()
    slope_deg: float | None = None
    slope_dir: str | None = None
    target: tuple[float, float] | None = None  # fit: the Wilson 95 % interval of the thesis's figure
    solver: tuple[int, int | None] | None = None
    physics_step: float | None = None
    pushes: tuple = ()  # (time [s], side) bottle pushes
    trials: int | None = None  # this row's seeds (default: the preset's)
    required: tuple = ()  # ((summary key, minimum), ...): what issue 10 requires of the row
    first_motion: str | None = None  # start every trial with this motion (the slow Front's rows)

    def spec(self, seed: int) -> TrialSpec:
        return TrialSpec(scenario=self.scenario, seed=seed, profile=self.profile, slope_deg=self.slope_deg,
                         slope_dir=self.slope_dir, solver=self.solver, physics_step=self.physics_step,
                         pushes=self.pushes)

    @property
    def tag(self) -> str:
        return self.label.replace(" ", "_").replace(",", "").replace("°", "deg").replace("/", "-")


ABLATED = ("balancer", "compensation", "conditions")  # the thesis's "without the methods"
PUSH_SPLIT = ((1.0, "back"),)  # the bottle from behind during from_split (it starts at about 0.3 s)
PUSH_SIT = ((0.3, "back"),)  # ... and during sit-to-stand
PRESETS: dict[str, tuple[PresetRow, ...]] = {
    # docs/calibration.md: the calibration (fitted) and the validation (as measured, never fitted)
    "calibration": (
        PresetRow("lab front, methods off", "front", "lab", "fit", "FrontFast 11/20", ABLATED, target=(0.34, 0.74)),
        PresetRow("lab back, methods off", "back", "lab", "fit", "Back 13/20", ABLATED, target=(0.43, 0.82)),
        PresetRow("lab front", "front", "lab", "validation", "FrontFast 20/20 (with balancer)"),
        PresetRow("lab back", "back", "lab", "validation", "Back 20/20 (with balancer)"),
        PresetRow("lab front 0.7° downhill", "front", "lab", "validation", "FrontFast 1/6", slope_deg=0.7, slope_dir="downhill"),
        PresetRow("lab front 0.7° uphill", "front", "lab", "validation", "FrontFast 6/6", slope_deg=0.7, slope_dir="uphill"),
        PresetRow("lab back 0.7° downhill", "back", "lab", "validation", "Back 6/6", slope_deg=0.7, slope_dir="downhill"),
        PresetRow("lab back 0.7° uphill", "back", "lab", "validation", "Back 6/6", slope_deg=0.7, slope_dir="uphill"),
        PresetRow("lab back 2.1° downhill", "back", "lab", "validation", "Back 7/8", slope_deg=2.1, slope_dir="downhill"),
        PresetRow("lab back 2.1° uphill", "back", "lab", "validation", "Back 3/8", slope_deg=2.1, slope_dir="uphill"),
        PresetRow("demo front", "front", "demo", "validation", "FrontFast 74/84 per attempt"),
        PresetRow("demo back", "back", "demo", "validation", "Back 78/82 per attempt"),
    ),
    # issue 10 item 7: the methods on the calibrated robots (README), with the ablation
    "methods": (
        PresetRow("lab front", "front", "lab", "required", "FrontFast 20/20", required=(("first_attempt_rate", 0.95),)),
        PresetRow("lab back", "back", "lab", "required", "Back 20/20", required=(("first_attempt_rate", 0.95),)),
        PresetRow("lab front, all three ablated", "front", "lab", "ablation", "FrontFast 11/20", ABLATED),
        PresetRow("lab back, all three ablated", "back", "lab", "ablation", "Back 13/20", ABLATED),
        PresetRow("lab front, balancer ablated", "front", "lab", "ablation", "-", ("balancer",)),
        PresetRow("lab back, balancer ablated", "back", "lab", "ablation", "-", ("balancer",)),
        PresetRow("lab front, compensation ablated", "front", "lab", "ablation", "-", ("compensation",)),
        PresetRow("lab back, compensation ablated", "back", "lab", "ablation", "-", ("compensation",)),
        PresetRow("lab front, conditions ablated", "front", "lab", "ablation", "-", ("conditions",)),
        PresetRow("lab back, conditions ablated", "back", "lab", "ablation", "-", ("conditions",)),
        PresetRow("demo front", "front", "demo", "required", "FrontFast 74/84 per attempt", required=(("per_attempt_rate", 0.95), ("within_2_rate", 0.99))),
        PresetRow("demo back", "back", "demo", "required", "Back 78/82 per attempt", required=(("per_attempt_rate", 0.95), ("within_2_rate", 0.99))),
        PresetRow("dr front", "front", "dr", "required", "-", required=(("first_attempt_rate", 0.95),)),
        PresetRow("dr back", "back", "dr", "required", "-", required=(("first_attempt_rate", 0.95),)),
        PresetRow("lab front, the slow Front first", "front", "lab", "variant", "Front: not evaluated", first_motion="front_slow"),
        PresetRow("demo front, the slow Front first", "front", "demo", "variant", "Front: not evaluated", first_motion="front_slow"),
        PresetRow("lab front, arm stretched, the slow Front first", "front-arm-stretched", "lab", "variant", "Front's arm backup: not evaluated", first_motion="front_slow"),
        PresetRow("lab split, bottle from behind", "split", "lab", "required", "8/8 did not fall", required=(("success_rate", 0.95),), pushes=PUSH_SPLIT, trials=40),
        PresetRow("lab split, bottle, all three ablated", "split", "lab", "ablation", "-", ABLATED, pushes=PUSH_SPLIT, trials=40),
        PresetRow("lab sitting, bottle from behind", "sitting", "lab", "required", "8/8 did not fall", required=(("success_rate", 0.95),), pushes=PUSH_SIT, trials=40),
        PresetRow("lab sitting, bottle, all three ablated", "sitting", "lab", "ablation", "-", ABLATED, pushes=PUSH_SIT, trials=40),
        PresetRow("lab front 0.7° downhill", "front", "lab", "required", "FrontFast 1/6", required=(("first_attempt_rate", 0.90),), slope_deg=0.7, slope_dir="downhill"),
        PresetRow("lab front 0.7° uphill", "front", "lab", "required", "FrontFast 6/6", required=(("first_attempt_rate", 0.95),), slope_deg=0.7, slope_dir="uphill"),
        PresetRow("lab back 2.1° uphill", "back", "lab", "required", "Back 3/8", required=(("first_attempt_rate", 0.85),), slope_deg=2.1, slope_dir="uphill"),
        PresetRow("lab back 2.1° downhill", "back", "lab", "required", "Back 7/8", required=(("first_attempt_rate", 0.95),), slope_deg=2.1, slope_dir="downhill"),
    ),
    # issue 9 item 7: the calibration's rates must not depend on the numerics
    "numerics": (
        PresetRow("front, default numerics", "front", "lab", "validation", "-", ABLATED),
        PresetRow("front, --solver 50,3", "front", "lab", "validation", "-", ABLATED, solver=(50, 3)),
        PresetRow("front, --physics-step 0.002", "front", "lab", "validation", "-", ABLATED, physics_step=0.002),
        PresetRow("front, --physics-step 0.001", "front", "lab", "validation", "-", ABLATED, physics_step=0.001),
        PresetRow("front, --physics-step 0.005, the old default", "front", "lab", "validation", "-", ABLATED, physics_step=0.005),
        PresetRow("back, default numerics", "back", "lab", "validation", "-", ABLATED),
        PresetRow("back, --solver 50,3", "back", "lab", "validation", "-", ABLATED, solver=(50, 3)),
        PresetRow("back, --physics-step 0.002", "back", "lab", "validation", "-", ABLATED, physics_step=0.002),
        PresetRow("back, --physics-step 0.001", "back", "lab", "validation", "-", ABLATED, physics_step=0.001),
        PresetRow("back, --physics-step 0.005, the old default", "back", "lab", "validation", "-", ABLATED, physics_step=0.005),
    ),
}
PRESET_DEFAULTS = {"calibration": (100, 9000), "numerics": (40, 9000), "methods": (100, 9000)}

PRESET_HEADER = ("| row | thesis | first attempt | 95 % CI | target | per attempt | trials stood | fell after standing "
                 "| failed attempts by class |")
PRESET_RULE = "|---|---|---|---|---|---|---|---|---|"


REQUIRED_LABELS = {"first_attempt_rate": "first", "per_attempt_rate": "per attempt", "within_2_rate": "within 2",
                   "success_rate": "trials"}


def preset_row(row: PresetRow, r: dict) -> str:
    stood = round(r["per_attempt_rate"] * r["attempts_total"])
    target = "-"
    if row.target is not None:
        ok = row.target[0] <= r["first_attempt_rate"] <= row.target[1]
        target = f"{row.target[0]:.2f}-{row.target[1]:.2f} {'met' if ok else 'NOT met'}"
    if row.required:
        vals = {**r, "within_2_rate": r["success_within_2_attempts"] / r["trials"]}
        target = "; ".join(f"{REQUIRED_LABELS[k]} >= {v:.2f} {'met' if vals[k] >= v else 'NOT met'}"
                           for k, v in row.required)
    classes = ", ".join(f"{k} {v}" for k, v in sorted(r["failure_classes"].items(), key=lambda kv: -kv[1])) or "-"
    return (f"| {row.label} | {row.thesis} | {r['first_attempt_successes']}/{r['trials']} ({r['first_attempt_rate']:.2f}) | "
            f"{_ci(r['first_attempt_ci95'])} | {target} | {stood}/{r['attempts_total']} ({r['per_attempt_rate']:.2f}) | "
            f"{r['successes']}/{r['trials']} | {r['fell_after_standing']} | {classes} |")


def render_preset(name: str, out: str = "results") -> str:
    """The preset's table again from the campaigns already in preset_folder(out, name) (no trial is rerun)."""
    folder = preset_folder(out, name)
    lines = [PRESET_HEADER, PRESET_RULE]
    trials = seed = None
    for row in PRESETS[name]:
        path = folder / f"{row.tag}.json"
        if not path.exists():
            raise FileNotFoundError(f"{path}: no campaign for row {row.label!r}: run the preset first")
        r = json.loads(path.read_text())
        trials, seed = trials or r["trials"], r["seed"] if seed is None else seed
        lines.append(preset_row(row, r))
    return "\n".join(lines) + "\n"


def preset_folder(out: str, name: str) -> Path:
    """Where a preset's campaigns go: out/<name>/, or out itself when it already is that folder
    (`--out results/methods` for the methods preset), so that the obvious spelling does not
    write a second copy to results/methods/methods/."""
    base = Path(out)
    return base if base.name == name else base / name


def preset_table(name: str, trials: int | None = None, seed: int | None = None, workers: int = 2,
                 out: str = "results", options: EngineOptions = EngineOptions(), fresh: bool = False) -> str:
    """Run every row of a preset (seeds seed..seed+trials-1 for each row: the same robots in every
    row) and return the markdown table; the campaigns go to preset_folder(out, name)/<row>.json.
    options: the engine for every row (each row sets its own ablations).
    A row whose campaign already lies under out/ with the same provenance (services/provenance.py:
    the same code, data, spec, options and trials) is taken from there, unless `fresh`."""
    rows = PRESETS[name]
    d_trials, d_seed = PRESET_DEFAULTS[name]
    trials, seed = trials or d_trials, d_seed if seed is None else seed
    folder = preset_folder(out, name)
    folder.mkdir(parents=True, exist_ok=True)
    lines = [PRESET_HEADER, PRESET_RULE]
    done = {} if fresh else P.index(folder.parent)  # every preset's folder beside this one
    code = P.fingerprint(options.motions_dir)
    for row in rows:
        n = row.trials if row.trials and trials == d_trials else trials
        row_options = replace(options, ablate=row.ablate, first_motion=row.first_motion or options.first_motion)
        prov = P.provenance(row.spec(seed), row_options, n, code)
        path = done.get(P.key(prov))
        if path is not None:
            r = json.loads(path.read_text(encoding="utf-8"))
            print(f"{row.label}: the same campaign as {path} (same provenance), taken from there", file=sys.stderr)
        else:
            r = evaluate(row.spec(seed), n, workers=workers, options=row_options)
        (folder / f"{row.tag}.json").write_text(json.dumps(r, indent=1) + "\n")
        done[P.key(prov)] = folder / f"{row.tag}.json"
        lines.append(preset_row(row, r))
    text = "\n".join(lines) + "\n"
    ref = "" if options.com_reference == DEFAULT_COM_REFERENCE else f" --com-reference {options.com_reference}"
    (folder / "table.md").write_text(f"`nao-getup table --preset {name} --trials {trials} --seed {seed}{ref}`\n\n" + text)
    return text
