"""Named, seeded start situations: how the robot lies (or stands) when a trial begins.

Every scenario comes about physically: the robot is posed in the air with its lowest point
1.5 cm above the floor (never in interpenetration), then settles while holding the pose at the
scenario's stiffness, until it is still. Falls start standing and are pushed over. The seed
perturbs every joint by a few degrees, the torso tilt, the heading and the position, under
every randomization profile (also `none`).

Poses are in degrees, B-Human's limb order: arm = [ShoulderPitch, ShoulderRoll, ElbowYaw,
ElbowRoll, WristYaw, Hand]; leg = [HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch,
AnkleRoll]. Right limbs are given explicitly (mirrored by hand where the pose is symmetric).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb

from getup_core.joints import INDEX, N_MOTORS
from getup_core.messages import JointRequest

from .simulator import Simulator
from .world import Push

ARM = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw", "Hand")
LEG = ("HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")

START_JOINT_PERTURB_DEG = 3.0
START_TILT_PERTURB_DEG = 3.0
START_POSITION_PERTURB_M = 0.05
DROP_CLEARANCE_M = 0.015
SETTLE_MIN_S, SETTLE_MAX_S = 0.5, 3.0


def pose_vector(head=(0.0, 0.0), larm=(90, 14, 0, -5, -90, 0), rarm=(90, -14, 0, 5, 90, 0),
                lleg=(0, 0, 0, 0, 0, 0), rleg=(0, 0, 0, 0, 0, 0)) -> np.ndarray:
    """A MOTORS-ordered angle vector [rad] from limb lists in degrees (RHipYawPitch ignored)."""
    a = np.zeros(N_MOTORS)
    a[INDEX["HeadYaw"]], a[INDEX["HeadPitch"]] = map(math.radians, head)
    for side, arm, leg in (("L", larm, lleg), ("R", rarm, rleg)):
        for j, v in zip(ARM, arm):
            a[INDEX[side + j]] = math.radians(v)
        for j, v in zip(LEG, leg):
            if side == "R" and j == "HipYawPitch":
                continue
            a[INDEX[side + j]] = math.radians(v)
    return a


# Hand joint: 0 = closed; angles in degrees as everywhere here (0..57.3 deg = 0..1 rad).
STAND_LEGS = (0, 0, -23.2, 52.5, -29.2, 0)
# Arms 12 deg out (B-Human: 7): the primitive hip spheres are wider than the real pelvis shell.
STAND = pose_vector(larm=(90, 12, 0, -2.5, -90, 0), rarm=(90, -12, 0, 2.5, 90, 0), lleg=STAND_LEGS, rleg=STAND_LEGS)
SIT_LEGS = (0, 0, -50, 121.1, -67.8, 0)  # B-Human's sit (squat) pose


def stiffness_vector(head: float, arms: float, legs: float) -> np.ndarray:
    s = np.full(N_MOTORS, legs)
    s[INDEX["HeadYaw"]] = s[INDEX["HeadPitch"]] = head
    for side in "LR":
        for j in ARM:
            s[INDEX[side + j]] = arms
    return s


@dataclass
class Scenario:
    name: str
    description: str
    pose: np.ndarray
    pitch_deg: float  # nominal torso tilt when posed
    roll_deg: float
    hold: np.ndarray  # stiffness the pose is held with while settling (and by `sim`)
    expect: str  # expected orientation class after settling: upright, sitting, front, back, left, right
    push: str | None = None  # falls: 'back' pushes forwards (hit on the back), 'front' backwards
    perturb_deg: float = START_JOINT_PERTURB_DEG
    settle: bool = True

    @property
    def is_fall(self) -> bool:
        return self.push is not None

    @property
    def on_feet(self) -> bool:
        """Starts with its weight on the feet: the torso tilt follows from flat soles."""
        return self.name in ("standing", "sitting") or self.is_fall


def _lying(name, desc, pose, pitch, roll, expect, arms=0.3, legs=0.3) -> Scenario:
    return Scenario(name, desc, pose, pitch, roll, stiffness_vector(0.3, arms, legs), expect)


SCENARIOS: dict[str, Scenario] = {s.name: s for s in [
    Scenario("standing", "upright in the stand pose", STAND, 0, 0, stiffness_vector(0.4, 0.75, 0.75), "upright"),
    Scenario("sitting", "squatting on the feet, B-Human's sit pose", pose_vector(
        larm=(90, 10, -90, -8, -90, 0), rarm=(90, -10, 90, 8, 90, 0), lleg=SIT_LEGS, rleg=SIT_LEGS),
        5, 0, stiffness_vector(0.3, 0.5, 0.6), "sitting"),
    Scenario("split", "sitting on the floor, legs spread wide (end of the back get-up, the keeper's block)",
             pose_vector(head=(0, 20), larm=(119, 18, -71, -31, -90, 0), rarm=(119, -18, 71, 31, 90, 0),
                         lleg=(-67.9, 18.6, -91.0, 75.5, 51.6, -4.8), rleg=(-67.9, -18.6, -91.0, 75.5, 51.6, 4.8)),
             -15, 0, stiffness_vector(0.3, 0.8, 0.7), "split"),
    _lying("front", "prone, arms along the body", pose_vector(), 90, 0, "front"),
    _lying("back", "supine, arms along the body", pose_vector(), -90, 0, "back"),
    _lying("side-left", "lying on the left side, the lower arm under the head, the upper leg forward", pose_vector(
        larm=(-100, 20, 0, -5, -90, 0), rarm=(90, -14, 0, 5, 90, 0), lleg=(0, 5, -10, 10, 0, 0), rleg=(0, -5, -50, 60, 0, 0)),
        0, -90, "left"),
    _lying("side-right", "lying on the right side, the lower arm under the head, the upper leg forward", pose_vector(
        larm=(90, 14, 0, -5, -90, 0), rarm=(-100, -20, 0, 5, 90, 0), lleg=(0, 5, -50, 60, 0, 0), rleg=(0, -5, -10, 10, 0, 0)),
        0, 90, "right"),
    _lying("front-on-arm", "prone, the left arm trapped under the chest after a dive", pose_vector(
        larm=(40, -18, -60, -65, 0, 0), rarm=(90, -14, 0, 5, 90, 0)), 90, 0, "front"),
    _lying("front-arm-stretched", "prone, the left arm stretched out above the head after a dive", pose_vector(
        larm=(-100, 15, 0, -5, -90, 0), rarm=(90, -14, 0, 5, 90, 0)), 90, 0, "front"),
    _lying("back-arm-stretched", "supine, the left arm stretched out above the head after a dive", pose_vector(
        larm=(-100, 15, 0, -5, -90, 0), rarm=(90, -14, 0, 5, 90, 0)), -90, 0, "back"),
    Scenario("fall-front", "standing, pushed over forwards (hit on the back)", STAND, 0, 0,
             stiffness_vector(0.4, 0.75, 0.75), "front", push="back"),
    Scenario("fall-back", "standing, pushed over backwards (hit on the front)", STAND, 0, 0,
             stiffness_vector(0.4, 0.75, 0.75), "back", push="front"),
]}

FALL_PUSH_TIME = 0.3  # s after the trial starts
FALL_PUSH_IMPULSE = 4.0  # N s on the chest: enough to topple a standing NAO every time


def get(name: str) -> Scenario:
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r} (choose from {', '.join(SCENARIOS)})")
    return SCENARIOS[name]


def orientation_class(pitch_deg: float, roll_deg: float) -> str:
    """Coarse orientation of the torso, as a person would name it."""
    if abs(roll_deg) > 55:
        return "right" if roll_deg > 0 else "left"
    if pitch_deg > 55:
        return "front"
    if pitch_deg < -55:
        return "back"
    return "upright"


@dataclass
class Start:
    """What setup did: the perturbed pose (true angles), heading and how long settling took."""

    pose: np.ndarray
    heading: float
    settle_s: float
    notes: dict = field(default_factory=dict)


def _torso_quat(pitch_deg: float, roll_deg: float, heading: float) -> list[float]:
    """World orientation of the torso for a nominal pitch/roll (see imu_fusion's convention)."""
    q_tilt = pb.getQuaternionFromEuler([math.radians(roll_deg), math.radians(pitch_deg), 0.0])
    q_yaw = pb.getQuaternionFromEuler([0.0, 0.0, heading])
    return list(pb.multiplyTransforms([0, 0, 0], q_yaw, [0, 0, 0], q_tilt)[1])


def head_heading(pitch_deg: float, roll_deg: float, heading: float) -> float:
    """World heading of the robot's head direction (torso +z projected), or of its front if upright."""
    R = np.array(pb.getMatrixFromQuaternion(_torso_quat(pitch_deg, roll_deg, heading))).reshape(3, 3)
    z = R[:, 2]
    if math.hypot(z[0], z[1]) < 0.5:
        z = R[:, 0]
    return math.atan2(z[1], z[0])


def _feet_flat(sim: Simulator, pose: np.ndarray, quat, xy) -> list[float]:
    """Rotate the whole robot so that the mean sole normal points straight up."""
    c = sim.client
    normals = []
    for link in ("l_ankle", "r_ankle"):
        R = np.array(pb.getMatrixFromQuaternion(c.getLinkState(sim.robot, sim.link_index[link])[5])).reshape(3, 3)
        normals.append(R[:, 2])
    n = np.mean(normals, axis=0)
    n /= np.linalg.norm(n)
    axis = np.cross(n, [0.0, 0.0, 1.0])
    s = float(np.linalg.norm(axis))
    if s < 1e-9:
        return list(quat)
    angle = math.atan2(s, float(n[2]))
    corr = pb.getQuaternionFromAxisAngle((axis / s).tolist(), angle)
    quat = list(pb.multiplyTransforms([0, 0, 0], corr, [0, 0, 0], quat)[1])
    sim.set_pose(pose, [xy[0], xy[1], 1.0], quat)
    return quat


def stand_in_place(sim: Simulator) -> None:
    """Stand the robot on flat feet in the stand pose where it lies, at rest, holding the pose; the
    motors keep their state (heat) and the clock runs on."""
    pos, _ = sim.torso_pose()
    xy = (float(pos[0]), float(pos[1]))
    quat = _torso_quat(0.0, 0.0, sim.head_heading)
    sim.set_pose(STAND, [xy[0], xy[1], 1.0], quat)
    quat = _feet_flat(sim, STAND, quat, xy)
    sim.set_pose(STAND, [xy[0], xy[1], 1.0 - sim.lowest_point() + 0.002], quat)
    sim.hold(STAND, get("standing").hold)


def setup(sim: Simulator, scenario: Scenario, rng: np.random.Generator) -> Start:
    """Pose, drop and settle the robot; afterwards sim.time is 0 and the IMU is at rest."""
    lo, hi = sim.params.lower, sim.params.upper
    pose = np.clip(scenario.pose + np.radians(rng.uniform(-scenario.perturb_deg, scenario.perturb_deg, N_MOTORS)), lo, hi)
    pitch = scenario.pitch_deg + rng.uniform(-START_TILT_PERTURB_DEG, START_TILT_PERTURB_DEG)
    roll = scenario.roll_deg + rng.uniform(-START_TILT_PERTURB_DEG, START_TILT_PERTURB_DEG)
    heading = float(rng.uniform(-math.pi, math.pi))
    xy = rng.uniform(-START_POSITION_PERTURB_M, START_POSITION_PERTURB_M, 2)
    sim.set_gravity_heading(head_heading(scenario.pitch_deg, scenario.roll_deg, heading))
    quat = _torso_quat(pitch, roll, heading)
    sim.set_pose(pose, [xy[0], xy[1], 1.0], quat)
    if scenario.on_feet:
        quat = _feet_flat(sim, pose, quat, xy)
    clearance = DROP_CLEARANCE_M if scenario.expect not in ("upright",) else 0.002
    z = 1.0 - sim.lowest_point() + clearance
    sim.set_pose(pose, [xy[0], xy[1], z], quat)
    pen = sim.self_penetration()
    sim.hold(pose, scenario.hold)
    sim.reset_imu()
    req = JointRequest(pose, scenario.hold)
    still = 0
    n = 0
    while n < int(SETTLE_MAX_S / 0.01):
        sim.step(req)
        n += 1
        q, qd, _ = sim.joint_states()
        v, w = sim.client.getBaseVelocity(sim.robot)
        if np.mean(np.abs(qd)) < 0.05 and np.linalg.norm(v) < 0.01 and np.linalg.norm(w) < 0.05:
            still += 1
        else:
            still = 0
        if n * 0.01 >= SETTLE_MIN_S and still >= 10:
            break
    settle_s = n * 0.01
    sim.frame = 0
    sim.time = 0.0
    sim._add_step()
    if scenario.is_fall:
        sim.cfg.world.pushes.append(Push(FALL_PUSH_TIME, scenario.push, impulse=FALL_PUSH_IMPULSE))
    return Start(pose=pose, heading=heading, settle_s=settle_s, notes={"posed_penetration": pen})
