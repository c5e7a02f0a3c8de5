"""PNG snapshots of the simulated robot (PyBullet's TinyRenderer works headless).

The camera looks at the torso from the robot's left side (perpendicular to its head direction),
so a get-up is seen in profile the way the thesis's figures show it. `contact_sheet` lays a trial's
snapshots out in one image, so that a failure can be looked at at a glance.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet as pb

SNAPSHOT_EVERY_FRAMES = 25  # a snapshot every 0.25 s of 10 ms frames (`run` and `sim --snapshots`)


def snapshot(sim, path: str | Path, width: int = 480, height: int = 360, label: str | None = None) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # Bullet's hand joints are free rotors while stepping: the picture shows the hands' state, and
    # the world is put back as it was afterwards (Simulator.unobserved), so a trial with snapshots
    # is the same trial as without.
    with sim.unobserved():
        sim.sync_kinematic_joints()
        pos, _ = sim.torso_pose()
        target = [float(pos[0]), float(pos[1]), 0.2]
        yaw_deg = math.degrees(sim.head_heading)
        view = sim.client.computeViewMatrixFromYawPitchRoll(target, 1.1, yaw_deg, -15.0, 0.0, 2)
        proj = sim.client.computeProjectionMatrixFOV(50.0, width / height, 0.05, 5.0)
        img = sim.client.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER,
                                        lightDirection=[0.3, 0.4, 1.0], shadow=0)
    rgb = np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))[:, :, :3]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = plt.figure(figsize=(width / 100, height / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.imshow(rgb)
    ax.axis("off")
    if label:
        ax.text(6, 18, label, color="black", fontsize=9, family="monospace",
                bbox={"facecolor": "white", "alpha": 0.7, "edgecolor": "none"})
    fig.savefig(path)
    plt.close(fig)
    return path


def sheet_path(folder: str | Path, scenario: str) -> Path:
    """Where a trial's contact sheet goes: beside its snapshots, DIR/<scenario>_sheet.png."""
    return Path(folder) / f"{scenario}_sheet.png"


def contact_sheet(paths: list[Path], out: str | Path, columns: int = 6, scale: float = 0.5) -> Path:
    """The snapshots `paths` (in time order) as one grid image, each scaled by `scale`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not paths:
        raise ValueError("contact sheet: no snapshots to lay out")
    images = [plt.imread(str(p)) for p in paths]
    h, w = images[0].shape[:2]
    rows = -(-len(images) // columns)
    cols = min(columns, len(images))
    fig = plt.figure(figsize=(cols * w * scale / 100, rows * h * scale / 100), dpi=100)
    for i, im in enumerate(images):
        ax = fig.add_axes([(i % cols) / cols, 1 - (i // cols + 1) / rows, 1 / cols, 1 / rows])
        ax.imshow(im)
        ax.axis("off")
    out = Path(out)
    fig.savefig(out)
    plt.close(fig)
    return out
