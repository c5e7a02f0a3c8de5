"""Judging a trial from ground truth, one record per frame: every attempt gets one outcome.

The judge is fed the simulator's ground truth (never the controller's opinion of itself) and
the controller's status, which it uses only to know where an attempt begins and whether the
engine aborted it. It knows nothing of Bullet, so the supervisor can run it on the bus.

Standing (`upright_on_feet`): torso height >= 0.28 m, |pitch| and |roll| <= 15 deg, and nothing
but the feet touching the ground. An attempt *reaches the stand* when that holds for 1.0 s.
The judge then keeps watching for 3 s: a fall in that time (the torso tilts past 45 deg, or
anything but the feet touches the ground) is a fall from leftover momentum.

Attempts. One begins whenever the engine enters `getting_up` from another state, or changes its
attempt number while getting up (a re-decision). It ends as

- `stood`: it reached the stand and stayed up through the watch;
- `fell_after_standing`: it reached the stand and fell during the watch;
- `aborted`: the engine aborted it (entered `aborting`) before it reached the stand;
- `fell`: another attempt began, or the engine gave up or re-handled a fall, before the stand;
- `timeout`: the trial's time ran out with the attempt still open.

A trial succeeds when an attempt `stood` whose stand began within 20 s of the first get-up
request. time_to_start: from the fallen robot at rest (ground truth: torso rate below 0.35 rad/s
and tilt above 45 deg for 10 frames) to the first request; time_to_stand: from that first request
to the start of the successful stand.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .messages import FRAME_SECONDS, GroundTruth

from . import falls
from .falls import FEET  # noqa: F401  (re-exported)
OUTCOMES = ("stood", "fell_after_standing", "aborted", "fell", "timeout")


@dataclass(frozen=True)
class JudgeConfig:
    hold_height: float = 0.28  # [m] torso above the floor
    hold_tilt_deg: float = 15.0
    hold_s: float = 1.0
    watch_s: float = 3.0  # keep watching this long after the hold
    fall_tilt_deg: float = 45.0  # a standing robot tilted past this has fallen
    stand_within_s: float = 20.0  # the successful stand must begin this soon after the first request
    rest_rate: float = 0.35  # [rad/s] the fallen torso is at rest below this ...
    rest_frames: int = 10  # ... for this many frames
    rest_tilt_deg: float = 45.0  # ... lying (tilted past this)
    rest_after_s: float = 0.35  # a fall is not at rest before this much trial time


def upright_on_feet(gt: GroundTruth, cfg: JudgeConfig = JudgeConfig()) -> bool:
    return falls.upright_on_feet(float(gt.torso_position[2]), gt.torso_pitch, gt.torso_roll, gt.contact_links,
                                 cfg.hold_height, cfg.hold_tilt_deg)


def fallen(gt: GroundTruth, cfg: JudgeConfig = JudgeConfig()) -> bool:
    """A robot that was standing has fallen: tilted past fall_tilt_deg, or touching with more than its feet."""
    return falls.fallen(gt.torso_pitch, gt.torso_roll, gt.contact_links, cfg.fall_tilt_deg)


@dataclass
class Attempt:
    number: int  # 1, 2, ... in the trial (the judge's own count)
    start: float  # [s] trial time of the first frame of the attempt
    motions: list[str] = field(default_factory=list)
    outcome: str | None = None
    end: float | None = None
    stand_from: float | None = None  # start of the 1 s hold, once reached

    @property
    def motion(self) -> str:
        return " -> ".join(self.motions) if self.motions else "-"

    def to_dict(self) -> dict:
        return {"motion": self.motion, "outcome": self.outcome, "start": round(self.start, 3),
                "end": None if self.end is None else round(self.end, 3),
                "stand_from": None if self.stand_from is None else round(self.stand_from, 3)}


def in_attempt(t: float, attempt: dict) -> bool:
    """Whether trial time `t` lies in `attempt` (an `outcomes()` entry; start and end inclusive,
    within their 3-decimal rounding): the one way frames are assigned to an attempt (the failure
    classifier's window, the tools' per-attempt figures)."""
    return attempt["start"] - 1e-6 <= t <= attempt["end"] + 1e-6


class Judge:
    """Feed `step(truth, status)` once per frame; `done` says when the trial is decided."""

    def __init__(self, cfg: JudgeConfig = JudgeConfig(), start: str = "lying") -> None:
        """start: 'lying' (already at rest when the trial begins), 'falling' (at rest once the
        truth says so) or 'standing' (nothing to get up from: one attempt from the first frame)."""
        if start not in ("lying", "falling", "standing"):
            raise ValueError(f"judge start {start!r}: choose lying, falling or standing")
        self.cfg = cfg
        self.attempts: list[Attempt] = []
        self.t_rest: float | None = None if start == "falling" else 0.0
        self.t_first: float | None = None
        self.time = 0.0
        self._rest_detector = falls.RestDetector(cfg.rest_rate, cfg.rest_frames, cfg.rest_tilt_deg)
        self._hold_from: float | None = None  # running upright-on-feet streak start
        self._prev_state: str | None = None
        self._prev_attempt: int | None = None
        self.success_attempt: Attempt | None = None
        self._standing_start = start == "standing"

    # ------------------------------------------------------------------ per frame
    def step(self, truth: GroundTruth, status) -> None:
        """truth: this frame's ground truth; status: the controller's (state, attempt, motion)."""
        self.time = truth.time
        self._rest(truth)
        if self._standing_start and not self.attempts:
            self.t_first = self.time - FRAME_SECONDS
            self.attempts.append(Attempt(1, self.time, ["stand"]))
        else:
            self._segment(status)
        cur = self.current
        up = upright_on_feet(truth, self.cfg)
        self._hold_from = (self._hold_from if self._hold_from is not None else truth.time - FRAME_SECONDS) if up else None
        if cur is None:
            return
        if cur.stand_from is None:
            if self._hold_from is not None and truth.time - self._hold_from >= self.cfg.hold_s - 1e-9:
                cur.stand_from = self._hold_from
        else:
            watched = truth.time - (cur.stand_from + self.cfg.hold_s)
            if fallen(truth, self.cfg):
                self._close(cur, "fell_after_standing")
            elif watched >= self.cfg.watch_s - 1e-9:
                self._close(cur, "stood")
                if self.success_attempt is None and self.t_first is not None \
                        and cur.stand_from - self.t_first <= self.cfg.stand_within_s + 1e-9:
                    self.success_attempt = cur

    def _rest(self, truth: GroundTruth) -> None:
        if self.t_rest is not None or truth.time <= self.cfg.rest_after_s:
            return
        w = float(np.linalg.norm(truth.torso_angular_velocity))
        if self._rest_detector.update(truth.time, w, truth.torso_pitch, truth.torso_roll, FRAME_SECONDS):
            self.t_rest = self._rest_detector.since

    def _segment(self, status) -> None:
        state, number, motion = status.state, status.attempt, status.motion
        cur = self.current
        begins = state == "getting_up" and (self._prev_state != "getting_up" or number != self._prev_attempt)
        if cur is not None:
            if state == "aborting" and cur.stand_from is None:
                self._close(cur, "aborted")
            elif (begins or state in ("help", "falling")) and cur.stand_from is None:
                self._close(cur, "fell")
            elif begins and cur.stand_from is not None:
                # a new get-up while the watch runs: the engine saw a fall the truth does not show
                # yet; the stand counts as a fall after standing (it re-handled the robot)
                self._close(cur, "fell_after_standing")
        if self.t_first is None and self.t_rest is not None and state == "getting_up":
            self.t_first = self.time - FRAME_SECONDS  # the first request went out with the last frame
        if begins:
            self.attempts.append(Attempt(len(self.attempts) + 1, self.time))
        cur = self.current
        if cur is not None and motion and state in ("getting_up", "settling") and (not cur.motions or cur.motions[-1] != motion):
            cur.motions.append(motion)
        self._prev_state, self._prev_attempt = state, number

    def _close(self, a: Attempt, outcome: str) -> None:
        a.outcome, a.end = outcome, self.time

    # ------------------------------------------------------------------ results
    @property
    def current(self) -> Attempt | None:
        """The open attempt, if any."""
        return self.attempts[-1] if self.attempts and self.attempts[-1].outcome is None else None

    @property
    def done(self) -> bool:
        """Decided: a successful attempt, or no stand can begin in time any more."""
        if self.success_attempt is not None:
            return True
        if self.t_first is None:
            return False
        cur = self.current
        limit = self.cfg.stand_within_s + self.cfg.hold_s
        if cur is not None and cur.stand_from is not None and cur.stand_from - self.t_first <= self.cfg.stand_within_s:
            limit = cur.stand_from - self.t_first + self.cfg.hold_s + self.cfg.watch_s  # let the watch finish
        return self.time - self.t_first > limit + 1e-9

    def finish(self) -> None:
        """The trial is over: an attempt still open timed out."""
        cur = self.current
        if cur is not None:
            self._close(cur, "timeout")

    @property
    def success(self) -> bool:
        return self.success_attempt is not None

    def time_to_start(self) -> float | None:
        if self.t_first is None or self.t_rest is None:
            return None
        return round(max(0.0, self.t_first - self.t_rest), 3)

    def time_to_stand(self) -> float | None:
        a = self.success_attempt
        return None if a is None or self.t_first is None else round(a.stand_from - self.t_first, 3)

    def outcomes(self) -> list[dict]:
        return [a.to_dict() for a in self.attempts]
