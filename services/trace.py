"""A trial's frames as columns (figure 6.1, the setpoint and bound studies), filled by the runner
in-process or rebuilt from a bus recording (services/recording.py). Plain data: no simulator."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Trace:
    t: list = field(default_factory=list)
    pitch_imu: list = field(default_factory=list)
    pitch_true: list = field(default_factory=list)
    hyp_lag: list = field(default_factory=list)
    state: list = field(default_factory=list)
    keyframe: list = field(default_factory=list)
    motion: list = field(default_factory=list)
    keyframe_name: list = field(default_factory=list)
    attempt: list = field(default_factory=list)
    com_foot: list = field(default_factory=list)  # the controller's CoM_foot estimate [mm] (x, y), every frame
    com_foot_true: list = field(default_factory=list)  # the simulator's [mm], every frame
    setpoint: list = field(default_factory=list)  # the balancer's interpolated setpoint [mm] or (nan, nan)
    balance_out: list = field(default_factory=list)  # the balancer's output [deg] per axis (after smoothing)
    hip_comp: list = field(default_factory=list)  # compensation added to LHipPitch's target [deg]
    crossing: list = field(default_factory=list)  # "motion/keyframe: reason" where the torso was outside the bounds


def keyframe_ends(trace: Trace, t_end: float) -> list[tuple[int, str, bool, str]]:
    """(frame index, motion, mirrored, keyframe) at the last frame of every keyframe played while
    getting up, up to time t_end: where the next frame is another keyframe, motion or state."""
    def key(i):
        return (trace.motion[i], trace.keyframe_name[i]) if trace.state[i] == "getting_up" else None
    out = []
    for i in range(len(trace.t)):
        if trace.t[i] > t_end + 1e-6:
            break
        k = key(i)
        if k is not None and k[0] is not None and k[1] is not None and (i + 1 == len(trace.t) or key(i + 1) != k):
            out.append((i, k[0].replace(" (mirrored)", ""), k[0].endswith("(mirrored)"), k[1]))
    return out
