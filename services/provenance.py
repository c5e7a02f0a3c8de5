"""What a campaign's figures depend on, as one plain value, so that a campaign can be reused.

A campaign is fixed by the code and data it ran (getup_core, the services modules a trial runs,
the robot model and the motion set), the trial spec, the engine options and the number of trials:
the project is deterministic (the same seed gives the same trial), so two campaigns with the same
provenance are the same campaign. `nao-getup table --preset` uses that to take a row that another
preset already ran (calibration and methods share ten of their rows) instead of running it again;
`--fresh` runs every row anyway. Any change to a file a trial runs changes the fingerprint, so a
stale campaign is never taken. The bus, the services' processes, the monitor, the benchmarks, the
CLI and the report's layout are not part of it: they decide no trial's outcome (a campaign's spec
and options, which the CLI builds, are recorded beside the fingerprint), so changing them leaves the
committed campaigns current. tests/test_provenance.py checks that every services module the
campaign commands import is fingerprinted.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

import getup_core

from . import figures as F
from . import motion_loader

_SUFFIXES = (".py", ".yaml", ".urdf", ".json")


def _files(root: Path) -> list[Path]:
    return sorted(p for p in root.rglob("*") if p.is_file() and p.suffix in _SUFFIXES and "__pycache__" not in p.parts)


# The services files a trial runs: the trial loop and what it reads (the simulator, the engine's
# setup, the motion loader, the judge's trace), the campaign drivers whose output is a results file
# (evaluate, the abort bounds, the setpoints, back-to-back play) and this module. Paths relative to services/; a folder
# takes every file under it.
TRIAL_SERVICES = ("__init__.py", "abort_bounds.py", "engine_setup.py", "evaluate.py", "figures.py", "loop.py",
                  "motion_loader.py", "play.py", "provenance.py", "robot.py", "runner.py", "setpoints.py", "trace.py", "sim")


def _services_files() -> list[Path]:
    root = Path(__file__).parent
    out: list[Path] = []
    for name in TRIAL_SERVICES:
        p = root / name
        out.extend(_files(p) if p.is_dir() else [p])
    return sorted(out)


def fingerprint(motions_dir: str | None = None) -> str:
    """A hash of every source and data file a trial depends on (the motion set the run uses)."""
    motions = Path(motions_dir) if motions_dir else motion_loader.MOTIONS_DIR
    roots = {"getup_core": (Path(getup_core.__file__).parent, _files), "services": (Path(__file__).parent, lambda _: _services_files()),
             "urdf": (F.ROOT / "urdf", _files), "motions": (motions, _files)}
    h = hashlib.sha256()
    for name, (root, files) in roots.items():
        for p in files(root):
            h.update(f"{name}/{p.relative_to(root).as_posix()}\0".encode())
            h.update(p.read_bytes())
            h.update(b"\0")
    return h.hexdigest()[:20]


def provenance(spec, options, trials: int, code: str | None = None) -> dict:
    """The campaign's provenance as plain JSON values (tuples become lists, as when read back)."""
    return json.loads(json.dumps({"code": code or fingerprint(options.motions_dir), "spec": dataclasses.asdict(spec),
                                  "options": dataclasses.asdict(options), "trials": int(trials)}))


def key(prov: dict) -> str:
    """A provenance as one canonical string (for lookups)."""
    return json.dumps(prov, sort_keys=True)


def index(out: str | Path) -> dict[str, Path]:
    """Every campaign JSON under out/*/ that records its provenance, by provenance key."""
    found: dict[str, Path] = {}
    for path in sorted(Path(out).glob("*/*.json")):
        try:
            with path.open(encoding="utf-8") as f:
                d = json.load(f)
        except (OSError, ValueError):
            continue
        if isinstance(d, dict) and isinstance(d.get("provenance"), dict):
            found.setdefault(key(d["provenance"]), path)
    return found
