"""Which side a get-up motion runs on, plain or mirrored, over one series of attempts.

Three things decide it:
- the situation: a one-sided situation (lying on the right arm, on the left side) runs its motion
  mirrored (`selection.choose`);
- `spare_when_hot`: on a motion's first run in the series, the side that does not lean on a hot
  joint (`selection.spare_side`), remembered for the series;
- `mirror: alternate`: every even attempt flips the side, so a retry changes it, starting from
  the side the hot joint chose.

A series of attempts begins at a reboot, at a fall from standing, or when someone stands the robot
up out of `help`, and runs until the robot stands. One `SidePlan` lives per series: the engine
makes a new one at exactly those points, together with its attempt count and its list of failed
motions, so that the side a hot knee chose on attempt 1 still rules attempt 3, and a new fall
asks the temperatures again.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .joints import mirror_name
from .keyframes import Motion
from .messages import SensorFrame
from .selection import spare_side


def alternates(m: Motion, attempt: int) -> bool:
    """`mirror: alternate`: every even attempt runs mirrored (by the engine's attempt count)."""
    return m.mirror == "alternate" and attempt % 2 == 0


@dataclass
class SidePlan:
    """The sides chosen in one series of attempts: motion name -> flipped to spare a hot joint."""
    spare: dict[str, bool] = field(default_factory=dict)

    def decide(self, m: Motion, frame: SensorFrame, situation_mirrored: bool, attempt: int) -> None:
        """At a decision: on the motion's first run in this series, remember the side that spares
        its hot joint. A situation that mirrors the motion makes it lean on the mirror of the
        joint it names, so that mirror joint is the one asked."""
        if m.name in self.spare:
            return
        joint = m.spare_when_hot
        prefer = spare_side(frame, mirror_name(joint) if situation_mirrored and joint else joint)
        # stored relative to this attempt's alternation, so that `mirrored` gives `prefer` now and
        # alternates from it on later attempts
        self.spare[m.name] = False if prefer is None else prefer != alternates(m, attempt)

    def mirrored(self, m: Motion, mirror: bool, attempt: int) -> bool:
        """Whether motion `m` runs mirrored on this attempt: `mirror` (the situation's side, or the
        side of the motion it continues), flipped by the spared side and the alternation."""
        return mirror != (self.spare.get(m.name, False) != alternates(m, attempt))
