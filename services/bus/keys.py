"""Every key expression of the system, under one configurable prefix.

    <prefix>/nao/<robot>/sensors              simulator -> all       100 Hz  SensorFrame
    <prefix>/nao/<robot>/joint_request        controller -> sim      100 Hz  JointRequest
    <prefix>/nao/<robot>/getup/status         controller -> all      100 Hz  Status
    <prefix>/nao/<robot>/truth                simulator -> supervisor, monitor, evaluation (never the controller)
    <prefix>/nao/<robot>/supervisor/events    supervisor -> all      on event  SupervisorEvent
    <prefix>/nao/<robot>/sim/cmd              supervisor, up -> sim  on demand (reset, stand, push)
    <prefix>/nao/<robot>/sim/reset            queryable of the simulator (the bus proxy's reset)
    <prefix>/nao/<robot>/alive/<role>         liveliness tokens: sim, controller, supervisor, monitor
    <prefix>/referee/state                    supervisor -> all      2 Hz and on change  RefereeState
    <prefix>/stats/<role>[/<robot>]           queryable: a service's counters (dropped messages...)

The prefix (default empty) separates fields or test runs sharing one network; robot ids are
plain chunks ([a-z0-9_-]), so wildcards read naturally: `nao/*/sensors`, `nao/r1/**`.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

ROBOT_ID = re.compile(r"^[a-z0-9_-]{1,32}$")
ROLES = ("sim", "controller", "supervisor", "monitor")


def check_robot(robot: str) -> str:
    if not isinstance(robot, str) or not ROBOT_ID.match(robot):
        raise ValueError(f"robot id {robot!r}: use 1-32 characters of a-z, 0-9, _ and -")
    return robot


def check_prefix(prefix: str) -> str:
    if prefix and not re.match(r"^[A-Za-z0-9_-]+(/[A-Za-z0-9_-]+)*$", prefix):
        raise ValueError(f"key prefix {prefix!r}: use chunks of A-Z, a-z, 0-9, _ and - separated by /")
    return prefix


@dataclass(frozen=True)
class Keys:
    prefix: str = ""

    def __post_init__(self) -> None:
        check_prefix(self.prefix)

    def _k(self, rest: str) -> str:
        return f"{self.prefix}/{rest}" if self.prefix else rest

    def robot(self, robot: str, topic: str) -> str:
        return self._k(f"nao/{check_robot(robot)}/{topic}")

    def sensors(self, robot: str) -> str:
        return self.robot(robot, "sensors")

    def joint_request(self, robot: str) -> str:
        return self.robot(robot, "joint_request")

    def status(self, robot: str) -> str:
        return self.robot(robot, "getup/status")

    def truth(self, robot: str) -> str:
        return self.robot(robot, "truth")

    def events(self, robot: str) -> str:
        return self.robot(robot, "supervisor/events")

    def sim_cmd(self, robot: str) -> str:
        return self.robot(robot, "sim/cmd")

    def sim_reset(self, robot: str) -> str:
        return self.robot(robot, "sim/reset")

    def alive(self, robot: str, role: str) -> str:
        if role not in ROLES:
            raise ValueError(f"role {role!r}: choose from {', '.join(ROLES)}")
        return self.robot(robot, f"alive/{role}")

    def referee(self) -> str:
        return self._k("referee/state")

    def stats(self, role: str, robot: str | None = None) -> str:
        return self._k(f"stats/{role}" + (f"/{check_robot(robot)}" if robot else ""))

    def all_robots(self, topic: str) -> str:
        return self._k(f"nao/*/{topic}")

    def everything(self) -> str:
        return self._k("**")

    def split(self, key: str) -> tuple[str | None, str]:
        """(robot, topic) of a key under this prefix: ('r1', 'getup/status'), (None, 'referee/state')."""
        rest = key[len(self.prefix) + 1:] if self.prefix else key
        parts = rest.split("/")
        if len(parts) >= 3 and parts[0] == "nao":
            return parts[1], "/".join(parts[2:])
        return None, rest
