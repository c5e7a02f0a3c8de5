"""`make demo`: the main job on an embedded default.

Until the distributed demo exists this runs, in one process, a standing NAO that is pushed
over (scenario fall-front, seed 0) and prints what the simulator's ground truth saw.
"""
from __future__ import annotations

import math


def main(args=None) -> int:
    from getup_core.messages import JointRequest
    from services.sim import scenarios as S
    from services.sim.factory import TrialSpec, build

    sim, start, cond = build(TrialSpec(scenario="fall-front", seed=0))
    try:
        req = JointRequest(start.pose, S.get("fall-front").hold)
        print("demo: a standing NAO V5 (5.305 kg, 25 motors) is pushed in the back at t=0.3 s")
        for k in range(300):
            f = sim.step(req)
            if k % 50 == 0 or k == 299:
                gt = sim.ground_truth()
                print(f"  t={sim.time:4.2f}s  height {gt.torso_position[2]:.3f} m  pitch {math.degrees(gt.torso_pitch):6.1f} deg"
                      f"  (IMU {math.degrees(f.torso_pitch):6.1f})  touching: {', '.join(gt.contact_links) or '-'}")
        gt = sim.ground_truth()
        cls = S.orientation_class(math.degrees(gt.torso_pitch), math.degrees(gt.torso_roll))
        print(f"demo: the robot ended lying '{cls}' (expected 'front'); real-time factor "
              f"{sim.time / max(sim.physics_seconds, 1e-9):.1f}x")
        return 0 if cls == "front" else 1
    finally:
        sim.close()
