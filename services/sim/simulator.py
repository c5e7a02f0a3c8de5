"""The simulated NAO V5 in PyBullet: one robot, one world, stepped in 10 ms frames.

`Simulator.step(request)` takes a JointRequest, runs one frame of physics (several substeps,
the actuator law applied in each), and returns the SensorFrame the robot measured. The
ground truth (`ground_truth()`) is for evaluation only; the controller never sees it.

Physics settings (docs/physics.md, "Physics step"): a 2.5 ms step, four substeps per 10 ms frame,
50 solver iterations (at 5 ms the front's arm push depended on the step; docs/calibration.md).
The non-contact constraints (motors, the HipYawPitch gear, joint limits) get one sweep per
iteration, and three while the gear's residual is above GEAR_TOLERANCE_DEG: the
residual is the solver's own error signal (the two HipYawPitch joints are one motor), so the
extra work is spent where the solution is off, and the gear stays within about 1 deg. 50
iterations, not Bullet's cheaper 15, because at 15 the campaigns' rates moved with the physics
step by more than their binomial spread (docs/calibration.md, "Numerics"); `--solver` reruns any
trial with other settings.
"""
from __future__ import annotations

import math
import os
import tempfile
import time as _time
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb
from pybullet_utils import bullet_client

from getup_core.imu_fusion import angles_from_up
from getup_core.kinematics import BodyModel, com_foot
from getup_core.joints import INDEX, MOTORS
from getup_core.messages import FRAME_SECONDS, GroundTruth, JointRequest, SensorFrame

from .. import figures as F
from . import quiet_stdout
from . import urdf_gen
from .actuators import PHYSICS_STEP, ActuatorParams, Actuators  # noqa: F401  (PHYSICS_STEP re-exported)
from .profiles import Condition
from .sensors import SensorModel, fsr_box, fsr_split
from .world import CHEST_OFFSET, World

SOLVER_ITERATIONS = 50  # converged: the rates agree with 2 ms and 1 ms steps (docs/calibration.md)
# Bullet's numNonContactInnerIterations (sweeps over motors, gear, joint limits per iteration),
# adapted to the HipYawPitch gear residual: BOOST_INNER_ITERATIONS for BOOST_STEPS physics steps
# whenever the residual after a step exceeds GEAR_TOLERANCE_DEG, else SOLVER_INNER_ITERATIONS.
# A fixed count (--solver I,N) turns the adaptation off.
SOLVER_INNER_ITERATIONS = 1
BOOST_INNER_ITERATIONS = 3
GEAR_TOLERANCE_DEG = 0.5
BOOST_STEPS = 2

# LHand and RHand each turn a 2 g gripper link that has no collision shape, an isotropic inertia and
# its CoM on the joint axis: turning it changes nothing about the robot's dynamics. So Bullet does
# not drive them (two motor rows fewer), and the simulator moves the hands itself with the same
# servo law (delay, lag, velocity limit, play, stiffness); their readings come from that. Bullet's
# hand joints are free rotors: unpowered, their limits opened (KINEMATIC_ROTOR_LIMIT) so that the
# rotor never strikes a stop, and not reset while stepping (a reset costs Bullet work every step,
# and a stop struck between resets as much again; docs/physics.md). Their angle in Bullet means
# nothing; `sync_kinematic_joints` sets it to the hand's before a snapshot. (Fixed joints instead
# opened the HipYawPitch gear's residual, for reasons not found.)
KINEMATIC_JOINTS = ("LHand", "RHand")

# Friction. Bullet multiplies the two bodies' coefficients of a contact. The robot's links get
# LINK_FRICTION, so two of its links rub with LINK_FRICTION^2 (0.49: plastic shell on plastic
# shell), and the ground gets mu / LINK_FRICTION, so a link on the ground has exactly the world's
# mu (`--friction 0.7` is a floor-to-link mu of 0.7; tested with a sliding box).
LINK_FRICTION = 0.7


# Contact compliance. Every robot link touches the world (and itself) through a spring-damper per
# contact point instead of Bullet's rigid contact with its per-step error correction (ERP), whose
# outcomes depended on the physics step. The stiffness is of the order of turf under a test foot
# (an assumption for SPL turf); the damping about critical for a 1 kg link on one point. Sources,
# sensitivity and the step check: docs/robot-model.md "Contact", docs/calibration.md "Numerics".
CONTACT_STIFFNESS = 1.0e5  # [N/m] per contact point
CONTACT_DAMPING = 600.0  # [N s/m] per contact point


def ground_friction(mu: float) -> float:
    """The ground's Bullet coefficient for a floor-to-link mu."""
    return mu / LINK_FRICTION
KINEMATIC_ROTOR_LIMIT = 1e6  # [rad], Bullet's limits of the free hand rotors (about 9 h at 30 rad/s)


@dataclass
class SimConfig:
    condition: Condition = field(default_factory=Condition)
    world: World = field(default_factory=World)
    seed: int = 0
    sensor_noise: bool = True
    physics_step: float = PHYSICS_STEP
    solver_iterations: int = SOLVER_ITERATIONS
    solver_inner_iterations: int | None = None  # None: adaptive (see BOOST_INNER_ITERATIONS)


@dataclass
class AdaptiveSweeps:
    """How many non-contact sweeps Bullet's next physics step gets, from the gear residual after
    the last one (pure bookkeeping, so it can be tested without Bullet). `fixed` turns it off."""

    fixed: int | None = None
    tolerance: float = math.radians(GEAR_TOLERANCE_DEG)  # [rad]
    now: int = field(init=False)
    boost_left: int = field(init=False, default=0)
    steps: int = field(init=False, default=0)  # physics steps seen
    boosted: int = field(init=False, default=0)  # of those, run with BOOST_INNER_ITERATIONS

    def __post_init__(self) -> None:
        self.now = self.base

    @property
    def base(self) -> int:
        return SOLVER_INNER_ITERATIONS if self.fixed is None else int(self.fixed)

    def after_step(self, gear_residual: float) -> int | None:
        """Count the step just run; return the sweep count to set for the next one, or None if unchanged."""
        self.steps += 1
        if self.fixed is not None:
            return None
        if self.now != self.base:
            self.boosted += 1
        if gear_residual > self.tolerance:
            self.boost_left = BOOST_STEPS
        want = BOOST_INNER_ITERATIONS if self.boost_left > 0 else self.base
        if self.boost_left > 0:
            self.boost_left -= 1
        if want == self.now:
            return None
        self.now = want
        return want


def _quat_matrix(q) -> np.ndarray:
    return np.array(pb.getMatrixFromQuaternion(q)).reshape(3, 3)


# Per-frame 3-vector arithmetic in plain floats (numpy's per-call cost dominates at this size);
# R is a rotation as PyBullet's row-major 9-tuple.
def _rot_t(R: tuple, x: float, y: float, z: float) -> tuple[float, float, float]:
    """R^T v."""
    return (R[0] * x + R[3] * y + R[6] * z, R[1] * x + R[4] * y + R[7] * z, R[2] * x + R[5] * y + R[8] * z)


class Simulator:
    """One NAO on a floor. Not thread-safe; one instance per process thread."""

    def __init__(self, config: SimConfig | None = None, rng: np.random.Generator | None = None) -> None:
        self.cfg = config or SimConfig()
        self.cfg.world.validate()
        self.rng = rng if rng is not None else np.random.default_rng(self.cfg.seed)
        with quiet_stdout():
            self.client = bullet_client.BulletClient(connection_mode=pb.DIRECT)
        c = self.client
        self.substeps = int(round(FRAME_SECONDS / self.cfg.physics_step))
        self.sweeps = AdaptiveSweeps(self.cfg.solver_inner_iterations)
        if self.substeps < 1 or abs(self.substeps * self.cfg.physics_step - FRAME_SECONDS) > 1e-9:
            raise ValueError(f"physics step {self.cfg.physics_step} s must divide the 10 ms frame")
        # deterministicOverlappingPairs=0: Bullet need not sort the pair cache every step (a cost
        # per step); one process building one world by the same calls gets the same pair order, and the
        # tests check that the same seed gives bit-identical frames, also across processes.
        c.setPhysicsEngineParameter(fixedTimeStep=self.cfg.physics_step, numSubSteps=0,
                                    numSolverIterations=self.cfg.solver_iterations,
                                    numNonContactInnerIterations=self.sweeps.base,
                                    deterministicOverlappingPairs=0)
        self.frame = 0
        self.time = 0.0
        self._build_world()
        self._load_robot()
        self.params = ActuatorParams.nominal()
        cond = self.cfg.condition
        self.act = Actuators(self.params, cond, physics_step=self.cfg.physics_step)
        self.sensors = SensorModel(self.rng, self.params.effort, cond.offset, cond.sensor_defect,
                                   noise=self.cfg.sensor_noise)
        self.head_heading = 0.0
        self.set_gravity_heading(0.0)
        self._prev_imu_velocity: tuple[float, float, float] | None = None
        self._state: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._contacts: list | None = None
        self._imu_local = tuple(float(x) for x in F.figures()["sensors"]["imu"]["accelerometer_xyz"])
        self.last_frame: SensorFrame | None = None
        self.physics_seconds = 0.0  # wall time spent stepping (for the real-time factor)

    # ----------------------------------------------------------------- building
    def _build_world(self) -> None:
        c = self.client
        w = self.cfg.world
        plane = c.createCollisionShape(pb.GEOM_PLANE)
        # The ground is a static rigid body, not a zero-link multibody: the solver then treats each
        # contact row's ground side as immovable, which is what it is (and cheaper to solve).
        self.floor = c.createMultiBody(0, plane, useMaximalCoordinates=True)
        c.changeDynamics(self.floor, -1, lateralFriction=ground_friction(w.friction), restitution=0.0)
        self.ground_bodies = [self.floor]
        self.step_body = None

    def _add_step(self) -> None:
        """A raised slab beyond `step_distance` in the robot's head direction (after posing)."""
        w = self.cfg.world
        if w.step_height <= 0:
            return
        c = self.client
        half = [1.0, 2.0, w.step_height / 2]
        shape = c.createCollisionShape(pb.GEOM_BOX, halfExtents=half)
        vis = c.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=[0.3, 0.6, 0.3, 1])
        pos, _ = self.torso_pose()
        hd = np.array([math.cos(self.head_heading), math.sin(self.head_heading), 0.0])
        centre = np.array([pos[0], pos[1], 0.0]) + hd * (w.step_distance + half[0])
        centre[2] = w.step_height / 2
        self.step_body = c.createMultiBody(0, shape, vis, centre.tolist(),
                                           pb.getQuaternionFromEuler([0, 0, self.head_heading]),
                                           useMaximalCoordinates=True)
        c.changeDynamics(self.step_body, -1, lateralFriction=ground_friction(w.friction))
        self.ground_bodies.append(self.step_body)

    def _load_robot(self) -> None:
        c = self.client
        cond = self.cfg.condition
        flags = pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_USE_SELF_COLLISION | pb.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT
        if cond.mass_scale or np.any(cond.trunk_com_shift):
            text = urdf_gen.generate(cond.mass_scale, cond.trunk_com_shift)
            fd, path = tempfile.mkstemp(suffix=".urdf")
            with os.fdopen(fd, "w") as fh:
                fh.write(text)
            self.robot = c.loadURDF(path, [0, 0, 1], flags=flags)
            os.unlink(path)
        else:
            self.robot = c.loadURDF(str(F.URDF_PATH), [0, 0, 1], flags=flags)
        n = c.getNumJoints(self.robot)
        self.link_names = {-1: "torso"}
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {"torso": -1}
        for j in range(n):
            info = c.getJointInfo(self.robot, j)
            self.joint_index[info[1].decode()] = j
            self.link_names[j] = info[12].decode()
            self.link_index[info[12].decode()] = j
        self.motor_ids = [self.joint_index[m] for m in MOTORS]
        self._kin_pos = [INDEX[m] for m in KINEMATIC_JOINTS]  # ascending, as in MOTORS
        self._driven_ids = [j for i, j in enumerate(self.motor_ids) if i not in self._kin_pos]  # Bullet's motors
        self._kin_q = [0.0] * len(KINEMATIC_JOINTS)  # the kinematic joints' true angle [rad] and velocity
        self._kin_qd = [0.0] * len(KINEMATIC_JOINTS)
        self._kin_ids = [self.motor_ids[i] for i in self._kin_pos]
        self.rhyp = self.joint_index["RHipYawPitch"]
        self._hyp_pair = [self.joint_index["LHipYawPitch"], self.rhyp]
        self._ids_with_rhyp = self.motor_ids + [self.rhyp]
        self._lhyp_pos = MOTORS.index("LHipYawPitch")
        for j in self._kin_ids:
            c.changeDynamics(self.robot, j, jointLowerLimit=-KINEMATIC_ROTOR_LIMIT, jointUpperLimit=KINEMATIC_ROTOR_LIMIT)
        all_ids = list(range(n))
        c.setJointMotorControlArray(self.robot, all_ids, pb.VELOCITY_CONTROL, forces=[0.0] * n)
        for j in range(-1, n):
            c.changeDynamics(self.robot, j, lateralFriction=LINK_FRICTION, linearDamping=0.0,
                             angularDamping=0.0, jointDamping=0.0, restitution=0.0,
                             contactStiffness=CONTACT_STIFFNESS, contactDamping=CONTACT_DAMPING)
        for a, b, _why in urdf_gen.SELF_COLLISION_EXCLUDE:
            c.setCollisionFilterPair(self.robot, self.robot, self.link_index[a], self.link_index[b], 0)
        # One motor drives both HipYawPitch joints: a gear constraint with ratio -1 keeps them equal.
        self.gear = gear = c.createConstraint(self.robot, self.joint_index["LHipYawPitch"], self.robot, self.rhyp,
                                  pb.JOINT_GEAR, [1, 0, 0], [0, 0, 0], [0, 0, 0])
        c.changeConstraint(gear, gearRatio=-1, maxForce=200, erp=1.0)
        # inertial frame of the base relative to the torso link frame
        info = c.getDynamicsInfo(self.robot, -1)
        self._base_local = (info[3], info[4])
        self._base_local_inv = pb.invertTransform(info[3], info[4])
        # bound calls used every frame (BulletClient builds a partial on each attribute access)
        self._get_joint_states = c.getJointStates
        self._set_motors = c.setJointMotorControlArray
        self._step_physics = c.stepSimulation
        self._get_base_velocity = c.getBaseVelocity
        self._get_base_pose = c.getBasePositionAndOrientation
        self._get_contacts = c.getContactPoints
        self._get_link_state = c.getLinkState
        self._reset_joints = c.resetJointStatesMultiDof
        self.masses = np.array([c.getDynamicsInfo(self.robot, j)[0] for j in range(-1, n)])
        self.total_mass = float(self.masses.sum())
        fsr = F.figures()["sensors"]["fsr"]
        self.fsr_box = {side: fsr_box(np.array([fsr[side][k] for k in ("FL", "FR", "RL", "RR")])) for side in ("left", "right")}
        self.foot_links = {"left": self.link_index["l_ankle"], "right": self.link_index["r_ankle"]}
        self._sole = BodyModel.from_figures(F.figures()).sole
        self.sole_z = -F.figures()["kinematic_lengths"]["FootHeight"]

    # ----------------------------------------------------------------- poses
    def set_gravity_heading(self, head_heading: float) -> None:
        """Tilt gravity for the slope, relative to the robot's head direction (world heading)."""
        self.head_heading = head_heading
        self.gravity = self.cfg.world.gravity(head_heading)
        self.client.setGravity(*self.gravity.tolist())
        self.up = -self.gravity / np.linalg.norm(self.gravity)
        self._gravity_xyz = tuple(float(g) for g in self.gravity)

    def torso_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Torso link frame origin and quaternion in the world."""
        pos, orn = self.client.getBasePositionAndOrientation(self.robot)
        p, q = pb.multiplyTransforms(pos, orn, *self._base_local_inv)
        return np.array(p), np.array(q)

    def set_pose(self, angles: np.ndarray, torso_pos, torso_quat) -> None:
        """Teleport: joint angles (true, MOTORS order), torso pose; all velocities zero."""
        c = self.client
        for i, j in enumerate(self.motor_ids):
            c.resetJointState(self.robot, j, float(angles[i]), 0.0)
        lower, upper = self.params.lower, self.params.upper
        for k, i in enumerate(self._kin_pos):
            self._kin_q[k], self._kin_qd[k] = min(max(float(angles[i]), lower[i]), upper[i]), 0.0
        c.resetJointState(self.robot, self.rhyp, float(angles[INDEX["LHipYawPitch"]]), 0.0)
        p, q = pb.multiplyTransforms(list(torso_pos), list(torso_quat), *self._base_local)
        c.resetBasePositionAndOrientation(self.robot, p, q)
        c.resetBaseVelocity(self.robot, [0, 0, 0], [0, 0, 0])
        self._state = None
        self._contacts = None

    def pin_torso(self, height: float = 0.6) -> None:
        """Test rig: hold the torso upright in the air (fixed constraint), limbs hanging free."""
        pos = [0.0, 0.0, height]
        self.set_pose(self.true_joint_angles(), pos, [0, 0, 0, 1])
        p, q = pb.multiplyTransforms(pos, [0, 0, 0, 1], *self._base_local)
        self.client.createConstraint(self.robot, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], p,
                                     childFrameOrientation=q)

    def lowest_point(self) -> float:
        c = self.client
        return min(c.getAABB(self.robot, j)[0][2] for j in range(-1, c.getNumJoints(self.robot)))

    def self_penetration(self, tolerance: float = 0.003) -> list[tuple[str, str, float]]:
        """Robot link pairs that interpenetrate deeper than `tolerance` (colliding pairs only)."""
        c = self.client
        c.performCollisionDetection()
        out = {}
        for cp in c.getContactPoints(self.robot, self.robot):
            if cp[8] < -tolerance:
                key = tuple(sorted((self.link_names[cp[3]], self.link_names[cp[4]])))
                out[key] = min(out.get(key, 0.0), cp[8])
        return [(a, b, d) for (a, b), d in out.items()]

    # ----------------------------------------------------------------- stepping
    def joint_states(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """True angles, velocities and applied motor torques of the 25 motors (MOTORS order)."""
        return self._motor_arrays(self._get_joint_states(self.robot, self.motor_ids))

    def _motor_arrays(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Angles, velocities and applied torques (MOTORS order) from PyBullet's joint states, the
        kinematic joints from their own state (no load: the gripper touches nothing)."""
        q, qd, tau = [x[0] for x in s], [x[1] for x in s], [x[3] for x in s]
        for k, i in enumerate(self._kin_pos):
            q[i], qd[i], tau[i] = self._kin_q[k], self._kin_qd[k], 0.0
        return np.array(q), np.array(qd), np.array(tau)

    def _drive(self, v: np.ndarray, cap: np.ndarray) -> None:
        """Apply one substep of the servo law: Bullet's motors get their velocity targets and torque
        caps; the kinematic joints follow their velocity target within their limits (Bullet's free
        rotors for them are left alone: see KINEMATIC_JOINTS)."""
        vl, cl = v.tolist(), cap.tolist()
        for i in reversed(self._kin_pos):
            del vl[i], cl[i]
        self._set_motors(self.robot, self._driven_ids, pb.VELOCITY_CONTROL, targetVelocities=vl, forces=cl)
        dt = self.cfg.physics_step
        lower, upper = self.params.lower, self.params.upper
        for k, i in enumerate(self._kin_pos):
            q0 = self._kin_q[k]
            q1 = min(max(q0 + float(v[i]) * dt, lower[i]), upper[i])
            self._kin_q[k], self._kin_qd[k] = q1, (q1 - q0) / dt

    def sync_kinematic_joints(self) -> None:
        """Set Bullet's free hand rotors to the hands' state, for anything that looks at Bullet's
        copy of them (a snapshot). They feed no reading, but their inertia is part of Bullet's
        dynamics: call it inside `unobserved` (render.snapshot does)."""
        self._reset_joints(self.robot, self._kin_ids, targetValues=[[q] for q in self._kin_q],
                           targetVelocities=[[qd] for qd in self._kin_qd])

    @property
    def physics_steps(self) -> int:
        return self.sweeps.steps

    @property
    def boosted_steps(self) -> int:
        """Physics steps the adaptive solver ran with BOOST_INNER_ITERATIONS sweeps."""
        return self.sweeps.boosted

    def gear_residual(self) -> float:
        """|LHipYawPitch - RHipYawPitch| [rad]: how far the solver left the one-motor gear open."""
        a, b = self._get_joint_states(self.robot, self._hyp_pair)
        return abs(a[0] - b[0])

    def _after_physics_step(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Read the motors' state and set the next step's sweeps from the gear residual (one call
        reads all 26 joints, the last one RHipYawPitch)."""
        s = self._get_joint_states(self.robot, self._ids_with_rhyp)
        inner = self.sweeps.after_step(abs(s[self._lhyp_pos][0] - s[-1][0]))
        if inner is not None:
            self.client.setPhysicsEngineParameter(numNonContactInnerIterations=inner)
        return self._motor_arrays(s[:-1])

    def hold(self, angles: np.ndarray, stiffness: np.ndarray) -> None:
        """Make `angles` the request in effect now (no pipeline delay), e.g. after posing."""
        self.act.reset_hold(angles, stiffness)

    def step(self, request: JointRequest) -> SensorFrame:
        """One 10 ms frame: the servo law is re-evaluated in every physics substep."""
        t0 = _time.perf_counter()
        act = self.act
        act.command(request.angles, request.stiffness)
        act.begin_frame()
        self.sensors.begin_frame()
        if self._state is None:
            self._state = self.joint_states()
        q, qd, applied = self._state
        step_physics = self._step_physics
        pushes = self.cfg.world.pushes
        tau_sum = tau_sq = None
        for k in range(self.substeps):
            self._drive(*act.substep(q, qd, applied))
            if pushes:
                self._apply_pushes(self.time + k * self.cfg.physics_step)
            step_physics()
            q, qd, applied = self._after_physics_step()
            tau_sum = applied if tau_sum is None else tau_sum + applied
            tau_sq = applied * applied if tau_sq is None else tau_sq + applied * applied
        self._state = (q, qd, applied)
        self._contacts = None
        torque = tau_sum / self.substeps
        act.end_frame(tau_sq / self.substeps)
        self.frame += 1
        self.time = self.frame * FRAME_SECONDS
        frame = self._measure(q, torque)
        self.physics_seconds += _time.perf_counter() - t0
        self.last_frame = frame
        return frame

    def _apply_pushes(self, t: float) -> None:
        for push in self.cfg.world.pushes:
            if push.time <= t < push.time + push.duration:
                pos, quat = self.torso_pose()
                R = _quat_matrix(quat)
                fwd = R[:, 0].copy()
                fwd[2] = 0.0
                n = np.linalg.norm(fwd)
                if n < 1e-6:
                    continue
                sign = -1.0 if push.direction == "front" else 1.0
                force = sign * fwd / n * (push.impulse / push.duration)
                point = pos + R @ CHEST_OFFSET
                self.client.applyExternalForce(self.robot, -1, force.tolist(), point.tolist(), pb.WORLD_FRAME)

    def _imu_kinematics(self) -> tuple[tuple, tuple, tuple]:
        """(angular velocity in the torso frame, IMU point velocity in the world, torso rotation as a
        row-major 9-tuple). Plain floats: this runs every frame and numpy's per-call cost dominates
        for 3-vectors."""
        v_com, (wx, wy, wz) = self._get_base_velocity(self.robot)
        com_pos, orn = self._get_base_pose(self.robot)
        pos, quat = pb.multiplyTransforms(com_pos, orn, *self._base_local_inv)
        R = pb.getMatrixFromQuaternion(quat)
        ix, iy, iz = self._imu_local  # r: from the base's CoM to the IMU
        rx = pos[0] + R[0] * ix + R[1] * iy + R[2] * iz - com_pos[0]
        ry = pos[1] + R[3] * ix + R[4] * iy + R[5] * iz - com_pos[1]
        rz = pos[2] + R[6] * ix + R[7] * iy + R[8] * iz - com_pos[2]
        v_imu = (v_com[0] + wy * rz - wz * ry, v_com[1] + wz * rx - wx * rz, v_com[2] + wx * ry - wy * rx)
        return _rot_t(R, wx, wy, wz), v_imu, R

    def specific_force(self, v_imu: tuple, R: tuple) -> tuple[float, float, float]:
        """What an accelerometer at the IMU reads, in the torso frame: R^T (a - g)."""
        prev = self._prev_imu_velocity
        self._prev_imu_velocity = v_imu
        gx, gy, gz = self._gravity_xyz
        if prev is None:
            ax, ay, az = -gx, -gy, -gz
        else:
            inv = 1.0 / FRAME_SECONDS
            ax = (v_imu[0] - prev[0]) * inv - gx
            ay = (v_imu[1] - prev[1]) * inv - gy
            az = (v_imu[2] - prev[2]) * inv - gz
        return _rot_t(R, ax, ay, az)

    def reset_imu(self) -> None:
        """Start the IMU filter at rest from the current state (after posing/settling)."""
        _, v_imu, R = self._imu_kinematics()
        self._prev_imu_velocity = None
        self.sensors.reset_fusion(self.specific_force(v_imu, R))

    def ground_contacts(self) -> list:
        """Contact points between the robot and the ground (floor, step), for the ground truth; fetched
        at most once per frame (the FSRs ask per foot)."""
        if self._contacts is None:
            self._contacts = [cp for body in self.ground_bodies
                              for cp in self._get_contacts(self.robot, body)]
        return self._contacts

    def _foot_forces(self) -> tuple[np.ndarray, np.ndarray]:
        """4 FSR forces per foot (left, right) from the soles' ground contacts (points in the foot frame)."""
        out = []
        for side, link in self.foot_links.items():
            pts = []
            # asked per foot: fewer contact tuples built than all ground contacts filtered (4-6 us a frame)
            mine = [cp for body in self.ground_bodies for cp in self._get_contacts(self.robot, body, link)]
            if mine:
                st = self._get_link_state(self.robot, link)
                R = pb.getMatrixFromQuaternion(st[5])
                ox, oy, oz = st[4]
                for cp in mine:
                    x, y, _ = _rot_t(R, cp[5][0] - ox, cp[5][1] - oy, cp[5][2] - oz)
                    pts.append(((x, y), cp[9]))
            out.append(fsr_split(pts, self.fsr_box[side]))
        return self.sensors.fsr(out[0], out[1])

    def _measure(self, q_true: np.ndarray, torque: np.ndarray) -> SensorFrame:
        omega, v_imu, R = self._imu_kinematics()
        gyro, accel, pitch, roll = self.sensors.imu(omega, self.specific_force(v_imu, R))
        fsr_left, fsr_right = self._foot_forces()
        return SensorFrame(
            frame=self.frame, time=self.time,
            q=self.sensors.joint_angles(q_true),
            q_request=self.act.target.copy(),
            stiffness=self.act.stiffness_effective.copy(),
            torque=self.sensors.torque(torque),
            temperature=np.round(self.act.temperature),
            gyro=gyro, accel=accel, torso_pitch=pitch, torso_roll=roll,
            fsr_left=fsr_left, fsr_right=fsr_right,
        )

    # ----------------------------------------------------------------- ground truth
    def contact_links(self) -> tuple[str, ...]:
        return tuple(sorted({self.link_names[cp[3]] for cp in self.ground_contacts()}))

    @contextmanager
    def unobserved(self):
        """Look at Bullet's world without changing it. Syncing the free hand rotors for a snapshot
        moves their inertia and changed trials (dr seed 7037 took another path under snapshots).
        Inside, anything goes; afterwards the world is as it was (tests/test_actuators.py). It
        costs about 2 ms (a saved and a restored state, more than a physics step), so the truth's
        reads do not use it: forward kinematics on request (computeForwardKinematics) leaves a
        trial bit for bit (the same test)."""
        saved = self.client.saveState()
        try:
            yield
        finally:
            self.client.restoreState(stateId=saved)
            self.client.removeState(saved)

    def com(self) -> np.ndarray:
        """Whole-body CoM [m] from the links' current poses: forward kinematics recomputed (Bullet's
        cached link frames lag the last step until something asks for them; that leaves the trial
        as it is, see `unobserved`)."""
        c = self.client
        n = c.getNumJoints(self.robot)
        pts = [np.array(c.getBasePositionAndOrientation(self.robot)[0])]
        for st in c.getLinkStates(self.robot, list(range(n)), computeForwardKinematics=True):
            pts.append(np.array(st[0]))
        return (self.masses[:, None] * np.array(pts)).sum(0) / self.total_mass

    def true_angles(self) -> tuple[float, float]:
        _, quat = self.torso_pose()
        return angles_from_up(_quat_matrix(quat).T @ self.up)

    def ground_truth(self, with_com: bool = True) -> GroundTruth:
        """The truth; `with_com=False` skips the whole-body CoM (NaN) where only pose and contacts matter."""
        pos, quat = self.torso_pose()
        pitch, roll = self.true_angles()
        return GroundTruth(time=self.time, torso_position=pos, torso_quaternion=quat,
                           torso_pitch=pitch, torso_roll=roll, com=self.com() if with_com else np.full(3, np.nan),
                           contact_links=self.contact_links(),
                           torso_angular_velocity=np.array(self._get_base_velocity(self.robot)[1]))

    def true_sole_corners(self) -> np.ndarray:
        """The 8 sole corners (left foot first) in the world [m], from Bullet's foot link poses."""
        c = self.client
        corners = []
        for side, foot in (("left", 0), ("right", 1)):
            st = c.getLinkState(self.robot, self.foot_links[side], computeForwardKinematics=True)
            corners.append(np.asarray(st[4]) + self._sole[foot] @ _quat_matrix(st[5]).T)
        return np.concatenate(corners)

    def true_com_foot(self) -> np.ndarray:
        """CoM_foot [mm] from Bullet's link poses: the truth the controller's kinematics estimates
        (same definition, getup_core.kinematics.com_foot; ground plane normal to gravity)."""
        _, quat = self.torso_pose()
        return com_foot(self.com(), self.true_sole_corners(), self.up, _quat_matrix(quat)[:, 0])

    def true_joint_angles(self) -> np.ndarray:
        return self.joint_states()[0]

    def close(self) -> None:
        try:
            self.client.disconnect()
        except pb.error:
            pass

    def __enter__(self) -> "Simulator":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
