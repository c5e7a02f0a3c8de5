"""Turn the motions' B-Human 2019 balance blocks ({phase, com_goal_mm, pitch_joints, roll_joints})
into the engine's explicit per-keyframe balance settings, with the gains of that phase from B-Human's
getUpPhase.cfg (code release 2019), and drop the compensation entries keyed on HeadYaw (B-Human's
hip-pitch-difference entries, whose flag the first conversion lost; they are not lags of HeadYaw).

    python tools/convert_balance_2019.py PATH/TO/coderelease2019 [motions]

Per phase and axis (x = pitch, y = roll): p, p_boost_max = borderPIDP{X,Y}; d, d_boost_max =
borderPIDD{X,Y}; positive boost = (forwardCOMDif, powDegreeFront, increaseFactorCapFront); negative
= (backwardCOMDif, powDegreeBack, increaseFactorCapBack). The setpoint starts as B-Human's goalCom;
`nao-getup setpoints` regenerates it from runs on the simulated robot.
"""
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bhcfg import parse  # noqa: E402


def axis(ph: dict, c: str, joints: dict) -> dict:
    bf = ph["balanceFactor"]
    out = {"p": bf[f"borderPIDP{c.upper()}"]["x"], "p_boost_max": bf[f"borderPIDP{c.upper()}"]["y"],
           "d": bf[f"borderPIDD{c.upper()}"]["x"], "d_boost_max": bf[f"borderPIDD{c.upper()}"]["y"]}
    k = "x" if c == "x" else "y"
    out["positive"] = [ph["forwardCOMDif"][k], bf["powDegreeFront"][k], bf["increaseFactorCapFront"][k]]
    out["negative"] = [ph["backwardCOMDif"][k], bf["powDegreeBack"][k], bf["increaseFactorCapBack"][k]]
    out = {k2: (float(v) if not isinstance(v, list) else [float(x) for x in v]) for k2, v in out.items()}
    out["joints"] = joints
    return out


def walk(items):
    for it in items:
        if "if" in it:
            for k in ("then", "else"):
                yield from walk(it.get(k, []))
            for e in it.get("elif", []):
                yield from walk(e["then"])
        else:
            yield it


def main(src: str, motions: str = "motions") -> int:
    phases = parse(Path(src, "getUpPhase.cfg").read_text())["balanceList"]
    for f in sorted(Path(motions).glob("*.yaml")):
        d = yaml.safe_load(f.read_text())
        changed = False
        for kf in walk(d["keyframes"]):
            b = kf.get("balance")
            if b and "phase" in b:
                ph = phases[b["phase"]]
                kf["balance"] = {"setpoint_mm": [float(v) for v in b["com_goal_mm"]],
                                 "pitch": axis(ph, "x", b.get("pitch_joints") or {}),
                                 "roll": axis(ph, "y", b.get("roll_joints") or {})}
                changed = True
            comp = kf.get("compensation")
            if comp and any(e["joint"] == "HeadYaw" for e in comp):
                kf["compensation"] = [e for e in comp if e["joint"] != "HeadYaw"]
                changed = True
        if changed:
            f.write_text(yaml.safe_dump(d, sort_keys=False, default_flow_style=None, width=140))
            print("wrote", f)
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
