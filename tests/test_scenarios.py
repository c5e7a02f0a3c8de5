"""Scenarios come about physically and settle where they should; the same seed, the same trial."""
import math

import numpy as np
import pytest

from getup_core.messages import JointRequest
from services.sim import scenarios as S
from services.sim.factory import TrialSpec, build

EXPECTED = {  # scenario -> (orientation class, torso height range [m])
    "standing": ("upright", (0.29, 0.34)),
    "sitting": ("upright", (0.17, 0.27)),
    "split": ("upright", (0.05, 0.20)),
    "front": ("front", (0.0, 0.12)),
    "back": ("back", (0.0, 0.12)),
    "side-left": ("left", (0.0, 0.15)),
    "side-right": ("right", (0.0, 0.15)),
    "front-on-arm": ("front", (0.0, 0.15)),
    "front-arm-stretched": ("front", (0.0, 0.12)),
    "back-arm-stretched": ("back", (0.0, 0.12)),
    "fall-front": ("front", (0.0, 0.12)),
    "fall-back": ("back", (0.0, 0.12)),
}


def test_every_scenario_has_an_expectation():
    assert set(EXPECTED) == set(S.SCENARIOS)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_scenario_settles_to_its_orientation(name):
    sim, start, _ = build(TrialSpec(scenario=name, seed=11))
    try:
        assert start.notes["posed_penetration"] == [], "posed in interpenetration"
        sc = S.get(name)
        req = JointRequest(start.pose, sc.hold)
        for _ in range(250 if sc.is_fall else 50):
            sim.step(req)
        gt = sim.ground_truth()
        p, r = math.degrees(gt.torso_pitch), math.degrees(gt.torso_roll)
        cls, (zlo, zhi) = EXPECTED[name]
        assert S.orientation_class(p, r) == cls, f"{name}: pitch {p:.1f} roll {r:.1f}"
        assert zlo <= gt.torso_position[2] <= zhi, f"{name}: torso height {gt.torso_position[2]:.3f}"
        if name == "standing":
            assert set(gt.contact_links) == {"l_ankle", "r_ankle"}
        if name in ("front", "fall-front"):
            assert p == pytest.approx(90, abs=20)
        if name in ("back", "fall-back"):
            assert p == pytest.approx(-90, abs=20)
        if name.startswith("side"):
            assert abs(r) == pytest.approx(90, abs=25)
        # the IMU fusion agrees with the truth when lying still
        f = sim.last_frame
        assert math.degrees(f.torso_pitch) == pytest.approx(p, abs=5)
        assert math.degrees(f.torso_roll) == pytest.approx(r, abs=5)
    finally:
        sim.close()


def _trace(seed, profile="dr", frames=40):
    sim, start, _ = build(TrialSpec(scenario="back", seed=seed, profile=profile))
    try:
        rng = np.random.default_rng(123)
        out = []
        for _ in range(frames):
            a = start.pose + np.radians(rng.uniform(-5, 5, start.pose.size))
            out.append(sim.step(JointRequest(a, np.full(a.size, 0.6))).to_dict())
        return out, sim.ground_truth().to_dict()
    finally:
        sim.close()


def test_same_seed_gives_bit_identical_frames():
    a, gta = _trace(5)
    b, gtb = _trace(5)
    assert a == b and gta == gtb
    c, _ = _trace(6)
    assert c != a


def test_same_seed_gives_bit_identical_frames_in_a_fresh_process():
    """Campaign workers and the bus simulator are separate processes: the world must not depend
    on what else ran in this one (Bullet's pair order, RNG state)."""
    import multiprocessing as mp

    with mp.get_context("spawn").Pool(1) as pool:
        there = pool.apply(_trace, (5,))
    _trace(6)  # something else ran here first
    here = _trace(5)
    assert here == there


def test_profile_none_still_perturbs_the_start_and_the_noise():
    a, _ = _trace(1, "none", 5)
    b, _ = _trace(2, "none", 5)
    assert a[0]["q"] != b[0]["q"]


@pytest.mark.parametrize("profile", ["none", "lab", "demo", "dr", "stress", "naoqi_effort"])
def test_profiles_build(profile):
    sim, start, cond = build(TrialSpec(scenario="back", seed=3, profile=profile))
    try:
        assert cond.profile == profile
        if profile == "naoqi_effort":
            from services import figures as F
            from getup_core.joints import INDEX
            i = INDEX["LKneePitch"]
            assert cond.strength[i] * F.effort("LKneePitch") == pytest.approx(F.joint("LKneePitch")["effort_urdf"])
        sim.step(JointRequest(start.pose, np.full(start.pose.size, 0.5)))
    finally:
        sim.close()


def test_slope_tilts_gravity_towards_the_head():
    sim, start, _ = build(TrialSpec(scenario="back", seed=3, slope_deg=5.0, slope_dir="downhill"))
    try:
        pos, quat = sim.torso_pose()
        import pybullet as pb
        R = np.array(pb.getMatrixFromQuaternion(quat)).reshape(3, 3)
        head = R[:, 2].copy(); head[2] = 0; head /= np.linalg.norm(head)
        g = sim.gravity
        along = float(np.dot(g, head)) / np.linalg.norm(g)
        assert along == pytest.approx(math.sin(math.radians(5.0)), abs=0.02), "gravity pulls towards the head"
    finally:
        sim.close()


def test_bottle_impulse_from_the_pendulum():
    from services.sim.world import bottle_impulse
    v = math.sqrt(2 * 9.81 * 0.5 * (1 - math.cos(math.radians(80))))
    assert bottle_impulse() == pytest.approx(0.52 * v)
    assert 1.4 < bottle_impulse() < 1.6
