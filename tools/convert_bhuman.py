"""Convert B-Human's 2019 get-up motions (getUpEngine.cfg + getUpPhase.cfg) into motions/*.yaml.

Usage: python tools/convert_bhuman.py PATH/TO/coderelease2019 [OUT_DIR]

This is how the shipped motion files started (they were then tuned in the simulator, see each
file's `source`). It reads only the paths given; the project never reads them at run time.
B-Human's data is under the B-Human license: see the README's acknowledgement.
"""
from __future__ import annotations

import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).parent))
from bhcfg import parse  # noqa: E402

OFF, KEEP = 10000.0, 20000.0
JOINT = {"l": "L", "r": "R"}


def jname(bh: str) -> str:
    return JOINT[bh[0]] + bh[1:] if bh[0] in "lr" else bh[0].upper() + bh[1:]


def limb(vals, names):
    out, off = [], []
    for v, n in zip(vals, names):
        if v == OFF:
            out.append(None)
            off.append(n)
        elif v == KEEP:
            out.append(None)
        else:
            out.append(round(float(v), 2))
    return out, off


ARM = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw", "Hand")
LEG = ("HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")


def cond(c):
    var = c["variable"]
    lo, hi = float(c["lowerFloat"]), float(c["higherFloat"])
    d = {}
    if var == "InertialDataAngleY":
        d = {"var": "torso_pitch"}
    elif var == "InertialDataAngleX":
        d = {"var": "torso_roll"}
    elif var == "FluctuationY":
        d = {"var": "pitch_rate"}
        lo, hi = -hi, hi
    elif var in ("BrokenLeftArm", "BrokenRightArm"):  # 0 = broken (error >= 20 deg)
        side = "left" if "Left" in var else "right"
        d = {"var": f"arm_error_{side}", "min": 20.0}
        if c["isNot"] == "true":
            d = {"var": f"arm_error_{side}", "max": 20.0}
        return d
    else:
        raise ValueError(var)
    if lo > -1000:
        d["min"] = lo
    if hi < 1000:
        d["max"] = hi
    if c["isNot"] == "true":
        d["not"] = True
    return d


def line(l, phases, clip, index, lim):
    kf = {"name": f"{l['phase']}_{index}", "duration": round(float(l["duration"]) / 1000.0, 3)}
    off = []
    for key, vals, names in (("head", l["head"], ("HeadYaw", "HeadPitch")),
                             ("left_arm", l["leftArm"], tuple("L" + a for a in ARM)),
                             ("right_arm", l["rightArm"], tuple("R" + a for a in ARM)),
                             ("left_leg", l["leftLeg"], tuple("L" + a for a in LEG)),
                             ("right_leg", l["rightLeg"], tuple("R" + a for a in LEG))):
        out, o = limb(vals, names)
        for i, (v, n) in enumerate(zip(out, names)):
            if v is not None and n in lim:
                lo, hi = lim[n]
                out[i] = round(min(max(v, lo), hi), 2)
        if key == "right_leg" and out[0] is not None:
            out[0] = None  # one motor: the left leg's value drives both
        kf[key] = out
        off += o
    if off:
        kf["off"] = [n for n in off if n != "RHipYawPitch"]
    if l["singleMotorStiffnessChange"]:
        kf["stiffness"] = {jname(c["joint"]): round(float(c["s"]) / 100.0, 2) for c in l["singleMotorStiffnessChange"]}
    ph = phases[l["phase"]]
    pb, pf = float(ph["backwardAngleBreakUp"]["x"]), float(ph["forwardAngleBreakUp"]["x"])
    rb, rf = float(ph["backwardAngleBreakUp"]["y"]), float(ph["forwardAngleBreakUp"]["y"])
    if l["phase"] in ("ErrorPhase", "ArmPushing", "PushingWithArmsFromGround") and clip:
        if clip < 0:
            pb = max(pb, clip)
        else:
            pf = min(pf, clip)
    kf["abort"] = {"pitch": [max(pb, -180.0), min(pf, 180.0)], "roll": [max(rb, -90.0), min(rf, 90.0)]}
    if l["waitConditions"]:
        wc = l["waitConditions"]
        until = cond(wc[0]) if len(wc) == 1 else {"all": [cond(c) for c in wc]}
        kf["wait"] = {"until": until, "max": round(float(wc[0]["maxWaitTime"]) / 1000.0, 3),
                      "cancel": None if l["forbidWaitBreak"] == "true" else 8}
    if l["jointCompensation"]:
        comp = []
        for jc in l["jointCompensation"]:
            for p in jc["jointCompensationParams"]:
                comp.append({"joint": jname(p["jointDelta"]), "min": float(p["minVal"]), "max": float(p["maxVal"]),
                             "targets": {jname(x["joint"]): float(x["addValue"]) for x in p["jointPairs"]}})
        kf["compensation"] = comp
    bw = l["balanceWithJoints"]
    if l["balancerActive"] == "true" and (bw["jointY"] or bw["jointX"]):
        kf["balance"] = {"phase": l["phase"], "com_goal_mm": [float(l["goalCom"]["x"]), float(l["goalCom"]["y"])],
                         "pitch_joints": {jname(j["joint"]): float(j["factor"]) for j in bw["jointY"]},
                         "roll_joints": {jname(j["joint"]): float(j["factor"]) for j in bw["jointX"]}}
    return kf


def stiff(base):
    h, la, ra, ll, rl = (round(float(x) / 100.0, 2) for x in base)
    return {"head": h, "left_arm": la, "right_arm": ra, "left_leg": ll, "right_leg": rl}


def main(src: str, out: str = "motions") -> int:
    g = parse(Path(src, "getUpEngine.cfg").read_text())["mofs"]
    phases = parse(Path(src, "getUpPhase.cfg").read_text())["balanceList"]
    import math
    figs = yaml.safe_load(Path(__file__).resolve().parents[1].joinpath("urdf", "nao_v5_figures.yaml").read_text())
    lim = {n: (math.degrees(figs["joints"][n]["lower"]), math.degrees(figs["joints"][n]["upper"]))
           for n in figs["meta"]["joint_order"]}

    def conv(name, m, keep=None):
        lines = m["lines"]
        idx = keep if keep is not None else range(len(lines))
        return [line(lines[i], phases, float(m["clipAngle"]), i, lim) for i in idx]

    files = {}
    rf = g["recoverFast"]
    rec = line(rf["lines"][0], phases, 0, 0, lim)
    rec["name"] = "recover"
    # front (2019) = the thesis's FrontFast. kf6/kf7 form an if/else on the pitch; kf8 is unreachable.
    f = conv("front", g["front"])
    front_items = [rec] + f[:6] + [{"if": {"var": "torso_pitch", "max": 40.0}, "then": [f[6]], "else": [f[7]]}] + f[9:]
    files["front_fast"] = {"name": "front_fast", "source": "B-Human coderelease2019 getUpEngine.cfg mofs.recoverFast + mofs.front",
                           "mirror": "alternate", "stiffness": stiff(g["front"]["baseLimbStiffness"]), "keyframes": front_items}
    b = conv("back", g["back"])
    both = {"all": [{"var": "arm_error_left", "min": 20.0}, {"var": "arm_error_right", "min": 20.0}]}
    back_items = [rec] + b[:2] + [
        {"if": both, "then": [b[2], b[3]],
         "elif": [{"if": {"var": "arm_error_left", "min": 20.0}, "then": [b[4], b[5]]},
                  {"if": {"var": "arm_error_right", "min": 20.0}, "then": [b[6], b[7]]}]},
        {"if": {"var": "arm_error_right", "min": 20.0}, "then": [b[8], b[9]],
         "elif": [{"if": {"var": "arm_error_left", "min": 20.0}, "then": [b[10], b[11]]}],
         "else": [b[12], b[13]]}] + b[14:]
    files["back"] = {"name": "back", "source": "B-Human coderelease2019 getUpEngine.cfg mofs.recoverFast + mofs.back",
                     "next": "from_split", "stiffness": stiff(g["back"]["baseLimbStiffness"]), "keyframes": back_items}
    files["from_split"] = {"name": "from_split", "source": "B-Human coderelease2019 getUpEngine.cfg mofs.fromSplit",
                           "stiffness": stiff(g["fromSplit"]["baseLimbStiffness"]), "keyframes": conv("fromSplit", g["fromSplit"])}
    files["lying_on_arm"] = {"name": "lying_on_arm", "source": "B-Human coderelease2019 mofs.recoverArmLeftFrontLyingOn",
                             "next": "front_fast", "mirror": "none",
                             "stiffness": stiff(g["recoverArmLeftFrontLyingOn"]["baseLimbStiffness"]),
                             "keyframes": conv("x", g["recoverArmLeftFrontLyingOn"])}
    files["side_roll"] = {"name": "side_roll", "source": "B-Human coderelease2019 mofs.recoverFromSideBack",
                          "stiffness": stiff(g["recoverFromSideBack"]["baseLimbStiffness"]),
                          "keyframes": conv("x", g["recoverFromSideBack"])}
    files["sit_to_stand"] = {"name": "sit_to_stand", "source": "B-Human coderelease2019 mofs.sit + mofs.stand",
                             "stiffness": stiff(g["sit"]["baseLimbStiffness"]),
                             "keyframes": conv("x", g["sit"]) + conv("x", g["stand"])}
    files["stand"] = {"name": "stand", "source": "B-Human coderelease2019 mofs.stand",
                      "stiffness": stiff(g["stand"]["baseLimbStiffness"]), "keyframes": conv("x", g["stand"])}
    Path(out).mkdir(parents=True, exist_ok=True)
    for name, d in files.items():
        text = yaml.safe_dump(d, sort_keys=False, default_flow_style=None, width=140)
        Path(out, f"{name}.yaml").write_text(text)
        print("wrote", Path(out, f"{name}.yaml"))
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
