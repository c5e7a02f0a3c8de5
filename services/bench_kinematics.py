"""`nao-getup bench kinematics`: the controller's CoM_foot against the simulator's ground truth.

Along recorded get-ups (front and back, profile none), every frame on which both soles are flat on
the ground (all eight corners within the support band of the lowest, so both estimates span the
same support rectangle) compares getup_core.kinematics' CoM_foot with the truth computed from Bullet's link poses
(Simulator.true_com_foot, the same definition). Two estimates are reported:
- `fused`: measured joint angles and the frame's fused torso angles (what the controller uses);
- `true_orientation`: measured joint angles and the simulator's true torso orientation, which
  isolates the kinematics (link figures, joint readings) from the IMU's tilt error.
"""
from __future__ import annotations

import numpy as np


def com_foot_errors(scenario: str, seed: int = 0, seconds: float = 6.0, profile: str = "none") -> dict:
    """Per-frame errors [mm] (both soles on the ground) of the two estimates, and which frames stood."""
    from getup_core.kinematics import SUPPORT_TOLERANCE_M, BodyModel, measured_com_foot
    from services import figures as F
    from services.engine_setup import load_engine
    from services.loop import trial_loop
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    body = BodyModel.from_figures(F.figures())
    engine = load_engine()
    robot = SimRobot()
    fused, true_o, standing = [], [], []

    def observe(k, f, req, st, gt) -> bool:
        sim = robot.sim
        h = sim.true_sole_corners() @ sim.up
        if h.max() - h.min() > SUPPORT_TOLERANCE_M:
            return False
        truth = sim.true_com_foot()
        pitch, roll = sim.true_angles()
        fused.append(float(np.hypot(*(measured_com_foot(body, f.q, f.torso_pitch, f.torso_roll) - truth))))
        true_o.append(float(np.hypot(*(measured_com_foot(body, f.q, pitch, roll) - truth))))
        standing.append(st.state == "standing")
        return False

    try:
        trial_loop(robot, TrialSpec(scenario=scenario, seed=seed, profile=profile), engine.step,
                   int(seconds / 0.01), observe)
    finally:
        robot.close()
    return {"fused": np.array(fused), "true_orientation": np.array(true_o), "standing": np.array(standing, bool)}


def _pct(x: np.ndarray) -> dict:
    if x.size == 0:
        return {"frames": 0}
    return {"frames": int(x.size), "p50": round(float(np.percentile(x, 50)), 2),
            "p95": round(float(np.percentile(x, 95)), 2), "max": round(float(x.max()), 2)}


def run(seeds=(0, 1, 2)) -> dict:
    out = {"benchmark": "kinematics", "unit": "mm, |CoM_foot estimate - truth| on frames with both soles flat on the ground",
           "seeds": list(seeds)}
    for sc in ("front", "back"):
        errs = [com_foot_errors(sc, s) for s in seeds]
        cat = {k: np.concatenate([e[k] for e in errs]) for k in ("fused", "true_orientation", "standing")}
        out[sc] = {"fused": _pct(cat["fused"]), "true_orientation": _pct(cat["true_orientation"]),
                   "fused_while_standing": _pct(cat["fused"][cat["standing"]])}
    return out
