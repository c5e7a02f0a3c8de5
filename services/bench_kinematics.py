"""`nao-getup bench kinematics`: the controller's CoM_foot against the simulator's ground truth.

Along recorded get-ups (front and back; profiles none, lab, demo and dr), every frame on which both soles are flat on
the ground (all eight corners within the support band of the lowest, so both estimates span the
same support rectangle) compares getup_core.kinematics' CoM_foot with the truth computed from Bullet's link poses
(Simulator.true_com_foot, the same definition). Three estimates are reported:
- `fused`: measured joint angles and the frame's fused torso angles (`--com-reference fused`);
- `true_orientation`: measured joint angles and the simulator's true torso orientation, which
  isolates the kinematics (link figures, joint readings) from the IMU's tilt error;
- `feet_reference`: the soles as the reference of up where both are loaded and in one plane, else
  the fused angles (getup_core.kinematics.feet_reference_com_foot; the engine's default).
Frames count as "on the ground" with all eight sole corners within `band` [m] of the lowest: the
support band (30 mm) and a flat-soles band (5 mm). A third set, `soles_tilted_off_the_floor`, is
the frames on which both soles are loaded, parallel and in one plane but that plane is 10-45 deg
off the floor (the robot on its toes or heels in a squat, not lying): there it compares the sole plane taken as the
floor (`sole_plane`, the feet reference before it checked the plane against the fused up) with
the engine's estimate.
"""
from __future__ import annotations

import math

import numpy as np


TILTED_DEG = (10.0, 45.0)  # soles this far off the floor: on the toes or heels, not lying


def _tilt_deg(corners: np.ndarray, up: np.ndarray) -> float:
    """The soles' mean angle to the floor [deg] from their eight true corners (four per foot)."""
    out = []
    for c in (corners[:4], corners[4:]):
        n = np.cross(c[1] - c[0], c[2] - c[0])
        out.append(abs(float(n @ up)) / float(np.linalg.norm(n)))
    return math.degrees(math.acos(min(1.0, float(np.mean(out)))))


def com_foot_errors(scenario: str, seed: int = 0, seconds: float = 6.0, profile: str = "none") -> dict:
    """Per-frame errors [mm] (both soles within the support band) of the three estimates, which
    frames stood, and each frame's sole-corner height spread [m] (`spread`, to pick a tighter band)."""
    from getup_core.kinematics import (SUPPORT_TOLERANCE_M, BodyModel, com_foot, feet_reference_com_foot,
                                       measured_com_foot, soles_plane)
    from services import figures as F
    from services.engine_setup import load_engine
    from services.loop import trial_loop
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    body = BodyModel.from_figures(F.figures())
    engine = load_engine()
    robot = SimRobot()
    fused, true_o, feet, standing, spread, tilted, plane = [], [], [], [], [], [], []

    def observe(k, f, req, st, gt) -> bool:
        sim = robot.sim
        true_corners = sim.true_sole_corners()
        h = true_corners @ sim.up
        truth = sim.true_com_foot()
        fsr = float(f.fsr_left.sum() + f.fsr_right.sum())
        if h.max() - h.min() > SUPPORT_TOLERANCE_M:
            # Both soles loaded, parallel and in one plane, but that plane off the floor (on the
            # toes or heels; the true tilt 10-45 deg, not lying): the sole plane as the floor
            # against the engine's estimate.
            com, corners, up = soles_plane(body, f.q, fsr)
            if up is not None and TILTED_DEG[0] <= _tilt_deg(true_corners, sim.up) <= TILTED_DEG[1]:
                n = up / np.linalg.norm(up)
                cf, _ = feet_reference_com_foot(body, f.q, f.torso_pitch, f.torso_roll, fsr)
                tilted.append(float(np.hypot(*(cf - truth))))
                plane.append(float(np.hypot(*(com_foot(com, corners, n, np.array([1.0, 0.0, 0.0])) - truth))))
            return False
        pitch, roll = sim.true_angles()
        fused.append(float(np.hypot(*(measured_com_foot(body, f.q, f.torso_pitch, f.torso_roll) - truth))))
        true_o.append(float(np.hypot(*(measured_com_foot(body, f.q, pitch, roll) - truth))))
        cf, _ = feet_reference_com_foot(body, f.q, f.torso_pitch, f.torso_roll, fsr)
        feet.append(float(np.hypot(*(cf - truth))))
        standing.append(st.state == "standing")
        spread.append(float(h.max() - h.min()))
        return False

    try:
        trial_loop(robot, TrialSpec(scenario=scenario, seed=seed, profile=profile), engine.step,
                   int(seconds / 0.01), observe)
    finally:
        robot.close()
    return {"fused": np.array(fused), "true_orientation": np.array(true_o), "feet_reference": np.array(feet),
            "standing": np.array(standing, bool), "spread": np.array(spread),
            "tilted_feet_reference": np.array(tilted), "tilted_sole_plane": np.array(plane)}


def _pct(x: np.ndarray) -> dict:
    if x.size == 0:
        return {"frames": 0}
    return {"frames": int(x.size), "p50": round(float(np.percentile(x, 50)), 2),
            "p95": round(float(np.percentile(x, 95)), 2), "max": round(float(x.max()), 2)}


def run(seeds=(0, 1, 2), profiles=("none", "lab", "demo", "dr")) -> dict:
    out = {"benchmark": "kinematics", "unit": "mm, |CoM_foot estimate - truth| on frames with both soles on the ground",
           "seeds": list(seeds)}
    keys = ("fused", "true_orientation", "feet_reference")
    for profile in profiles:
        for sc in ("front", "back"):
            errs = [com_foot_errors(sc, s, profile=profile) for s in seeds]
            cat = {k: np.concatenate([e[k] for e in errs]) for k in keys + ("standing", "spread")}
            for band_name, band in (("support_band_30mm", 0.03), ("flat_soles_5mm", 0.005)):
                m = cat["spread"] <= band
                row = {k: _pct(cat[k][m]) for k in keys}
                row["fused_while_standing"] = _pct(cat["fused"][m & cat["standing"]])
                out.setdefault(profile, {}).setdefault(band_name, {})[sc] = row
            out[profile].setdefault("soles_tilted_off_the_floor", {})[sc] = {
                k: _pct(np.concatenate([e[f"tilted_{k}"] for e in errs])) for k in ("sole_plane", "feet_reference")}
    return out
