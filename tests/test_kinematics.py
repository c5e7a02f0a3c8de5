"""Kinematics: the whole-body CoM and CoM_foot against the figures and the simulator's ground truth."""
import math
import subprocess
import sys

import numpy as np
import pytest

from getup_core.joints import INDEX, N_MOTORS
from getup_core.kinematics import HEADING_BLEND, BodyModel, com_foot, heading, measured_com_foot, up_from_angles
from getup_core.imu_fusion import angles_from_up
from services import figures as F

BODY = BodyModel.from_figures(F.figures())


def test_zero_pose_com_and_mass_match_the_figures():
    com, corners = BODY.com_and_soles(np.zeros(N_MOTORS))
    expected = F.figures()["meta"]["zero_pose_heights"]["whole_body_com_in_torso_frame"]
    assert np.allclose(com, expected, atol=5e-5)
    assert BODY.total_mass == pytest.approx(F.figures()["meta"]["total_mass_model"], abs=1e-4)
    height = F.figures()["meta"]["zero_pose_heights"]["torso_origin_above_ground"]
    assert np.allclose(corners[:, 2], -height, atol=1e-4)


@pytest.mark.parametrize("pitch, roll", [(0.3, -0.2), (-1.0, 0.4), (2.0, 0.1)])
def test_up_vector_inverts_the_fused_angles(pitch, roll):
    assert angles_from_up(up_from_angles(pitch, roll)) == pytest.approx((pitch, roll))


def test_com_foot_is_frame_independent_and_follows_a_lifted_foot():
    q = np.zeros(N_MOTORS)
    q[INDEX["LKneePitch"]] = q[INDEX["RKneePitch"]] = math.radians(40)
    q[INDEX["LHipPitch"]] = q[INDEX["RHipPitch"]] = math.radians(-20)
    q[INDEX["LAnklePitch"]] = q[INDEX["RAnklePitch"]] = math.radians(-20)
    com, corners = BODY.com_and_soles(q)
    cf = com_foot(com, corners, np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]))
    # the same bodies rotated about a random axis and shifted give the same CoM_foot
    a = 0.4
    R = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    moved = com_foot(R @ com + 1.0, corners @ R.T + 1.0, R @ np.array([0.0, 0.0, 1.0]), R @ np.array([1.0, 0.0, 0.0]))
    assert moved == pytest.approx(cf, abs=1e-9)
    # lifting the right foot by 5 cm leaves only the left sole in the support rectangle
    lifted = corners.copy()
    lifted[4:, 2] += 0.05
    one = com_foot(com, lifted, np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]))
    left_centre_y = (corners[:4, 1].min() + corners[:4, 1].max()) / 2
    assert one[1] == pytest.approx(1000 * (com[1] - left_centre_y))


def _rot(axis: np.ndarray, a: float) -> np.ndarray:
    k = axis / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def test_com_foot_frame_follows_the_feet_when_the_torso_nears_lying():
    """Lying with the feet planted, the torso's x points nearly along the floor normal: its flattened
    direction is undefined, so CoM_foot's x must be the feet's heading, and a 1 deg error in up
    must move CoM_foot by about a millimetre, not by the frame's turn."""
    q = np.zeros(N_MOTORS)
    for side in "LR":  # the soles at right angles to the trunk: on the floor, the torso lies
        q[INDEX[side + "HipPitch"]] = math.radians(-88)
        q[INDEX[side + "KneePitch"]] = math.radians(60)
        q[INDEX[side + "AnklePitch"]] = math.radians(-60)
    com, corners = BODY.com_and_soles(q)
    n = np.cross(corners[1] - corners[0], corners[2] - corners[0])
    up = n / np.linalg.norm(n) * np.sign(n @ (com - corners[0]))  # the soles' normal, towards the body
    x = np.array([1.0, 0.0, 0.0])
    assert abs(float(x @ up)) > HEADING_BLEND[1]  # this torso counts as lying
    feet = corners[0] + corners[1] - corners[2] - corners[3] + corners[4] + corners[5] - corners[6] - corners[7]
    feet = feet - (feet @ up) * up
    assert heading(corners, up, x) == pytest.approx(feet / np.linalg.norm(feet), abs=1e-9)
    base = com_foot(com, corners, up, x)
    for axis in (np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.array([0, 0, 1.0])):
        tilted = _rot(axis, math.radians(1.0)) @ up
        assert np.hypot(*(com_foot(com, corners, tilted, x) - base)) < 4.0
    # upright (below the blend) the frame is the torso's x flattened, as the setpoints were taken
    up_upright = np.array([0.0, 0.0, 1.0])
    assert heading(corners, up_upright, x) == pytest.approx(x, abs=1e-12)
    # where the torso's and the feet's headings agree the blend is continuous: a small change of
    # tilt inside it turns the frame a little; where they are opposed (head below the hips) the
    # nearer end is taken, never their cancelling sum
    c = HEADING_BLEND[0] + 0.25 * (HEADING_BLEND[1] - HEADING_BLEND[0])  # the torso's end is nearer
    u1, u2 = (np.array([v, 0.0, math.sqrt(1 - v * v)]) for v in (c, c + 1e-4))
    h1 = heading(corners, u1, -x)
    assert float(h1 @ heading(corners, u1, x)) < 0  # -x agrees with these feet, x opposes them: x's own
    assert np.linalg.norm(h1 - heading(corners, u2, -x)) < 1e-2
    for v in (c - 0.01, c + 0.01):
        u = np.array([v, 0.0, math.sqrt(1 - v * v)])
        assert abs(float(np.linalg.norm(heading(corners, u, x))) - 1.0) < 1e-9


def test_kinematics_against_the_simulators_ground_truth_along_a_get_up():
    """Both soles on the ground: with the true torso orientation the kinematics is within 3 mm of
    Bullet's truth; with the IMU's fused angles the tilt error adds to it, which the engine's feet
    reference removes where the soles lie flat (bench kinematics)."""
    from services.bench_kinematics import com_foot_errors

    e = com_foot_errors("front", seed=0)
    assert e["true_orientation"].size > 200
    assert float(np.max(e["true_orientation"])) <= 3.0
    standing = e["fused"][e["standing"]]
    assert standing.size > 100 and float(np.median(standing)) <= 3.0
    # Soles flat on the floor (5 mm band) of a new robot: the soles as the reference of up remove
    # the fused tilt's error, which the fused estimate keeps (docs/methods.md, "CoM_foot").
    flat = e["spread"] <= 0.005
    assert flat.sum() > 200
    feet, fused = e["feet_reference"][flat], e["fused"][flat]
    assert float(np.median(feet)) <= 1.5 and float(np.median(feet)) < float(np.median(fused))
    assert float(np.percentile(feet, 95)) < float(np.percentile(fused, 95)) / 2
    # The engine's estimate (the feet reference) within 3 mm on nearly every flat-soles frame.
    assert float(np.mean(e["feet_reference"][flat] <= 3.0)) >= 0.95


def test_feet_reference_within_3_mm_along_the_back_get_up():
    """The back get-up lies on its back with the feet planted (ErrorPhase_1/12) before it sits
    up: there the feet's heading keeps CoM_foot within 3 mm on 95 % of the flat-soles frames."""
    from services.bench_kinematics import com_foot_errors

    e = com_foot_errors("back", seed=0)
    flat = e["spread"] <= 0.005
    assert flat.sum() > 200
    assert float(np.percentile(e["feet_reference"][flat], 95)) <= 3.0


def test_the_controller_side_never_loads_the_simulator():
    code = ("import sys; import services.motion_loader as m, services.figures as F; "
            "from getup_core.kinematics import BodyModel; m.load_dir(); BodyModel.from_figures(F.figures()); "
            "print('pybullet' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_engine_takes_the_feet_reference_by_default():
    """The balancer's CoM_foot is the feet reference unless --com-reference fused; a bad name is refused."""
    from getup_core.messages import SensorFrame
    from getup_core.engine import EngineConfig
    from services.engine_setup import EngineOptions, load_engine
    from getup_core.joints import N_MOTORS

    assert load_engine().cfg.com_reference == "feet"
    assert load_engine(EngineOptions(com_reference="fused")).cfg.com_reference == "fused"
    with pytest.raises(ValueError, match="--com-reference 'imu'"):
        EngineOptions(com_reference="imu")
    with pytest.raises(ValueError, match="EngineConfig.com_reference 'imu'"):
        EngineConfig(com_reference="imu")
    body = BodyModel.from_figures(F.figures())
    q = np.zeros(N_MOTORS)
    tilted = dict(frame=0, time=0.0, q=q, q_request=q, stiffness=np.ones(N_MOTORS), torque=np.zeros(N_MOTORS),
                  temperature=np.full(N_MOTORS, 30.0), gyro=np.zeros(3), accel=np.array([0.0, 0.0, 9.81]),
                  torso_pitch=np.radians(5.0), torso_roll=0.0, fsr_left=np.full(4, 6.0), fsr_right=np.full(4, 6.0))
    f = SensorFrame(**tilted)
    from getup_core.kinematics import feet_reference_com_foot
    cf, used = feet_reference_com_foot(body, f.q, f.torso_pitch, f.torso_roll, 48.0)
    assert used  # loaded, both soles on one plane: the fused 5 deg tilt does not enter
    assert np.allclose(cf, com_foot(*body.com_and_soles(q), np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])))
    assert not np.allclose(cf, measured_com_foot(body, q, f.torso_pitch, f.torso_roll), atol=5.0)
    unloaded, used = feet_reference_com_foot(body, q, f.torso_pitch, f.torso_roll, 1.0)
    assert not used and np.allclose(unloaded, measured_com_foot(body, q, f.torso_pitch, f.torso_roll))
    # A foot lifted parallel to the other (as one tucked under the seat): not one plane, fused angles.
    lifted = q.copy()
    lifted[INDEX["LHipPitch"]], lifted[INDEX["LKneePitch"]], lifted[INDEX["LAnklePitch"]] = np.radians([-30.0, 60.0, -30.0])
    cf2, used2 = feet_reference_com_foot(body, lifted, f.torso_pitch, f.torso_roll, 48.0)
    assert not used2 and np.allclose(cf2, measured_com_foot(body, lifted, f.torso_pitch, f.torso_roll))
    # Both soles parallel and loaded but 20 deg off the fused up (the squat's robot on its toes or
    # heels): their plane is not the floor, the fused angles give up.
    tipped, used3 = feet_reference_com_foot(body, q, np.radians(20.0), 0.0, 48.0)
    assert not used3 and np.allclose(tipped, measured_com_foot(body, q, np.radians(20.0), 0.0))
    _, used4 = feet_reference_com_foot(body, q, np.radians(9.0), 0.0, 48.0)
    assert used4, "within 10 deg (the fusion's tilt error): the soles stay the reference"


def _naive_com_and_soles(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """An independent reference: each joint's 4x4 transform from the figures, multiplied joint by
    joint down each chain (scipy-free Rodrigues), the CoM as the mass-weighted sum of link CoMs."""
    fig = F.figures()
    links, joints = fig["links"], fig["joints"]
    world = {"torso": np.eye(4)}
    pending = [j for j in fig["meta"]["joint_order"] if joints[j]["child"] in links]
    while pending:
        for name in list(pending):
            j = joints[name]
            if j["parent"] not in world:
                continue
            a = np.asarray(j["axis"], float)
            a = a / np.linalg.norm(a)
            k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
            t = q[INDEX[name]]
            T = np.eye(4)
            T[:3, :3] = np.eye(3) + math.sin(t) * k + (1 - math.cos(t)) * (k @ k)
            T[:3, 3] = j["origin_xyz"]
            world[j["child"]] = world[j["parent"]] @ T
            pending.remove(name)
    m = sum(float(links[n]["mass"]) for n in world)
    com = sum(float(links[n]["mass"]) * (world[n] @ np.r_[np.asarray(links[n]["com"], float), 1.0])[:3]
              for n in world) / m
    corners = [(world[foot] @ np.r_[c, 1.0])[:3] for foot, side in (("l_ankle", 0), ("r_ankle", 1))
               for c in BODY.sole[side]]
    return com, np.array(corners), (world["l_ankle"][:3, 2], world["r_ankle"][:3, 2])


def test_the_batched_forward_pass_equals_a_joint_by_joint_reference():
    """The controller's forward pass (chains advanced together, one 4x4 product per depth, the CoM
    as one product with mass-weighted link CoMs) is a speed trick; it must give the plain
    per-joint chain's CoM and sole corners for any angles, to rounding."""
    rng = np.random.default_rng(5)
    for _ in range(25):
        q = rng.uniform(-2.0, 2.0, N_MOTORS)
        com, corners, (nl, nr) = BODY.com_soles_normals(q)
        ref_com, ref_corners, (ref_nl, ref_nr) = _naive_com_and_soles(q)
        assert np.allclose(com, ref_com, atol=1e-12)
        assert np.allclose(corners, ref_corners, atol=1e-12)
        assert np.allclose(nl, ref_nl, atol=1e-12) and np.allclose(nr, ref_nr, atol=1e-12)


def _numpy_heading(corners, u, forward):
    """heading as plain numpy (the formulation before it moved to floats)."""
    def flat(v):
        v = v - (v @ u) * u
        return v / np.linalg.norm(v)
    lo, hi = HEADING_BLEND
    w = min(1.0, max(0.0, (abs(forward @ u) / np.linalg.norm(forward) - lo) / (hi - lo)))
    torso = flat(forward)
    if w == 0.0:
        return torso
    feet = flat(corners[[0, 1, 4, 5]].sum(0) - corners[[2, 3, 6, 7]].sum(0))
    if w == 1.0 or torso @ feet < 0.0:
        return feet if w >= 0.5 else torso
    x = (1.0 - w) * torso + w * feet
    return x / np.linalg.norm(x)


def _numpy_com_foot(com, corners, up, forward, tolerance=0.03):
    """com_foot as plain numpy (the formulation before it moved to floats), for comparison."""
    u = up / np.linalg.norm(up)
    x = _numpy_heading(corners, u, forward)
    y = np.cross(u, x)
    B = np.stack([x, y, u], axis=1)
    pts = corners @ B
    low = pts[pts[:, 2] <= pts[:, 2].min() + tolerance]
    c = com @ B
    return 1000.0 * (c[:2] - (low.min(0)[:2] + low.max(0)[:2]) / 2)


def test_com_foot_on_floats_equals_the_numpy_formulation():
    rng = np.random.default_rng(6)
    for _ in range(200):
        q = rng.uniform(-1.5, 1.5, N_MOTORS)
        com, corners = BODY.com_and_soles(q)
        up = up_from_angles(rng.uniform(-3.0, 3.0), rng.uniform(-1.5, 1.5)) * rng.uniform(0.5, 2.0)
        fwd = np.array([1.0, 0.0, 0.0])
        assert np.allclose(com_foot(com, corners, up, fwd), _numpy_com_foot(com, corners, up, fwd), atol=1e-9)
