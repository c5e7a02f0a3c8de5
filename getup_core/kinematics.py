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

    @cached_property
    def _joint_T(self) -> np.ndarray:
        """(C, D, 4, 4): each joint's homogeneous transform at angle 0 (the origin; the rotation
        part is filled per frame)."""
        T = np.zeros(self.valid.shape + (4, 4))
        T[..., :3, 3] = self.origin[..., 0]
        T[..., 3, 3] = 1.0
        return T

    @cached_property
    def _weighted_com(self) -> np.ndarray:
        """(C, D, 4, 1): each link's mass times its homogeneous CoM, so that one matmul with the
        link transforms and one sum give the mass-weighted CoM of all links."""
        W = np.ones(self.valid.shape + (4, 1))
        W[..., :3, :] = self.com
        return W * self.mass[..., None, None]

    @cached_property
    def _feet_index(self) -> tuple:
        """Index of the two foot frames in (C, D): a plain slice where the feet end neighbouring
        chains at one depth (the NAO's legs; numpy's fancy indexing costs ten times more)."""
        (lc, ld), (rc, rd) = self.feet
        return (slice(lc, rc + 1), ld) if rc == lc + 1 and rd == ld else ((lc, rc), (ld, rd))

    @cached_property
    def _sole_h(self) -> np.ndarray:
        """(2, 4, 4): the sole corners as homogeneous rows, per foot."""
        return np.concatenate((self.sole, np.ones((2, 4, 1))), axis=2)

    def transforms(self, q: np.ndarray) -> np.ndarray:
        """(C, D, 4, 4): each joint's child frame as a homogeneous transform in the torso frame,
        from MOTORS-ordered angles. Rotation and translation advance as one 4x4 product per depth
        (all chains together): the numpy calls, not the arithmetic, are the cost on this path."""
        a = q[self.motor] * self.valid
        s, c = np.sin(a)[..., None, None], np.cos(a)[..., None, None]
        Tj = self._joint_T.copy()
        Tj[..., :3, :3] = _EYE + s * self.K + (1.0 - c) * self.K2
        T = np.empty_like(Tj)
        T[:, 0] = Tj[:, 0]
        for d in range(1, T.shape[1]):
            np.matmul(T[:, d - 1], Tj[:, d], out=T[:, d])
        return T

    def com_and_soles(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Whole-body CoM (3,) and the 8 sole corners (8, 3), in the torso frame [m]."""
        com, corners, _ = self.com_soles_normals(q)
        return com, corners

    def com_soles_normals(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
        """Whole-body CoM (3,), the 8 sole corners (8, 3) and the two sole normals ((3,) left,
        (3,) right), in the torso frame, from one forward pass."""
        T = self.transforms(q)
        weighted = np.matmul(T, self._weighted_com).sum(axis=(0, 1))[:3, 0]
        com = (self.torso_mass * self.torso_com + weighted) / self.total_mass
        feet = T[self._feet_index]  # (2, 4, 4)
        corners = np.matmul(self._sole_h, feet.transpose(0, 2, 1))[..., :3].reshape(8, 3)
        return com, corners, (feet[0, :3, 2], feet[1, :3, 2])


_EYE = np.eye(3)


def up_from_angles(pitch: float, roll: float) -> np.ndarray:
    """World up in the torso frame from fused pitch and roll (the inverse of imu_fusion.angles_from_up)."""
    cr = math.cos(roll)
    return np.array([-math.sin(pitch) * cr, math.sin(roll), math.cos(pitch) * cr])


SUPPORT_TOLERANCE_M = 0.03  # sole corners this close to the lowest one span the support rectangle


HEADING_BLEND = (0.6, 0.8)  # |torso x . up| over which the frame's x turns from the torso's to the feet's


Vec = tuple[float, float, float]


def _dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _flat_unit(v: Vec, u: Vec) -> Vec:
    """v projected onto the plane normal to the unit vector u, normalised."""
    k = _dot(v, u)
    x, y, z = v[0] - k * u[0], v[1] - k * u[1], v[2] - k * u[2]
    n = math.sqrt(x * x + y * y + z * z)
    return x / n, y / n, z / n


def _heading(C: list, u: Vec, forward: Vec) -> Vec:
    """`heading` on plain floats (the corners as a list of 8 rows): the controller's path, where
    numpy's per-call cost on 3-vectors would be most of the work."""
    c = abs(_dot(forward, u)) / math.sqrt(_dot(forward, forward))
    lo, hi = HEADING_BLEND
    w = min(1.0, max(0.0, (c - lo) / (hi - lo)))
    torso = _flat_unit(forward, u)
    if w == 0.0:
        return torso
    f = tuple(C[0][i] + C[1][i] - C[2][i] - C[3][i] + C[4][i] + C[5][i] - C[6][i] - C[7][i] for i in range(3))
    feet = _flat_unit(f, u)
    if w == 1.0 or _dot(torso, feet) < 0.0:
        return feet if w >= 0.5 else torso
    x = tuple((1.0 - w) * t + w * g for t, g in zip(torso, feet))
    n = math.sqrt(_dot(x, x))
    return x[0] / n, x[1] / n, x[2] / n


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
    return np.array(_heading(np.asarray(corners, float).tolist(), tuple(np.asarray(u, float).tolist()),
                             tuple(np.asarray(forward, float).tolist())))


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
    with a tighter band. Plain floats inside: 3-vectors and 8 corners are too small for numpy's
    per-call cost to pay.
    """
    ux, uy, uz = np.asarray(up, float).tolist()
    n = math.sqrt(ux * ux + uy * uy + uz * uz)
    u = (ux / n, uy / n, uz / n)
    C = np.asarray(corners, float).tolist()
    x = _heading(C, u, tuple(np.asarray(forward, float).tolist()))
    y = (u[1] * x[2] - u[2] * x[1], u[2] * x[0] - u[0] * x[2], u[0] * x[1] - u[1] * x[0])
    h = [_dot(p, u) for p in C]
    floor = min(h) + tolerance
    px = [_dot(p, x) for p, hp in zip(C, h) if hp <= floor]
    py = [_dot(p, y) for p, hp in zip(C, h) if hp <= floor]
    c = tuple(np.asarray(com, float).tolist())
    return np.array([1000.0 * (_dot(c, x) - (min(px) + max(px)) / 2),
                     1000.0 * (_dot(c, y) - (min(py) + max(py)) / 2)])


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
