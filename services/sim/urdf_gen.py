"""Write urdf/nao_v5.urdf from the figures: primitive shapes only, all 26 NAOqi joints.

Run `python -m services.sim.urdf_gen --write` after changing the figures; a test checks that the
committed URDF equals this generator's output.

Choices (see README "Robot model"):
- Inertial origins sit at the CoM with the tabulated tensors (load with URDF_USE_INERTIA_FROM_FILE).
- Collision shapes: the primary (non-`_alt`) primitives of the figures, right side mirrored.
- Every joint's effort is `figures.effort()` (torque at stiffness 1) and its velocity NAOqi's limit.
- LHand/RHand drive a 2 g gripper link (taken from the wrist) so that every NAOqi joint exists.
- <mimic> on RHipYawPitch documents the shared motor; PyBullet ignores it, the simulator ties
  the two joints with a gear constraint.
"""
from __future__ import annotations

import argparse
import sys

from .. import figures as F

# Self-collision pairs that must be excluded, and why. Parent-child pairs are excluded by
# PyBullet's URDF_USE_SELF_COLLISION_EXCLUDE_PARENT. The rest collide (arm vs torso through the
# forearm and hand, arm under the body, leg vs leg, foot vs foot, hand vs shin...).
SELF_COLLISION_EXCLUDE: list[tuple[str, str, str]] = [
    ("LHip", "RHip", "the two hip spheres overlap by construction"),
    ("torso", "LHip", "joined through the mass-only pelvis link; the sphere overlaps the torso box"),
    ("torso", "RHip", "same"),
    ("torso", "LThigh", "thigh box top overlaps the torso box at hip pitch -88 deg; real shells nest"),
    ("torso", "RThigh", "same"),
    ("torso", "LBicep", "joined through the mass-only shoulder link; the box overlaps at roll -18 deg"),
    ("torso", "RBicep", "same"),
    ("torso", "Head", "joined through the mass-only neck link; sphere overlaps at head pitch -30 deg"),
    ("LHip", "LTibia", "sphere vs shin box in deep knee flexion; the real shells do not block it"),
    ("RHip", "RTibia", "same"),
    ("LTibia", "l_ankle", "joined through the mass-only ankle link; toe box hits the shin at -68 deg"),
    ("RTibia", "r_ankle", "same"),
    ("LBicep", "LForeArm", "joined through the mass-only elbow link; boxes overlap at elbow roll 88 deg"),
    ("RBicep", "RForeArm", "same"),
]


def _f(x: float) -> str:
    s = f"{x:.9g}"
    return "0" if s in ("-0", "0") else s


def _v(xs) -> str:
    return " ".join(_f(float(x)) for x in xs)


def _mirror_shape(shape: dict) -> dict:
    x, y, z = shape["origin_xyz"]
    r, p, yw = shape["origin_rpy"]
    return {**shape, "origin_xyz": [x, -y, z], "origin_rpy": [-r, p, -yw]}


def collision_shape(link: str) -> dict | None:
    """The collision primitive of a link in its frame, or None (mass-only link)."""
    shapes = F.figures()["collision_shapes"]
    if link in shapes:
        return shapes[link]
    mirror = {"RBicep": "LBicep", "RForeArm": "LForeArm", "r_wrist": "l_wrist", "RHip": "LHip",
              "RThigh": "LThigh", "RTibia": "LTibia", "r_ankle": "l_ankle"}
    if link in mirror:
        return _mirror_shape(shapes[mirror[link]])
    return None


def _geometry(shape: dict) -> str:
    t, s = shape["type"], shape["size"]
    if t == "box":
        return f'<box size="{_v(s)}"/>'
    if t == "sphere":
        return f'<sphere radius="{_f(s[0])}"/>'
    if t == "capsule":
        return f'<capsule radius="{_f(s[0])}" length="{_f(s[1])}"/>'
    raise ValueError(f"unknown shape type {t!r}")


def _link_xml(name: str, mass: float, com, inertia, shape: dict | None, color: str) -> str:
    ixx, ixy, ixz, iyy, iyz, izz = inertia
    out = [f'  <link name="{name}">',
           "    <inertial>",
           f'      <origin xyz="{_v(com)}" rpy="0 0 0"/>',
           f'      <mass value="{_f(mass)}"/>',
           f'      <inertia ixx="{_f(ixx)}" ixy="{_f(ixy)}" ixz="{_f(ixz)}" iyy="{_f(iyy)}" iyz="{_f(iyz)}" izz="{_f(izz)}"/>',
           "    </inertial>"]
    if shape is not None:
        origin = f'<origin xyz="{_v(shape["origin_xyz"])}" rpy="{_v(shape["origin_rpy"])}"/>'
        geom = _geometry(shape)
        out += ["    <visual>", f"      {origin}", f"      <geometry>{geom}</geometry>",
                f'      <material name="{color}"/>', "    </visual>",
                "    <collision>", f"      {origin}", f"      <geometry>{geom}</geometry>", "    </collision>"]
    out.append("  </link>")
    return "\n".join(out)


def _gripper_split(wrist: dict, hand_origin) -> tuple[dict, dict]:
    """Take GRIPPER_MASS from the wrist link and put it at the hand joint, keeping the total CoM."""
    m, c = float(wrist["mass"]), [float(v) for v in wrist["com"]]
    mg = F.GRIPPER_MASS
    mw = m - mg
    # combined CoM must stay c: mw*cw + mg*hand_origin = m*c
    cw = [(m * c[i] - mg * hand_origin[i]) / mw for i in range(3)]
    w = {**wrist, "mass": mw, "com": cw}
    g = {"mass": mg, "com": [0.0, 0.0, 0.0], "inertia": [1e-7, 0, 0, 1e-7, 0, 1e-7]}
    return w, g


def generate(mass_scale: dict[str, float] | None = None, trunk_com_shift=None) -> str:
    """The URDF text. `mass_scale` (link -> factor, inertia scaled alike) and `trunk_com_shift`
    [m] make a randomized robot; without them the nominal (committed) model."""
    fig = F.figures()
    links = {k: dict(v) for k, v in fig["links"].items() if isinstance(v, dict) and "mass" in v}
    for name, k in (mass_scale or {}).items():
        links[name]["mass"] = float(links[name]["mass"]) * k
        links[name]["inertia"] = [float(x) * k for x in links[name]["inertia"]]
    if trunk_com_shift is not None:
        links["torso"]["com"] = [float(c) + float(d) for c, d in zip(links["torso"]["com"], trunk_com_shift)]
    joints = fig["joints"]
    lines = ['<?xml version="1.0"?>',
             "<!-- Generated by services/sim/urdf_gen.py from urdf/nao_v5_figures.yaml. Do not edit. -->",
             "<!-- NAO V5 (H25) primitive-shape model. Figures: ros-naoqi/nao_robot (BSD), Aldebaran docs,",
             "     B-Human code release data (collision boxes). See README 'Robot model'. -->",
             '<robot name="nao_v5">',
             '  <material name="shell"><color rgba="0.85 0.85 0.88 1"/></material>',
             '  <material name="grey"><color rgba="0.35 0.38 0.45 1"/></material>',
             '  <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>']
    colors = {"torso": "shell", "Head": "shell", "l_ankle": "grey", "r_ankle": "grey",
              "LThigh": "orange", "RThigh": "orange"}
    wrist_split = {}
    for side, wrist, hand in (("L", "l_wrist", "LHand"), ("R", "r_wrist", "RHand")):
        hand_origin = [float(v) for v in joints[hand]["origin_xyz"]]
        hand_origin[2] = -F.figures()["kinematic_lengths"]["HandOffsetZ"]  # URDF RHand z typo fixed
        wrist_split[wrist] = _gripper_split(links[wrist], hand_origin) + (hand_origin,)
    for name in fig["meta"]["link_order"]:
        data = links[name]
        if name in wrist_split:
            data = wrist_split[name][0]
        lines.append(_link_xml(name, float(data["mass"]), data["com"], data["inertia"],
                               collision_shape(name), colors.get(name, "shell" if name[0] != "R" and name[0] != "L" else "grey")))
    for wrist in ("l_wrist", "r_wrist"):
        g = wrist_split[wrist][1]
        lines.append(_link_xml(wrist[0] + "_gripper", g["mass"], g["com"], g["inertia"], None, "grey"))
    for name in fig["meta"]["joint_order"]:
        j = joints[name]
        lo, hi = F.limits(name)
        origin = list(j["origin_xyz"])
        if name in ("LHand", "RHand"):
            origin = wrist_split["l_wrist" if name == "LHand" else "r_wrist"][2]
        lines += [f'  <joint name="{name}" type="revolute">',
                  f'    <parent link="{j["parent"]}"/>',
                  f'    <child link="{j["child"]}"/>',
                  f'    <origin xyz="{_v(origin)}" rpy="0 0 0"/>',
                  f'    <axis xyz="{_v(j["axis"])}"/>',
                  f'    <limit lower="{_f(lo)}" upper="{_f(hi)}" effort="{_f(F.effort(name))}" velocity="{_f(F.velocity_limit(name))}"/>',
                  '    <dynamics damping="0" friction="0"/>']
        if "mimic" in j:
            m = j["mimic"]
            lines.append(f'    <mimic joint="{m["joint"]}" multiplier="{_f(m["multiplier"])}" offset="{_f(m["offset"])}"/>')
        lines.append("  </joint>")
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="write urdf/nao_v5.urdf (default: print)")
    args = ap.parse_args(argv)
    text = generate()
    if args.write:
        F.URDF_PATH.write_text(text, encoding="utf-8")
        print(f"wrote {F.URDF_PATH.relative_to(F.ROOT)}")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
