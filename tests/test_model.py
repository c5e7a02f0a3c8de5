"""The robot model: mass, joints, limits, and the committed URDF equals the generator's output."""
import pybullet as pb
import pytest

from getup_core.joints import JOINTS, MOTORS
from services import figures as F
from services.sim import urdf_gen


def test_committed_urdf_equals_generator():
    assert F.URDF_PATH.read_text(encoding="utf-8") == urdf_gen.generate(), \
        "urdf/nao_v5.urdf is stale: run `python -m services.sim.urdf_gen --write`"


@pytest.fixture(scope="module")
def loaded():
    from services.sim import quiet_stdout
    with quiet_stdout():
        cid = pb.connect(pb.DIRECT)
    body = pb.loadURDF(str(F.URDF_PATH), flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid)
    yield cid, body
    pb.disconnect(cid)


def test_total_mass_is_nao_v5(loaded):
    cid, body = loaded
    mass = sum(pb.getDynamicsInfo(body, j, physicsClientId=cid)[0] for j in range(-1, pb.getNumJoints(body, physicsClientId=cid)))
    assert mass == pytest.approx(5.305, abs=0.001)


def test_all_26_naoqi_joints_are_revolute_with_figures_limits(loaded):
    cid, body = loaded
    found = {}
    for j in range(pb.getNumJoints(body, physicsClientId=cid)):
        info = pb.getJointInfo(body, j, physicsClientId=cid)
        if info[2] == pb.JOINT_REVOLUTE:
            found[info[1].decode()] = info
    assert sorted(found) == sorted(JOINTS)
    assert len(JOINTS) == 26 and len(MOTORS) == 25
    for name, info in found.items():
        lo, hi = F.limits(name)
        assert info[8] == pytest.approx(lo) and info[9] == pytest.approx(hi)
        assert info[11] == pytest.approx(F.velocity_limit(name))


def test_effort_between_naoqi_and_80_percent_stall():
    for name in JOINTS:
        naoqi = F.joint(name)["effort_urdf"]
        stall = F.joint_level(name)["stall_torque_Nm"]
        assert naoqi - 1e-9 <= F.effort(name) <= max(naoqi, 0.8 * stall) + 1e-3


def test_core_joint_order_matches_figures():
    assert list(JOINTS) == F.joint_order()


def test_an_effort_fraction_override_scales_only_its_class():
    """`--effort-fraction arm=0.8` (the calibration's identification scans): the arms' torque at
    stiffness 1 is that fraction of stall (NAOqi's effort as the floor), the legs keep theirs."""
    from services import figures as F
    from services.sim.factory import TrialSpec, build
    from getup_core.joints import INDEX

    base = build(TrialSpec(scenario="back", seed=3, profile="lab"))
    scan = build(TrialSpec(scenario="back", seed=3, profile="lab", effort_fraction=(("arm", 0.8),)))
    try:
        sp, knee = INDEX["LShoulderPitch"], INDEX["LKneePitch"]
        ratio = F.effort("LShoulderPitch", {"arm": 0.8}) / F.effort("LShoulderPitch")
        assert ratio > 1.1
        assert scan[2].strength[sp] == pytest.approx(base[2].strength[sp] * ratio)
        assert scan[2].strength[knee] == base[2].strength[knee]
        assert scan[2].summary()["effort_fraction"] == {"arm": 0.8} and "effort_fraction" not in base[2].summary()
    finally:
        base[0].close()
        scan[0].close()
