"""The world around the robot: floor friction, slope, step edges, pushes.

The slope is made by tilting gravity, not the floor. The floor stays the plane z = 0, so a pose
can be put just above it without any geometry; the accelerometer and the ground truth both
use the tilted gravity, so physics and "true vertical" are those of a slope. `slope_dir_deg`
is relative to the robot: 0 means the robot's head points downhill, 180 uphill.

The bottle push is the thesis's tuning experiment (MISSION 3.6): a 520 g bottle on a string,
released at 80 degrees from the vertical, hits the torso at the bottom of its swing. With
string length L its speed there is v = sqrt(2 g L (1 - cos 80 deg)); a water bottle barely
bounces, so the impulse on the torso is taken as J = m v (a perfectly inelastic hit on a body
ten times heavier would give m v / 1.1; the difference is inside the string-length choice).
L = 0.5 m (a string about as long as the robot is tall) gives v = 2.85 m/s and J = 1.48 N s,
applied over 20 ms at the chest.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

G = 9.81

BOTTLE_MASS = 0.52  # kg
BOTTLE_RELEASE_DEG = 80.0
BOTTLE_STRING_M = 0.5
PUSH_DURATION = 0.02  # s
CHEST_OFFSET = np.array([0.0, 0.0, 0.05])  # where pushes hit, in the torso frame (chest height)


def bottle_impulse(string_length: float = BOTTLE_STRING_M, mass: float = BOTTLE_MASS,
                   release_deg: float = BOTTLE_RELEASE_DEG) -> float:
    """Impulse [N s] of the thesis's swinging bottle hitting the torso (see module docstring)."""
    v = math.sqrt(2.0 * G * string_length * (1.0 - math.cos(math.radians(release_deg))))
    return mass * v


@dataclass
class Push:
    """A horizontal impulse on the torso at `time`; `direction` 'front' hits the front (pushes
    the robot backwards), 'back' hits the back (pushes it forwards)."""

    time: float
    direction: str
    impulse: float = field(default_factory=bottle_impulse)
    duration: float = PUSH_DURATION

    def __post_init__(self) -> None:
        if self.direction not in ("front", "back"):
            raise ValueError(f"push direction {self.direction!r}: choose front or back")
        if not (self.impulse >= 0 and self.duration > 0):
            raise ValueError("push impulse must be >= 0 and duration > 0")


@dataclass
class World:
    friction: float = 0.7
    slope_deg: float = 0.0
    slope_dir_deg: float = 0.0  # relative to the robot's head direction; 0 = head downhill
    step_height: float = 0.0  # a step edge: the ground rises by this much ...
    step_distance: float = 0.3  # ... beyond this distance from the robot, in its head direction
    pushes: list[Push] = field(default_factory=list)

    def validate(self) -> None:
        if not math.isfinite(self.friction) or self.friction < 0:
            raise ValueError(f"friction {self.friction} must be a non-negative number")
        if not math.isfinite(self.slope_deg) or abs(self.slope_deg) > 10.0:
            raise ValueError(f"slope {self.slope_deg} deg is over the 10 deg limit")
        if not (0.0 <= self.step_height <= 0.05):
            raise ValueError(f"step height {self.step_height} m must be within 0..0.05 m")

    def gravity(self, head_heading: float) -> np.ndarray:
        """Gravity vector [m/s^2] in sim coordinates, given the world heading of the robot's head."""
        th = math.radians(self.slope_deg)
        down_dir = head_heading + math.radians(self.slope_dir_deg)
        horizontal = np.array([math.cos(down_dir), math.sin(down_dir), 0.0])
        return G * (math.sin(th) * horizontal - math.cos(th) * np.array([0.0, 0.0, 1.0]))
