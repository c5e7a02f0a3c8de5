"""The thesis's figure 6.1 panels over frames: torso pitch, HipYawPitch lag (and, once the
balancer exists, CoM_foot and its output), with keyframe boundaries marked."""
from __future__ import annotations

from pathlib import Path


def plot_trace(trace, path: str | Path, title: str = "") -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    frames = list(range(len(trace.t)))
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    ax = axes[0]
    ax.plot(frames, trace.pitch_imu, label="torso pitch (IMU fusion)", lw=1.2)
    ax.plot(frames, trace.pitch_true, label="torso pitch (ground truth)", lw=0.8, ls="--")
    ax.set_ylabel("pitch [deg]")
    ax.legend(loc="upper right", fontsize=8)
    axes[1].plot(frames, trace.hyp_lag, color="tab:red", lw=1.0)
    axes[1].set_ylabel("HipYawPitch lag [deg]\n(request 3 frames ago - measured)")
    axes[1].set_xlabel("frame (10 ms)")
    prev = None
    for i, (m, k) in enumerate(zip(trace.motion, trace.keyframe)):
        key = (m, k)
        if k is not None and key != prev:
            for a in axes:
                a.axvline(i, color="grey", lw=0.5, alpha=0.6)
            axes[0].text(i, axes[0].get_ylim()[1], str(k), fontsize=6, color="grey", va="top")
        prev = key
    for i, s in enumerate(trace.state):
        if s == "aborting" and (i == 0 or trace.state[i - 1] != "aborting"):
            for a in axes:
                a.axvline(i, color="red", lw=1.0)
    fig.suptitle(title or "get-up trace")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
