"""Forward kinematics the core needs: where the hands are relative to the torso.

Used to tell "lying on an arm" (the wrist under the chest) from lying prone with the arms at the
side. Lengths are the NAO V5's (Aldebaran 'H25 - Links', also in urdf/nao_v5_figures.yaml);
`ArmGeometry.from_figures` builds them from the figures instead, and a test checks both agree.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .joints import INDEX


@dataclass(frozen=True)
class ArmGeometry:
    shoulder_y: float = 0.098
    shoulder_z: float = 0.100
    upper_arm: float = 0.105
    elbow_y: float = 0.015
    lower_arm: float = 0.05595
    hand_x: float = 0.05775

    @classmethod
    def from_figures(cls, figures: dict) -> "ArmGeometry":
        k = figures["kinematic_lengths"]
        return cls(k["ShoulderOffsetY"], k["ShoulderOffsetZ"], k["UpperArmLength"], k["ElbowOffsetY"],
                   k["LowerArmLength"], k["HandOffsetX"])


def _rot(axis: str, a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def hand_position(q: np.ndarray, side: str, g: ArmGeometry = ArmGeometry()) -> np.ndarray:
    """Hand (wrist + HandOffsetX) position in the torso frame [m], from measured angles."""
    s = 1.0 if side == "left" else -1.0
    p = "L" if side == "left" else "R"
    R = _rot("y", q[INDEX[p + "ShoulderPitch"]]) @ _rot("z", q[INDEX[p + "ShoulderRoll"]])
    pos = np.array([0.0, s * g.shoulder_y, g.shoulder_z]) + R @ np.array([g.upper_arm, s * g.elbow_y, 0.0])
    R = R @ _rot("x", q[INDEX[p + "ElbowYaw"]]) @ _rot("z", q[INDEX[p + "ElbowRoll"]])
    return pos + R @ np.array([g.lower_arm + g.hand_x, 0.0, 0.0])


# ------------------------------------------------------------------ whole body: CoM and soles
def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


@dataclass(frozen=True)
class BodyModel:
    """The NAO's kinematic tree and link masses, as arrays for a fast forward pass.

    Built from the robot's figures (`from_figures`, the dict the shell loads from
    urdf/nao_v5_figures.yaml), so the controller and the simulator share one source of truth
    without the controller loading the simulator. The tree is stored as its five chains from the
    torso (head, arms, legs), padded to one depth, and all chains advance together one joint per
    step: a numpy call per joint would cost a large part of the controller's 10 ms budget share.
    """

    joints: tuple[tuple[str, ...], ...]  # per chain, the joint names from the torso outwards
    motor: np.ndarray  # (C, D) index of each joint's angle in the MOTORS vector
    valid: np.ndarray  # (C, D) 1.0 for a real joint, 0.0 for padding
    origin: np.ndarray  # (C, D, 3, 1) joint origin in the parent frame [m]
    K: np.ndarray  # (C, D, 3, 3) skew matrix of the unit axis
    K2: np.ndarray  # (C, D, 3, 3) K @ K
    mass: np.ndarray  # (C, D) mass of each joint's child link (0 for padding) [kg]
    com: np.ndarray  # (C, D, 3, 1) child link CoM in its frame [m]
    torso_mass: float
    torso_com: np.ndarray  # (3,)
    feet: tuple[tuple[int, int], tuple[int, int]]  # (chain, depth) of the left and right foot links
    sole: np.ndarray  # (2, 4, 3) sole corners in the foot frames (left, right) [m]

    @cached_property
    def total_mass(self) -> float:
        return self.torso_mass + float(self.mass.sum())

    @cached_property
    def _mass_row(self) -> np.ndarray:
        """The link masses as one (1, C*D) row: the CoM's weighted sum is then one np.dot."""
        return np.ascontiguousarray(self.mass.reshape(1, -1))

    @classmethod
    def from_figures(cls, fig: dict) -> "BodyModel":
        links = fig["links"]
        order = [j for j in fig["meta"]["joint_order"] if fig["joints"][j]["child"] in links]
        chains: list[list[str]] = []
        for name in order:  # a joint continues the chain whose last child is its parent
            parent = fig["joints"][name]["parent"]
            for ch in chains:
                if fig["joints"][ch[-1]]["child"] == parent:
                    ch.append(name)
                    break
            else:
                if parent != "torso":
                    raise ValueError(f"figures: joint {name}: parent {parent} is not a chain end")
                chains.append([name])
        C, D = len(chains), max(map(len, chains))
        motor = np.zeros((C, D), int)
        valid = np.zeros((C, D))
        origin = np.zeros((C, D, 3, 1))
        K = np.zeros((C, D, 3, 3))
        mass = np.zeros((C, D))
        com = np.zeros((C, D, 3, 1))
        where = {}
        for c, ch in enumerate(chains):
            for d, name in enumerate(ch):
                j = fig["joints"][name]
                a = np.array([float(v) for v in j["axis"]])
                motor[c, d], valid[c, d] = INDEX[name], 1.0
                origin[c, d, :, 0] = [float(v) for v in j["origin_xyz"]]
                K[c, d] = _skew(a / np.linalg.norm(a))
                mass[c, d] = float(links[j["child"]]["mass"])
                com[c, d, :, 0] = [float(v) for v in links[j["child"]]["com"]]
                where[j["child"]] = (c, d)
        sole = fig["foot_sole"]["chosen"]
        z = -float(fig["kinematic_lengths"]["FootHeight"])
        xs = (float(sole["toe_offset_x"]), float(sole["heel_offset_x"]))
        ys = (float(sole["inner_edge_y"]), float(sole["outer_edge_y"]))
        # corner order per foot: toe-inner, toe-outer, heel-inner, heel-outer (x outer loop); `heading`
        # takes the toes minus the heels from this order (corners 0+1-2-3 of each foot)
        left = np.array([[x, y, z] for x in xs for y in ys])
        right = left * np.array([1.0, -1.0, 1.0])
        return cls(joints=tuple(tuple(ch) for ch in chains), motor=motor, valid=valid, origin=origin, K=K,
                   K2=K @ K, mass=mass, com=com, torso_mass=float(links["torso"]["mass"]),
                   torso_com=np.array([float(v) for v in links["torso"]["com"]]),
                   feet=(where["l_ankle"], where["r_ankle"]), sole=np.stack([left, right]))

    def frames(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(R, p): each joint's child frame, rotation (C, D, 3, 3) and origin (C, D, 3, 1), in the
        torso frame, from MOTORS-ordered angles."""
        a = q[self.motor] * self.valid
        s, c = np.sin(a)[..., None, None], np.cos(a)[..., None, None]
        Rj = _EYE + s * self.K + (1.0 - c) * self.K2
        C, D = self.valid.shape
        R = np.empty((C, D, 3, 3))
        p = np.empty((C, D, 3, 1))
        R[:, 0] = Rj[:, 0]
        p[:, 0] = self.origin[:, 0]
        for d in range(1, D):
            np.matmul(R[:, d - 1], self.origin[:, d], out=p[:, d])
            p[:, d] += p[:, d - 1]
            np.matmul(R[:, d - 1], Rj[:, d], out=R[:, d])
        return R, p

    def com_and_soles(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Whole-body CoM (3,) and the 8 sole corners (8, 3), in the torso frame [m]."""
        com, corners, _ = self.com_soles_normals(q)
        return com, corners

    def com_soles_normals(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
        """Whole-body CoM (3,), the 8 sole corners (8, 3) and the two sole normals ((3,) left,
        (3,) right), in the torso frame, from one forward pass (the normals are views: no copy on
        the engine's path, which needs only the first two)."""
        R, p = self.frames(q)
        link = np.matmul(R, self.com)
        link += p
        com = (self.torso_mass * self.torso_com + np.dot(self._mass_row, link.reshape(-1, 3))[0]) / self.total_mass
        (lc, ld), (rc, rd) = self.feet
        corners = np.empty((8, 3))
        np.matmul(self.sole[0], R[lc, ld].T, out=corners[:4])
        corners[:4] += p[lc, ld, :, 0]
        np.matmul(self.sole[1], R[rc, rd].T, out=corners[4:])
        corners[4:] += p[rc, rd, :, 0]
        return com, corners, (R[lc, ld][:, 2], R[rc, rd][:, 2])


_EYE = np.eye(3)


def up_from_angles(pitch: float, roll: float) -> np.ndarray:
    """World up in the torso frame from fused pitch and roll (the inverse of imu_fusion.angles_from_up)."""
    cr = math.cos(roll)
    return np.array([-math.sin(pitch) * cr, math.sin(roll), math.cos(pitch) * cr])


SUPPORT_TOLERANCE_M = 0.03  # sole corners this close to the lowest one span the support rectangle


HEADING_BLEND = (0.6, 0.8)  # |torso x . up| over which the frame's x turns from the torso's to the feet's


def _flat_unit(v: np.ndarray, u: np.ndarray) -> np.ndarray:
    """v projected onto the plane normal to the unit vector u, normalised."""
    v = v - float(v @ u) * u
    return v / math.sqrt(float(v @ v))


def heading(corners: np.ndarray, u: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """The ground-parallel x of CoM_foot's frame: `forward` (the torso's x) flattened while the
    torso is upright-ish, the feet's mean heading (toe minus heel corners) once the torso tilts
    far. Why: the flattened torso x shrinks to nothing as the torso nears lying (on the back with
    the feet planted, the torso's x points up), so a degree of tilt error turned the frame by
    many degrees and moved CoM_foot sideways by up to 10 mm; the feet's heading stays defined
    whenever they are the support. Blended linearly over HEADING_BLEND (torso tilted 37-53 deg
    from upright, where the two headings agree), so the frame does not jump; upright (sitting,
    the split, standing) it is the torso's, as the setpoints were measured. With the head below
    the hips (tilted beyond 90 deg) the two point opposite ways and cannot be blended: the nearer
    end of the blend is taken, a switch only in states where no balancer acts."""
    c = abs(float(forward @ u)) / math.sqrt(float(forward @ forward))
    lo, hi = HEADING_BLEND
    w = min(1.0, max(0.0, (c - lo) / (hi - lo)))
    torso = _flat_unit(forward, u)
    if w == 0.0:
        return torso
    feet = _flat_unit(corners[0] + corners[1] - corners[2] - corners[3]
                      + corners[4] + corners[5] - corners[6] - corners[7], u)
    if w == 1.0 or float(torso @ feet) < 0.0:
        return feet if w >= 0.5 else torso
    x = (1.0 - w) * torso + w * feet
    return x / math.sqrt(float(x @ x))


def com_foot(com: np.ndarray, corners: np.ndarray, up: np.ndarray, forward: np.ndarray,
             tolerance: float = SUPPORT_TOLERANCE_M) -> np.ndarray:
    """CoM_foot [mm] (x forward, y left): the CoM projected onto the ground plane minus the centre
    of the support rectangle, in a ground-parallel frame whose x is `heading()`: `forward` (the
    torso's x) flattened, turning to the feet's heading as the torso nears lying.

    All inputs share one frame: the torso frame with `up` from the IMU (the controller), or the
    world with up = z (the simulator's truth). `corners` are the 8 sole corners, left foot first,
    each foot's two front corners, then its two rear ones (BodyModel.sole). The support
    rectangle is the bounding box of the sole corners within `tolerance` of the lowest one (both
    soles when both feet are down, one when the other is lifted), as in B-Human's 2019 engine
    with a tighter band.
    """
    u = up / math.sqrt(float(up @ up))
    x = heading(corners, u, forward)
    y = np.array([u[1] * x[2] - u[2] * x[1], u[2] * x[0] - u[0] * x[2], u[0] * x[1] - u[1] * x[0]])
    B = np.array((x, y, u)).T.copy()  # C order, as np.stack gave: the same rounding in the products
    pts = corners @ B
    h = pts[:, 2]
    low = pts[h <= h.min() + tolerance]
    lo, hi = low.min(0), low.max(0)
    c = com @ B
    return np.array([1000.0 * (c[0] - (lo[0] + hi[0]) / 2), 1000.0 * (c[1] - (lo[1] + hi[1]) / 2)])


def measured_com_foot(model: BodyModel, q: np.ndarray, pitch: float, roll: float) -> np.ndarray:
    """CoM_foot [mm] from measured joint angles and the fused torso angles."""
    com, corners = model.com_and_soles(q)
    return com_foot(com, corners, up_from_angles(pitch, roll), np.array([1.0, 0.0, 0.0]))


FEET_LOADED_N = 3.0  # both feet's FSRs together: the soles carry weight
FEET_COPLANAR_DEG = 5.0  # the two sole normals within this: both soles parallel ...
FEET_PLANE_M = 0.01  # ... and all eight corners this close to one plane: both soles on it
FEET_FLOOR_DEG = 10.0  # ... and their plane's normal this close to the fused up (twice the fusion's tilt error)
_COS_COPLANAR = math.cos(math.radians(FEET_COPLANAR_DEG))
_COS_FLOOR = math.cos(math.radians(FEET_FLOOR_DEG))


def feet_reference_com_foot(model: BodyModel, q: np.ndarray, pitch: float, roll: float,
                            fsr_total: float) -> tuple[np.ndarray, bool]:
    """CoM_foot [mm] with the soles as the reference of "up" where they can be: (estimate, used).

    When the feet carry weight, their two sole normals agree, all eight sole corners lie in one
    plane (a foot tucked under the seat can be parallel to the other sole, higher up) and that
    plane's normal is within FEET_FLOOR_DEG of the fused up, that plane is the floor, and the CoM
    projected along its normal needs no torso orientation at all, so the IMU fusion's tilt error
    (up to 5 deg during a rise) drops out. Elsewhere (sitting, a foot lifted or on its edge, both
    feet on their toes or heels) the fused angles give up. The last case is front_fast's squat: the
    soles stand parallel but 15-30 deg off the floor, loaded at one end only, and taking their
    plane as the floor put the CoM 30-40 mm on the wrong side of the support (docs/methods.md). The floor normal is gravity's only on
    level ground (off by the CoM height times tan(slope)). The engine's default
    (`EngineConfig.com_reference`; "fused" selects `measured_com_foot` always): docs/methods.md,
    "CoM_foot". `nao-getup bench kinematics` reports it.
    """
    com, corners, up = soles_plane(model, q, fsr_total)
    fused = up_from_angles(pitch, roll)
    # ... and that plane must be the floor: both soles on their toes or heels are one plane too
    flat = up is not None and float((up / math.sqrt(float(up @ up))) @ fused) > _COS_FLOOR
    return com_foot(com, corners, up if flat else fused, np.array([1.0, 0.0, 0.0])), flat


def soles_plane(model: BodyModel, q: np.ndarray, fsr_total: float) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(CoM, sole corners, the sum of the two sole normals or None): the sum where both feet carry
    weight, their sole normals agree and all eight corners lie in one plane (parallel is not
    enough: a foot tucked under can be parallel, higher up). Whether that plane is the floor is
    the caller's question (`feet_reference_com_foot` asks the fused up; bench kinematics the truth)."""
    com, corners, (nl, nr) = model.com_soles_normals(q)
    if not (fsr_total > FEET_LOADED_N and float(nl @ nr) > _COS_COPLANAR):
        return com, corners, None
    up = nl + nr
    h = corners @ (up / math.sqrt(float(up @ up)))
    return com, corners, (up if float(h.max() - h.min()) <= FEET_PLANE_M else None)
