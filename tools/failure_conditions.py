"""Where a profile's failed first attempts come from: their failure classes against the robot and
field each seed drew (friction, the slope along the robot's heading, the weakest ankle pitch).

    nao-getup evaluate --scenario front --randomize dr --seed 13000 --trials 400 --json c.json
    .venv/bin/python tools/failure_conditions.py c.json [more.json ...] [--classes tipped_back,arm_not_forward]

Reads only the campaign JSONs (each trial's `condition` and its first attempt's failure class,
judged from ground truth); it runs nothing. A seed counts once even if two campaigns hold it. The slope along
the heading is slope * cos(direction): positive with the head downhill (profiles.py), so a prone
robot with it negative rises facing uphill, its back to the downhill side.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

BINS = {
    "friction": (0.0, 0.7, 0.8, 0.9, 9.0),
    "slope along the heading [deg]": (-9.0, -1.0, -0.3, 0.3, 1.0, 9.0),
    "weaker ankle pitch strength": (0.0, 0.85, 0.95, 9.0),
}


def features(condition: dict) -> dict[str, float]:
    weak = condition.get("weak_joints") or {}
    return {
        "friction": float(condition["friction"]),
        "slope along the heading [deg]": float(condition["slope_deg"]) * math.cos(math.radians(float(condition["slope_dir_deg"]))),
        "weaker ankle pitch strength": min(float(weak.get("LAnklePitch", 1.0)), float(weak.get("RAnklePitch", 1.0))),
    }


def load(paths: list[str]) -> list[tuple[int, str | None, dict]]:
    """(seed, failure class of the first attempt or None if it stood, features), one per seed."""
    rows: dict[int, tuple[int, str | None, dict]] = {}
    for p in paths:
        try:
            d = json.loads(Path(p).read_text(encoding="utf-8"))
            for r in d["results"]:  # a trial's failure_class is its first attempt's (None: it stood)
                rows[int(r["seed"])] = (int(r["seed"]), r["failure_class"], features(r["condition"]))
        except (OSError, ValueError, KeyError, TypeError, IndexError) as e:
            raise ValueError(f"{p}: not a campaign JSON with results[].condition and failure_class ({e})") from e
    return list(rows.values())


def table(rows, name: str, edges: tuple, classes: list[str]) -> list[str]:
    out = [f"{name}: trials, failed first attempts, " + ", ".join(classes)]
    for lo, hi in zip(edges, edges[1:]):
        sel = [r for r in rows if lo <= r[2][name] < hi]
        fails = [r for r in sel if r[1] is not None]
        counts = ", ".join(str(sum(r[1] == c for r in fails)) for c in classes)
        rate = f" ({len(fails) / len(sel):.1%})" if sel else ""
        out.append(f"  {lo:g} .. {hi:g}: {len(sel)}, {len(fails)}{rate}, {counts}")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("campaigns", nargs="+", help="campaign JSONs written by nao-getup evaluate --json")
    ap.add_argument("--classes", default="tipped_back,arm_not_forward", help="failure classes to count (comma-separated)")
    a = ap.parse_args(argv)
    try:
        rows = load(a.campaigns)
    except ValueError as e:
        print(e, file=sys.stderr)
        return 2
    classes = [c for c in a.classes.split(",") if c]
    print(f"{len(rows)} seeds, {sum(r[1] is not None for r in rows)} failed first attempts")
    for name, edges in BINS.items():
        print("\n".join(table(rows, name, edges, classes)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
