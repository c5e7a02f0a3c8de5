"""The NAO V5 figures (urdf/nao_v5_figures.yaml), loaded once, and the project's choices on top.

This module imports no pybullet: the controller side (motion loading, kinematics) reads the
robot from here without loading the simulator.

Everything the simulator knows about the physical robot comes from that file (a copy of the
sourced figures) plus the few choices made here, each with its reason. The URDF generator and
the actuator model both read from this module, so a figure is never written down twice.
"""
from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[1]
FIGURES_PATH = ROOT / "urdf" / "nao_v5_figures.yaml"
URDF_PATH = ROOT / "urdf" / "nao_v5.urdf"

# Effort (torque at stiffness 1, at rest, at 25 C): a fraction of the stall torque derived from the
# motor data (motor stall torque x reduction ratio), but never below NAOqi's own URDF effort. The
# fraction stands for what the datasheet figure leaves out: the gearbox's losses and the battery
# below the motor's rated voltage. The DC-motor torque/speed line in the actuator model then takes
# this torque down to zero at the derived no-load speed, so a joint is only this strong at rest.
# The head keeps 0.8; the arm and HipYawPitch fractions are identified against the thesis's real
# robots, the other leg joints' 0.8 was checked there and not moved (docs/calibration.md), all
# within the physical range in docs/robot-model.md.
EFFORT_FRACTION_OF_STALL = {"head": 0.8, "arm": 0.68, "leg": 0.8, "HipYawPitch": 0.7}

# The position servo's saturation error per joint class [deg]: the error at which the PD law's
# torque reaches the joint's full torque, so K = full torque / saturation error and a load L sags a
# joint by L / K. Bounded above by what B-Human measured (a standing NAO's leg motors draw over
# 1 A, about a third of the stall current, while the measured error is near or at 0: with 0.3 deg
# a third of the torque needs 0.1 deg, one encoder tick) and below by the encoder: a servo cannot
# act on less than its 12-bit resolution (0.088 deg). docs/robot-model.md has the derivation.
SERVO_SATURATION_ERROR_DEG = {"leg": 0.3, "arm": 0.3, "head": 0.3}

# Gripper (LHand/RHand) child links: the real hand joint moves 2 g fingers. The primitive model
# gives the joint a 2 g link and takes those 2 g from the wrist, so the total mass is unchanged.
GRIPPER_MASS = 0.002


@functools.lru_cache(maxsize=1)
def figures() -> dict[str, Any]:
    """The parsed figures file."""
    with open(FIGURES_PATH, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def joint_order() -> list[str]:
    """All 26 NAOqi joint names in NAOqi order (RHipYawPitch included)."""
    return list(figures()["meta"]["joint_order"])


def motor_order() -> list[str]:
    """The 25 motors: RHipYawPitch is driven by the LHipYawPitch motor."""
    return [j for j in joint_order() if j != "RHipYawPitch"]


def joint(name: str) -> dict[str, Any]:
    return figures()["joints"][name]


def base_name(name: str) -> str:
    """'LKneePitch' -> 'KneePitch'; 'HeadYaw' stays."""
    if name[0] in "LR" and name[1:] in figures()["actuators"]["joint_level"]:
        return name[1:]
    return name


def joint_level(name: str) -> dict[str, float]:
    """Derived joint-level motor figures for one joint (stall, continuous, no-load speed...)."""
    cols = figures()["actuators"]["joint_level"]["columns"]
    vals = figures()["actuators"]["joint_level"][base_name(name)]
    return dict(zip(cols, vals))


EFFORT_CLASSES = tuple(EFFORT_FRACTION_OF_STALL)


def effort_class(name: str) -> str:
    """The EFFORT_FRACTION_OF_STALL key of a joint: 'HipYawPitch', else its joint class."""
    return "HipYawPitch" if base_name(name) == "HipYawPitch" else joint_class(name)


def effort_fraction(name: str, override: dict[str, float] | None = None) -> float:
    """The fraction of the derived stall torque a joint has at stiffness 1 (EFFORT_FRACTION_OF_STALL,
    or `override`'s value for the joint's class: an identification scan, `--effort-fraction`)."""
    c = effort_class(name)
    return (override or {}).get(c, EFFORT_FRACTION_OF_STALL[c])


def effort(name: str, override: dict[str, float] | None = None) -> float:
    """Torque at stiffness 1 [N m]: max(NAOqi effort, effort_fraction x derived stall)."""
    jl = joint_level(name)
    return round(max(joint(name)["effort_urdf"], effort_fraction(name, override) * jl["stall_torque_Nm"]), 4)


def velocity_limit(name: str) -> float:
    """NAOqi's velocity limit [rad/s] (the hard cap of the servo)."""
    return float(joint(name)["velocity_limit"])


def no_load_speed(name: str) -> float:
    """Joint speed [rad/s] at which the DC motor's torque reaches zero (derived from the motor)."""
    return float(joint_level(name)["no_load_speed_rad_s"])


def joint_class(name: str) -> str:
    """'leg', 'arm' or 'head'."""
    b = base_name(name)
    if b.startswith(("Hip", "Knee", "Ankle")):
        return "leg"
    return "head" if b.startswith("Head") else "arm"


def servo_saturation_error(name: str) -> float:
    """[rad] see SERVO_SATURATION_ERROR_DEG."""
    return math.radians(SERVO_SATURATION_ERROR_DEG[joint_class(name)])


def pt2_lag(name: str) -> float | None:
    """Equivalent lag 2*D*T [s] of B-Human's PT2 fit for a leg joint, or None (no fit)."""
    table = figures()["actuators"]["joint_response_model"]
    row = table.get(name)
    return None if row is None else float(row[4])


def limits(name: str) -> tuple[float, float]:
    j = joint(name)
    return float(j["lower"]), float(j["upper"])


def deg(x: float) -> float:
    return math.degrees(x)
