"""The monitor's 3D scene: every collision primitive where Bullet has it, and in the recording."""
from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from services.scene import Primitive, RobotScene, drawables, matrix_quat, quat_matrix, scene_update

SCENE = RobotScene()


def test_quaternions_round_trip_near_and_far_from_identity():
    rng = np.random.default_rng(3)
    for q in [np.array([0, 0, 0, 1.0]), np.array([1.0, 0, 0, 0]), np.array([0, 1.0, 0, 1.0]) / np.sqrt(2.0)] + \
             [v / np.linalg.norm(v) for v in rng.normal(size=(20, 4))]:
        back = matrix_quat(quat_matrix(q))
        assert min(np.abs(back - q).max(), np.abs(back + q).max()) < 1e-9
    Rs = np.stack([quat_matrix(v) for v in rng.normal(size=(8, 4))])
    assert np.array_equal(matrix_quat(Rs), np.stack([matrix_quat(R) for R in Rs])), "batched as one by one"


def test_every_primitive_sits_where_bullet_has_it_along_a_get_up():
    """Forward kinematics from the joint angles and the torso pose against Bullet's own link frames,
    mid get-up (arms, legs and head all away from zero): the scene is the simulated robot."""
    from services.runner import load_engine
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    robot, engine = SimRobot(), load_engine()
    frame = robot.reset(TrialSpec(scenario="back", seed=2, profile="lab"))
    assert {p[0] for p in SCENE.parts} >= {"torso", "Head", "LThigh", "RThigh", "l_ankle", "r_ankle", "RForeArm"}
    try:
        worst = 0.0
        for k in range(260):
            req, _ = engine.step(frame)
            frame = robot.step(req)
            if k % 65 != 64:
                continue
            sim = robot.sim
            pos, quat = sim.torso_pose()
            for pr, (link, _, shape, _) in zip(SCENE.primitives(sim.true_joint_angles(), pos, quat), SCENE.parts):
                i = sim.link_index[link]
                if i == -1:
                    lp, lo = pos, quat
                else:
                    st = sim.client.getLinkState(sim.robot, i, computeForwardKinematics=True)
                    lp, lo = st[4], st[5]
                p, o = pb.multiplyTransforms(lp, lo, shape["origin_xyz"], pb.getQuaternionFromEuler(shape["origin_rpy"]))
                worst = max(worst, float(np.linalg.norm(np.array(p) - pr.position)))
                assert abs(float(np.dot(o, pr.quaternion))) == pytest.approx(1.0, abs=1e-6), link
        # exact but for the right leg: Bullet couples RHipYawPitch to the one HipYawPitch motor by a
        # constraint that gives a little (0.4 mm at the right sole seen), the figures by identity
        assert worst < 1e-3, f"{worst * 1000:.4f} mm"
    finally:
        robot.close()


def test_the_scene_holds_every_primitive_and_draws_a_capsule_as_three():
    prims = SCENE.primitives(np.zeros(25), np.array([0.0, 0.0, 0.33]), np.array([0.0, 0.0, 0.0, 1.0]))
    d = drawables(prims)
    kinds = [p.kind for p in prims]
    assert len(d["cubes"]) == kinds.count("box") and len(d["spheres"]) == kinds.count("sphere")
    head = next(p for p in prims if p.link == "Head")
    assert 0.5 < head.position[2] < 0.6, "the head of a NAO standing straight, about 0.55 m up"
    cap = drawables([Primitive("x", "capsule", (0.02, 0.1), np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))])
    assert len(cap["cylinders"]) == 1 and [s[1][2] for s in cap["spheres"]] == [-0.05, 0.05]
    msg = scene_update("r1", prims, 1_500_000_000)
    assert msg.get_schema().name == "foxglove.SceneUpdate" and len(msg.encode()) > 500
    with pytest.raises(ValueError, match="link x: unknown primitive 'cone'"):
        drawables([Primitive("x", "cone", (1.0,), np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))])


def test_frame_pairs_put_each_frames_angles_on_the_same_frames_pose_in_any_arrival_order():
    """The two halves of a scene come on two keys in no fixed order, some never: every pair is of
    one frame, only every 4th frame pairs, a lone half is forgotten, and a reset starts afresh."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    from services.scene import FramePairs

    @settings(max_examples=200, deadline=None)
    @given(st.lists(st.tuples(st.integers(0, 60), st.booleans(), st.booleans()), max_size=80))
    def check(events):
        pairs = FramePairs(every=4, keep=16)
        got = []
        for frame, q_half, _ in events:
            p = pairs.add_q(frame, ("q", frame)) if q_half else pairs.add_truth(frame, ("gt", frame))
            if p is not None:
                got.append(p)
        for q, gt in got:
            assert q[0] == "q" and gt[0] == "gt" and q[1] == gt[1] and q[1] % 4 == 0
        assert len(pairs._q) + len(pairs._gt) <= 2 * (16 // 4 + 1)
    check()

    pairs = FramePairs(every=4, keep=16)
    assert pairs.add_truth(8, "gt8") is None and pairs.add_q(8, "q8") == ("q8", "gt8"), "truth first"
    assert pairs.add_q(12, "q12") is None and pairs.add_truth(12, "gt12") == ("q12", "gt12"), "angles first"
    assert pairs.add_q(13, "q13") is None and pairs.add_truth(13, "gt13") is None, "not a 4th frame"
    assert pairs.add_q(16, "q16") is None and pairs.add_q(40, "q40") is None
    assert pairs.add_truth(16, "gt16") is None, "frame 16's angles were forgotten 24 frames later"
    pairs.add_q(400, "old life")
    assert pairs.add_q(0, "q0") is None and pairs._q == {0: "q0"}, "a reset forgets the old life"
    assert pairs.add_truth(0, "gt0") == ("q0", "gt0")
