"""The league's rules for a fallen robot, as a pure referee (MISSION §1).

- **spl2024** (current rules, since 2022): a fallen robot must start getting up within 5 s of
  coming to rest, else it is removed for 45 s; it may try at most 2 times (3 if another robot
  disturbed it while it was getting up); after the last failed attempt it is removed for 45 s.
- **spl2018** / **spl2017** (legacy rules): a fallen robot must stand within 20 s of its fall,
  else it is removed; the removal grows with the team's infractions: 45/55/65 s (2018) or
  45/50/55 s (2017), the last figure repeating.

The referee sees per robot and frame what a human referee sees (the simulator's ground truth,
through `Observation`) and what the controller says it is doing (getting up, its attempt
number), and returns events. Time is the robot's own clock in seconds (monotonic; the
supervisor makes it so across simulator resets). A robot stands once it has been upright on its
feet for `hold_s`. After a removal the supervisor asks the simulator to put the robot back
standing; the referee returns it to play when its removal ends.

`AttemptTally` counts the attempts of every get-up from the referee's events, per attempt as a
campaign counts them, for the live system's summary.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .messages import RefereeState, RobotReferee


@dataclass(frozen=True)
class Rules:
    name: str
    start_within_s: float | None  # must start getting up this soon after coming to rest
    stand_within_s: float | None  # must stand this soon after the fall
    max_attempts: int | None  # failed attempts allowed ...
    max_attempts_disturbed: int | None  # ... if it was disturbed while getting up
    penalties_s: tuple[float, ...]  # removal per team infraction (the last one repeats)
    hold_s: float = 1.0  # upright on its feet this long: it stands
    unrested_s: float = 2.0  # a fall that never comes to rest starts the start clock this long after the fall


RULES = {
    "spl2024": Rules("spl2024", start_within_s=5.0, stand_within_s=None, max_attempts=2, max_attempts_disturbed=3,
                     penalties_s=(45.0,)),
    "spl2018": Rules("spl2018", start_within_s=None, stand_within_s=20.0, max_attempts=None,
                     max_attempts_disturbed=None, penalties_s=(45.0, 55.0, 65.0)),
    "spl2017": Rules("spl2017", start_within_s=None, stand_within_s=20.0, max_attempts=None,
                     max_attempts_disturbed=None, penalties_s=(45.0, 50.0, 55.0)),
}


def get(name: str) -> Rules:
    if name not in RULES:
        raise ValueError(f"--rules {name!r}: choose from {', '.join(RULES)}")
    return RULES[name]


@dataclass(frozen=True)
class Observation:
    time: float  # the robot's time [s]
    fallen: bool  # truth: tilted past 45 deg or touching with more than the feet
    at_rest: bool  # truth: lying still
    upright: bool  # truth: upright on its feet (this frame)
    getting_up: bool  # the controller says it is getting up
    attempt: int  # the controller's attempt number
    gave_up: bool = False  # the controller asks for help (no more attempts coming)
    disturbed: bool = False  # something pushed the robot this frame


@dataclass(frozen=True)
class Event:
    kind: str  # messages.EVENT_KINDS
    time: float
    detail: str = ""
    penalty_s: float = 0.0


@dataclass
class RobotRecord:
    """The referee's book on one robot: its state and what the summary reports."""

    state: str = "playing"  # playing | fallen | getting_up | penalized
    t_fall: float | None = None
    t_rest: float | None = None
    t_start: float | None = None
    attempts: int = 0
    failed: int = 0
    disturbed: bool = False
    up_since: float | None = None
    penalized_until: float | None = None
    prev_getting_up: bool = False
    prev_attempt: int = 0
    falls: int = 0
    getups: int = 0  # falls after which it started getting up
    successes: int = 0
    times_to_start: list = field(default_factory=list)
    times_to_stand: list = field(default_factory=list)
    penalties: list = field(default_factory=list)  # (time, reason, seconds)

    def summary(self) -> dict:
        # `state` tells a fall still open when the summary is taken (fallen, or getting up) from a
        # failed one: such a fall counts in `falls` (and `getups`) but not yet in `successes`
        return {"falls": self.falls, "getups": self.getups, "successes": self.successes, "state": self.state,
                "times_to_start_s": [round(t, 2) for t in self.times_to_start],
                "times_to_stand_s": [round(t, 2) for t in self.times_to_stand],
                "penalties": [{"time": round(t, 2), "reason": r, "seconds": s} for t, r, s in self.penalties]}


class Referee:
    """One referee for a team of robots. `step(robot, obs)` -> events; `state(time)` for the bus."""

    def __init__(self, rules: Rules) -> None:
        self.rules = rules
        self.robots: dict[str, RobotRecord] = {}
        self.team_penalties = 0

    def record(self, robot: str) -> RobotRecord:
        return self.robots.setdefault(robot, RobotRecord())

    def _penalty(self, r: RobotRecord, t: float, reason: str) -> Event:
        seconds = self.rules.penalties_s[min(self.team_penalties, len(self.rules.penalties_s) - 1)]
        self.team_penalties += 1
        r.state = "penalized"
        r.penalized_until = t + seconds
        r.penalties.append((t, reason, seconds))
        return Event("penalty", t, reason, seconds)

    def step(self, robot: str, o: Observation) -> list[Event]:
        r = self.record(robot)
        rules = self.rules
        out: list[Event] = []
        new_attempt = o.getting_up and (not r.prev_getting_up or o.attempt != r.prev_attempt)
        r.prev_getting_up, r.prev_attempt = o.getting_up, o.attempt
        if r.state == "penalized":
            if o.time >= r.penalized_until:
                r.state = "playing"
                r.penalized_until = None
                r.up_since = None
                out.append(Event("returned", o.time, "removal over: put back standing"))
            return out
        if r.state == "playing":
            if o.fallen:
                r.state, r.t_fall, r.t_rest, r.t_start = "fallen", o.time, None, None
                r.attempts = r.failed = 0
                r.disturbed = False
                r.up_since = None
                r.falls += 1
                out.append(Event("fall", o.time))
            else:
                return out
        # fallen or getting up
        if o.at_rest and r.t_rest is None and r.t_start is None:
            r.t_rest = o.time
        if o.disturbed and not r.disturbed and r.state == "getting_up":
            r.disturbed = True
            out.append(Event("disturbed", o.time, "pushed while getting up"))
        if new_attempt:
            if r.attempts > 0:
                r.failed += 1
            r.attempts += 1
            if r.t_start is None:
                r.t_start = o.time
                r.getups += 1
                rest = r.t_rest if r.t_rest is not None else r.t_fall
                r.times_to_start.append(o.time - rest)
                out.append(Event("started", o.time, f"{o.time - rest:.2f} s after coming to rest"))
            r.state = "getting_up"
            out.append(Event("attempt", o.time, f"attempt {r.attempts}"))
        if o.gave_up and r.state == "getting_up" and r.failed < r.attempts:
            r.failed = r.attempts
        # standing?
        r.up_since = (r.up_since if r.up_since is not None else o.time) if o.upright else None
        if r.up_since is not None and o.time - r.up_since >= rules.hold_s - 1e-9:
            r.state = "playing"
            r.successes += 1
            if r.t_start is not None:
                r.times_to_stand.append(r.up_since - r.t_start)
            out.append(Event("stood", o.time, f"attempt {max(1, r.attempts)}"))
            return out
        # the rules
        allowed = rules.max_attempts_disturbed if r.disturbed else rules.max_attempts
        if allowed is not None and r.failed >= allowed:
            out.append(self._penalty(r, o.time, f"{r.failed} failed attempts (allowed {allowed})"))
            return out
        if rules.start_within_s is not None and r.t_start is None:
            clock = r.t_rest if r.t_rest is not None else r.t_fall + rules.unrested_s
            if o.time - clock > rules.start_within_s:
                out.append(self._penalty(r, o.time, f"did not start getting up within {rules.start_within_s:g} s"))
                return out
        if rules.stand_within_s is not None and o.time - r.t_fall > rules.stand_within_s:
            out.append(self._penalty(r, o.time, f"not standing {rules.stand_within_s:g} s after the fall"))
        return out

    def state(self, time: float) -> RefereeState:
        return RefereeState(time=time, rules=self.rules.name, team_penalties=self.team_penalties,
                            robots={k: RobotReferee(v.state, v.penalized_until, v.falls, len(v.penalties))
                                    for k, v in self.robots.items()})


@dataclass
class AttemptTally:
    """The attempts of every get-up, from the referee's events: what a campaign reports per
    attempt (a retry that hides a failed attempt is still a failure), for the live system.

    An attempt is `stood` when the referee saw the robot stand during it (ground truth) and failed
    when the controller began another one or the referee counted it failed at a removal. One the
    removal cut short (begun in the same step as the penalty), or the run ended in, counts
    neither way."""

    falls: list = field(default_factory=list)  # per fall: [attempts begun, the one that stood or None, not judged]

    def event(self, kind: str, failed: int | None = None) -> None:
        """A referee event; for a penalty, `failed`: the attempts the referee counted failed."""
        if kind == "fall":
            self.falls.append([0, None, 0])
        elif not self.falls:
            return
        elif kind == "attempt":
            self.falls[-1][0] += 1
        elif kind == "stood" and self.falls[-1][1] is None:
            self.falls[-1][1] = self.falls[-1][0]  # 0: it stood without getting up (no attempt to count)
        elif kind == "penalty" and self.falls[-1][1] is None and failed is not None:
            self.falls[-1][2] = max(0, self.falls[-1][0] - failed)

    def summary(self, open_fall: bool) -> dict:
        """`open_fall`: the run ended while the robot was still down or getting up; its last
        attempt is open, the ones before it in that fall failed."""
        begun = sum(n for n, _, _ in self.falls)
        unjudged = sum(u for _, _, u in self.falls)
        last = self.falls[-1] if self.falls else None
        if open_fall and last is not None and last[1] is None and last[0] and not last[2]:
            unjudged += 1
        finished = begun - unjudged
        stood = sum(1 for _, k, _ in self.falls if k)
        return {"attempts": begun, "attempts_finished": finished, "attempts_stood": stood,
                "per_attempt_rate": round(stood / finished, 4) if finished else None,
                "first_attempt_successes": sum(1 for _, k, _ in self.falls if k == 1)}
