"""The thesis's figure 6.1 over frames: torso pitch, CoM_foot with the balancer's setpoint, the
balancer's output, and the HipYawPitch lag with the compensation it drives, keyframe boundaries
marked; one column per trace (e.g. with and without the methods, side by side)."""
from __future__ import annotations

import math
from pathlib import Path


def _marks(axes, trace) -> None:
    prev = None
    for i, (m, k) in enumerate(zip(trace.motion, trace.keyframe)):
        key = (m, k)
        if k is not None and key != prev:
            for a in axes:
                a.axvline(i, color="grey", lw=0.4, alpha=0.5)
            axes[0].text(i, axes[0].get_ylim()[1], str(k), fontsize=5, color="grey", va="top")
        prev = key
    for i, s in enumerate(trace.state):
        if s == "aborting" and (i == 0 or trace.state[i - 1] != "aborting"):
            for a in axes:
                a.axvline(i, color="red", lw=1.0)


def _column(axes, trace, title: str) -> None:
    frames = list(range(len(trace.t)))
    ax = axes[0]
    ax.plot(frames, trace.pitch_imu, label="IMU fusion", lw=1.1)
    ax.plot(frames, trace.pitch_true, label="ground truth", lw=0.7, ls="--")
    ax.set_ylabel("torso pitch [deg]")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper right", fontsize=6)
    ax = axes[1]
    if trace.com_foot:
        ax.plot(frames, [c[0] for c in trace.com_foot], lw=1.0, label="CoM_foot x (controller)")
        ax.plot(frames, [c[0] for c in trace.com_foot_true], lw=0.6, ls="--", label="CoM_foot x (truth)")
        ax.plot(frames, [s[0] for s in trace.setpoint], lw=1.2, color="black", label="setpoint")
        ax.set_ylim(-150, 150)
    ax.set_ylabel("CoM_foot x [mm]")
    ax.legend(loc="upper right", fontsize=6)
    ax = axes[2]
    if trace.balance_out:
        ax.plot(frames, [b[0] for b in trace.balance_out], color="tab:green", lw=1.0, label="pitch axis")
        ax.plot(frames, [b[1] for b in trace.balance_out], color="tab:olive", lw=0.7, label="roll axis")
    ax.set_ylabel("balancer output [deg]")
    ax.legend(loc="upper right", fontsize=6)
    ax = axes[3]
    ax.plot(frames, trace.hyp_lag, color="tab:red", lw=1.0, label="HipYawPitch lag")
    if trace.hip_comp:
        ax.plot(frames, trace.hip_comp, color="tab:purple", lw=0.8, label="compensation on LHipPitch")
    ax.set_ylabel("[deg]")
    ax.set_xlabel("frame (10 ms)")
    ax.legend(loc="upper right", fontsize=6)
    _marks(axes, trace)


def plot_traces(traces: list[tuple[object, str]], path: str | Path, title: str = "") -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(4, len(traces), figsize=(6.5 * len(traces), 9), sharex="col", squeeze=False)
    for c, (trace, label) in enumerate(traces):
        _column(axes[:, c], trace, label)
    fig.suptitle(title or "get-up trace")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_trace(trace, path: str | Path, title: str = "") -> Path:
    return plot_traces([(trace, title or "get-up")], path, title)


__all__ = ["plot_trace", "plot_traces", "math"]
