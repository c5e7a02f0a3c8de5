"""The robot as a 3D scene for Foxglove: what a person watching from another machine sees.

Each link's collision primitive (urdf/nao_v5_figures.yaml, the shapes the simulator collides
with) is placed by forward kinematics (getup_core/kinematics.py) from the sensor frame's
measured joint angles, on the torso pose of the ground truth. So the picture is the robot the
simulator steps, not an animation of the requests: a joint that lags, sags or sticks shows it.
The figures are read through services/figures.py, so the monitor never loads the simulator.

`RobotScene.primitives(q, torso_position, torso_quaternion)` is plain numpy (tested against
Bullet's own link poses); `scene_update` turns its output into a `foxglove.messages.SceneUpdate`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from getup_core.kinematics import BodyModel

from . import figures as F

# Foxglove colours (r, g, b, a): the NAO's grey shell, darker feet, the torso lighter
_COLOUR = {"torso": (0.85, 0.85, 0.88, 1.0), "l_ankle": (0.35, 0.35, 0.4, 1.0), "r_ankle": (0.35, 0.35, 0.4, 1.0)}
_DEFAULT_COLOUR = (0.7, 0.72, 0.78, 1.0)


@dataclass(frozen=True)
class Primitive:
    link: str
    kind: str  # box | sphere | capsule
    size: tuple[float, ...]  # box: full lengths x, y, z; sphere: radius; capsule: radius, length
    position: np.ndarray  # (3,) world [m]
    quaternion: np.ndarray  # (4,) x, y, z, w: world from the primitive


def _rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: R = Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def quat_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternions (x, y, z, w) of rotation matrices, (3, 3) -> (4,) or (N, 3, 3) -> (N, 4).
    Shepperd's method, vectorised: each matrix takes the branch of its largest of the trace and
    the diagonal, which keeps the division away from zero (stable near 180 deg)."""
    R = np.asarray(R, dtype=float)
    one = R.ndim == 2
    R = R.reshape(-1, 3, 3)
    d0, d1, d2 = R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]
    a, b, c = R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]  # 4w * (x, y, z)
    e, f, g = R[:, 1, 0] + R[:, 0, 1], R[:, 0, 2] + R[:, 2, 0], R[:, 2, 1] + R[:, 1, 2]  # 4 * (xy, xz, yz)
    with np.errstate(invalid="ignore", divide="ignore"):
        sw = 2.0 * np.sqrt(np.maximum(1.0 + d0 + d1 + d2, 0.0))
        sx = 2.0 * np.sqrt(np.maximum(1.0 + d0 - d1 - d2, 0.0))
        sy = 2.0 * np.sqrt(np.maximum(1.0 - d0 + d1 - d2, 0.0))
        sz = 2.0 * np.sqrt(np.maximum(1.0 - d0 - d1 + d2, 0.0))
        branches = np.stack([np.stack([a / sw, b / sw, c / sw, 0.25 * sw], -1),
                             np.stack([0.25 * sx, e / sx, f / sx, a / sx], -1),
                             np.stack([e / sy, 0.25 * sy, g / sy, b / sy], -1),
                             np.stack([f / sz, g / sz, 0.25 * sz, c / sz], -1)])
    pick = np.argmax(np.stack([d0 + d1 + d2, d0, d1, d2]), axis=0)
    q = branches[pick, np.arange(len(pick))]
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q[0] if one else q


def link_shapes(fig: dict) -> dict[str, dict]:
    """Each link's primary collision primitive in its own frame. The figures list the left side;
    a right link takes its left twin's shape mirrored as the figures' conventions say (y of the
    origin and the roll and yaw angles negated)."""
    shapes = {k: v for k, v in fig["collision_shapes"].items() if isinstance(v, dict) and not k.endswith("_alt")}
    out = dict(shapes)
    for link, s in shapes.items():
        twin = "R" + link[1:] if link.startswith("L") else ("r" + link[1:] if link.startswith("l_") else None)
        if twin is not None and twin in fig["links"]:
            (x, y, z), (r, p, yw) = s["origin_xyz"], s["origin_rpy"]
            out[twin] = {**s, "origin_xyz": [x, -y, z], "origin_rpy": [-r, p, -yw]}
    return out


class RobotScene:
    """Where every collision primitive of the NAO is, from its joint angles and torso pose."""

    def __init__(self, fig: dict | None = None) -> None:
        fig = F.figures() if fig is None else fig
        self.model = BodyModel.from_figures(fig)
        where = {fig["joints"][name]["child"]: (c, d) for c, chain in enumerate(self.model.joints)
                 for d, name in enumerate(chain)}
        self.parts = []  # (link, (chain, depth) or None for the torso, shape, local 4x4)
        for link, s in link_shapes(fig).items():
            if link != "torso" and link not in where:
                continue
            local = np.eye(4)
            local[:3, :3] = _rpy_matrix(*[float(v) for v in s["origin_rpy"]])
            local[:3, 3] = [float(v) for v in s["origin_xyz"]]
            self.parts.append((link, where.get(link), s, local))
        C, D = self.model.valid.shape
        # each part's frame as a row of the flattened (C * D + 1) transforms, the last the torso's
        self._rows = np.array([C * D if cd is None else cd[0] * D + cd[1] for _, cd, _, _ in self.parts])
        self._local = np.stack([local for *_, local in self.parts])

    def primitives(self, q: np.ndarray, torso_position: np.ndarray, torso_quaternion: np.ndarray) -> list[Primitive]:
        """The primitives in the world, for MOTORS-ordered joint angles and the torso link's pose
        (one batched product for all parts: the monitor draws every robot 25 times a second)."""
        T = self.model.transforms(np.asarray(q, dtype=float))
        frames = np.concatenate((T.reshape(-1, 4, 4), np.eye(4)[None]))[self._rows]
        W = np.eye(4)
        W[:3, :3] = quat_matrix(np.asarray(torso_quaternion, dtype=float))
        W[:3, 3] = torso_position
        M = W @ frames @ self._local
        quats = matrix_quat(M[:, :3, :3])
        return [Primitive(link, s["type"], tuple(float(v) for v in s["size"]), M[i, :3, 3], quats[i])
                for i, (link, _, s, _) in enumerate(self.parts)]


class FramePairs:
    """Joint angles and torso pose of the same frame, whichever of the two topics arrives first.

    The sensor frame (measured angles) and the ground truth (torso pose) come on two keys, and
    Zenoh keeps no order between keys: pairing "the last angles" with "this pose" would put a
    frame's torso under another frame's legs. Only every `every`-th frame is kept, and a frame
    whose other half never came is forgotten after `keep` frames, so a lost message costs one
    scene and no memory. Frame numbers that go back by more than `keep` are a new life (the
    simulator reset the robot): what was held is dropped, never paired across lives."""

    def __init__(self, every: int = 4, keep: int = 16) -> None:
        self.every, self.keep = every, keep
        self._q: dict[int, object] = {}
        self._gt: dict[int, object] = {}

    def add_q(self, frame: int, q):
        """The (q, truth) pair of `frame` when its truth is already here, else None."""
        return self._add(frame, q, self._q, self._gt, q_first=True)

    def add_truth(self, frame: int, gt):
        """The (q, truth) pair of `frame` when its angles are already here, else None."""
        return self._add(frame, gt, self._gt, self._q, q_first=False)

    def _add(self, frame: int, item, mine: dict, other: dict, q_first: bool):
        if frame < 0 or frame % self.every:
            return None
        if frame in other:
            o = other.pop(frame)
            return (item, o) if q_first else (o, item)
        newest = max(max(mine, default=-1), max(other, default=-1))
        if frame < newest - self.keep:  # frame numbers went back: the robot was reset, a new life
            mine.clear()
            other.clear()
        mine[frame] = item
        for d in (mine, other):
            for f in [f for f in d if f < frame - self.keep]:
                del d[f]
        return None


def drawables(prims: list[Primitive]) -> dict[str, list[tuple]]:
    """What Foxglove draws, by its primitive kinds: (link, position, quaternion, size (3,)) per
    cube, sphere and cylinder. Sizes are Foxglove's: full lengths, a sphere's diameter; a capsule
    becomes a cylinder with a sphere at each end."""
    out: dict[str, list[tuple]] = {"cubes": [], "spheres": [], "cylinders": []}
    for pr in prims:
        if pr.kind == "box":
            out["cubes"].append((pr.link, pr.position, pr.quaternion, pr.size))
        elif pr.kind == "sphere":
            out["spheres"].append((pr.link, pr.position, pr.quaternion, (2.0 * pr.size[0],) * 3))
        elif pr.kind == "capsule":
            r, length = pr.size
            out["cylinders"].append((pr.link, pr.position, pr.quaternion, (2 * r, 2 * r, length)))
            axis = quat_matrix(pr.quaternion)[:, 2]
            for sign in (-1.0, 1.0):
                out["spheres"].append((pr.link, pr.position + sign * 0.5 * length * axis, pr.quaternion, (2 * r,) * 3))
        else:
            raise ValueError(f"scene: link {pr.link}: unknown primitive {pr.kind!r}")
    return out


def scene_update(robot: str, prims: list[Primitive], t_ns: int, frame_id: str = "world"):
    """One Foxglove SceneUpdate: an entity per robot (its id) holding its primitives."""
    from foxglove import messages as M

    def vec3(x, y, z):
        return M.Vector3(x=float(x), y=float(y), z=float(z))

    def pose(p, qt):
        return M.Pose(position=vec3(*p), orientation=M.Quaternion(x=float(qt[0]), y=float(qt[1]), z=float(qt[2]),
                                                                  w=float(qt[3])))

    def colour(link):
        r, g, b, a = _COLOUR.get(link, _DEFAULT_COLOUR)
        return M.Color(r=r, g=g, b=b, a=a)

    d = drawables(prims)
    cubes = [M.CubePrimitive(pose=pose(p, qt), size=vec3(*sz), color=colour(link)) for link, p, qt, sz in d["cubes"]]
    spheres = [M.SpherePrimitive(pose=pose(p, qt), size=vec3(*sz), color=colour(link)) for link, p, qt, sz in d["spheres"]]
    cylinders = [M.CylinderPrimitive(pose=pose(p, qt), size=vec3(*sz), bottom_scale=1.0, top_scale=1.0, color=colour(link))
                 for link, p, qt, sz in d["cylinders"]]
    ts = M.Timestamp(sec=t_ns // 1_000_000_000, nsec=t_ns % 1_000_000_000)
    entity = M.SceneEntity(timestamp=ts, frame_id=frame_id, id=robot, cubes=cubes, spheres=spheres, cylinders=cylinders)
    return M.SceneUpdate(entities=[entity])
