"""Reading the monitor's MCAP recordings: one robot's frames back into a trace, and figure 6.1.

`nao-getup plot RECORDING [--robot r1] [--episode N]` draws figure 6.1 (pitch from the IMU and
the truth, CoM_foot with the truth and the setpoint, the balancer's output, the HipYawPitch lag
and its compensation) for one get-up of one robot, from the recorded bus traffic alone.

An episode is one fall and get-up of the robot: its lives in the simulator (frame numbers restart
when it is reset) cut at every fall after a stand, shown from 0.5 s before its first `getting_up`
frame to 1.5 s after its last. Episodes are numbered from 0 in recording order.
The HipYawPitch lag is computed as compensation computes it: the request of 3 frames back
(the request answering frame f-3) minus the angle measured in frame f.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from getup_core.compensation import DELAY_FRAMES
from getup_core.joints import INDEX

HYP = INDEX["LHipYawPitch"]


def read(path: str | Path, robot: str) -> list[dict]:
    """The robot's lives: per life a dict frame -> {sensors, truth, status, request}."""
    from mcap.reader import make_reader

    lives: list[dict] = []
    cur: dict = {}
    last = None
    base = f"/nao/{robot}/"  # after the deployment's prefix, if any
    with open(path, "rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages(log_time_order=True):
            if base not in channel.topic or channel.message_encoding != "json":
                continue  # another robot's, or the 3D scene (Foxglove's protobuf schema)
            kind = channel.topic.split(base, 1)[1]
            d = json.loads(message.data)
            frame = d.get("frame", -1)
            if kind == "sensors":
                if last is not None and frame < last:
                    lives.append(cur)
                    cur = {}
                last = frame
            if frame is None or frame < 0:
                continue
            cur.setdefault(frame, {})[kind] = d
    if cur:
        lives.append(cur)
    return lives


def episodes(life: dict) -> list[list[int]]:
    """A life's frames cut at every fall that follows a stand: one get-up per episode."""
    frames = sorted(f for f, v in life.items() if "sensors" in v)
    out, cur, prev = [], [], None
    for f in frames:
        state = (life[f].get("getup/status") or {}).get("state")
        if state == "falling" and prev in ("standing", "settling", "lifted") and cur:
            out.append(cur)
            cur = []
        cur.append(f)
        prev = state if state is not None else prev
    if cur:
        out.append(cur)
    return out


def trace_of(life: dict, frames: list[int], pad_before: float = 0.5, pad_after: float = 1.5):
    """A runner Trace of the get-up in these frames of a life, or None when it never got up."""
    from .trace import Trace

    up = [f for f in frames if (life[f].get("getup/status") or {}).get("state") == "getting_up"]
    if not up:
        return None
    lo, hi = up[0] - int(pad_before * 100), up[-1] + int(pad_after * 100)
    t = Trace()
    nan2 = (math.nan, math.nan)
    for f in frames:
        if not lo <= f <= hi:
            continue
        v = life[f]
        s, gt = v["sensors"], v.get("truth") or {}
        st = life.get(f - 1, {}).get("getup/status") or {}  # the status of the frame before: its request ran into f
        t.t.append(s["time"])
        t.pitch_imu.append(math.degrees(s["torso_pitch"]))
        t.pitch_true.append(math.degrees(gt["torso_pitch"]) if "torso_pitch" in gt else math.nan)
        old = life.get(f - DELAY_FRAMES, {}).get("joint_request")
        t.hyp_lag.append(math.degrees(old["angles"][HYP] - s["q"][HYP]) if old else 0.0)
        t.state.append(st.get("state"))
        t.keyframe.append(st.get("keyframe"))
        t.motion.append(st.get("motion"))
        t.keyframe_name.append(st.get("keyframe_name"))
        t.attempt.append(st.get("attempt"))
        t.com_foot.append(tuple(st["com_foot"]) if st.get("com_foot") else nan2)
        t.com_foot_true.append(tuple(gt["com_foot"]) if gt.get("com_foot") else nan2)
        t.setpoint.append(tuple(st["setpoint"]) if st.get("setpoint") else nan2)
        t.balance_out.append(tuple(st["balance_out"]) if st.get("balance_out") else (0.0, 0.0))
        t.hip_comp.append(st.get("hip_comp", 0.0))
        t.crossing.append(None)
    return t


def robots_in(path: str | Path) -> list[str]:
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    names = {c.topic.split("/")[2] for c in summary.channels.values() if c.topic.startswith("/nao/")}
    return sorted(names)


def plot(path: str | Path, out: str | Path, robot: str | None = None, episode: int | None = None) -> tuple[Path, str, int]:
    """Figure 6.1 of one get-up in a recording; returns (png, robot, episode). Raises ValueError."""
    from .plot import plot_traces

    if not Path(path).is_file():
        raise ValueError(f"{path}: no such recording")
    try:
        robots = robots_in(path)
    except Exception as e:
        raise ValueError(f"{path}: not an MCAP recording ({type(e).__name__})") from None
    if not robots:
        raise ValueError(f"{path}: no robot topics in the recording")
    robot = robot or robots[0]
    if robot not in robots:
        raise ValueError(f"--robot {robot!r}: the recording has {', '.join(robots)}")
    traces = []
    for life in read(path, robot):
        for frames in episodes(life):
            tr = trace_of(life, frames)
            if tr is not None:
                traces.append((len(traces), tr))
    if not traces:
        raise ValueError(f"{path}: robot {robot} never got up in the recording")
    if episode is None:
        episode, trace = traces[0]
    else:
        found = dict(traces)
        if episode not in found:
            raise ValueError(f"--episode {episode}: robot {robot} got up in episodes {', '.join(str(i) for i, _ in traces)}")
        trace = found[episode]
    png = plot_traces([(trace, f"{robot} episode {episode} (from the bus recording)")], out,
                      title=f"figure 6.1 from {Path(path).name}")
    return png, robot, episode
