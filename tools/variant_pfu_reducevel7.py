"""A copy of motions/ in which only the robots that came through PullFeetUnder get their own
ReduceVel_7 (AnklePitch at --ankle instead of B-Human's -40): the lead for the dr front's weak path
(docs/methods.md, "The dr front on unseen seeds, and by path"). Not shipped: a probe.

    .venv/bin/python tools/variant_pfu_reducevel7.py --ankle -50 --out DIR
    nao-getup evaluate --scenario front --randomize dr --seed 7200 --trials 200 --motions DIR

front_fast's PullFeetUnder block gets an else branch, and ArmsPushBack's block,
PushingWithArmsFromGround_5 and the ReduceVel block move into both branches; only the `then`
branch's ReduceVel_7 changes. So a robot that did not pull its feet under plays the same keyframes
as before, and so do the methods-off rows (they play the else branches: the script checks that
`without_conditions` gives the same keyframes). `front` includes front_fast's section and gets the
same. The comments of front_fast.yaml are not kept in the copy.
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import shutil
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from getup_core.keyframes import without_conditions  # noqa: E402
from services import motion_loader  # noqa: E402


def _block_with(item, name: str) -> bool:
    return isinstance(item, dict) and "if" in item and any(k.get("name") == name for k in item["then"])


def variant(doc: dict, ankle: float) -> dict:
    items = doc["keyframes"]
    i = next(k for k, it in enumerate(items) if _block_with(it, "PullFeetUnder"))
    pfu, apb, push, rv = items[i:i + 4]
    assert _block_with(apb, "ArmsPushBack") and push.get("name") == "PushingWithArmsFromGround_5" and _block_with(rv, "ReduceVel_6")
    rv_pfu = copy.deepcopy(rv)
    rv_pfu["else"][0]["left_leg"][4] = ankle
    rv_pfu["else"][0]["right_leg"][4] = ankle
    block = {"if": pfu["if"], "then": pfu["then"] + [copy.deepcopy(apb), copy.deepcopy(push), rv_pfu],
             "else": [copy.deepcopy(apb), copy.deepcopy(push), copy.deepcopy(rv)]}
    return {**doc, "keyframes": items[:i] + [block] + items[i + 4:]}


def _plain(x):
    """A parsed motion part as plain values, without keyframe and block numbers."""
    if dataclasses.is_dataclass(x):
        return tuple((f.name, _plain(getattr(x, f.name))) for f in dataclasses.fields(x) if f.name != "index")
    if isinstance(x, np.ndarray):
        return tuple(np.nan_to_num(x.astype(float), nan=1e9).round(12).tolist())
    if isinstance(x, (list, tuple)):
        return tuple(_plain(v) for v in x)
    return x


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ankle", type=float, default=-50.0, help="ReduceVel_7's AnklePitch after PullFeetUnder [deg]")
    ap.add_argument("--out", required=True, help="directory for the motion copy (created)")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    for p in motion_loader.MOTIONS_DIR.glob("*.yaml"):
        shutil.copy(p, out / p.name)
    doc = yaml.safe_load((motion_loader.MOTIONS_DIR / "front_fast.yaml").read_text(encoding="utf-8"))
    (out / "front_fast.yaml").write_text(yaml.safe_dump(variant(doc, a.ankle), sort_keys=False, width=140), encoding="utf-8")
    old, new = motion_loader.load_dir(), motion_loader.load_dir(out)
    for name in ("front_fast", "front"):
        if _plain(without_conditions(old[name]).items) != _plain(without_conditions(new[name]).items):
            print(f"{name}: the methods-off keyframes differ", file=sys.stderr)
            return 1
    print(f"{out}: motions/ with ReduceVel_7's ankles at {a.ankle} deg after PullFeetUnder (methods-off keyframes unchanged)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
