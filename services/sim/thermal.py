"""Heat in the NAO's joint motors: a winding and a housing per motor, heated by the current.

Per motor, two thermal nodes (docs/robot-model.md has the derivation and the sources):

    C_w dT_w/dt = I^2 R(T_w) - (T_w - T_h) / R_wh          winding
    C_h dT_h/dt = (T_w - T_h) / R_wh - (T_h - T_a) / R_ha    housing, to the air inside the shell

- I is the motor current. A joint reaches its effort (torque at stiffness 1, at rest) with the
  motor's stall current, so I = |torque| / (effort x strength / I_stall): a worn joint needs more
  current for the same torque.
- R(T) = R_25 (1 + ALPHA_CU (T - 25 C)), copper. The same rise cuts the current, and so the torque,
  that full voltage can drive through a hot winding: `torque_factor` = R_25 / R(T_w).
- The motor's electrical figures come from the datasheet's no-load speed and stall torque at the
  NAO's 21.6 V battery (k_t = V / w_0, I_stall = stall / k_t, R_25 = V / I_stall).
- The thermal resistances are fitted to the datasheet's continuous torque: holding the
  continuous current forever brings the winding to WINDING_MAX_C at 25 C ambient in free air.
  They split WINDING_SHARE : (1 - WINDING_SHARE) between the two nodes; the time constants are
  those of coreless DC motors of the size. Inside the NAO's plastic shell the housing sheds its
  heat SHELL_FACTOR times worse than in free air (R_ha and its time constant scaled; the heat
  capacity is the motor's). All of these are assumptions: docs/robot-model.md has their
  sensitivity.

The NAO's firmware reports a computed joint temperature and softens hot joints by it: the
reported temperature here is the winding's, in whole degrees, and `heat_limit` is the firmware's
stiffness limit from it (hot from 70 C, over 30 % off when very hot, 0 when critical).
"""
from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from getup_core.joints import MOTORS

from .. import figures as F

BATTERY_V = 21.6  # V, the NAO's nominal battery voltage (NAO6 datasheet)
ALPHA_CU = 0.0039  # 1/K, copper's resistance coefficient
WINDING_MAX_C = 125.0  # C, the winding temperature the continuous rating is taken to reach (assumption)
RATING_AMBIENT_C = 25.0  # C, where the datasheet's continuous rating holds
WINDING_SHARE = 0.25  # R_wh / (R_wh + R_ha) in free air (assumption)
SHELL_FACTOR = 2.0  # the housing-to-air resistance inside the robot's shell, relative to free air (assumption)
# (winding, housing) thermal time constants R*C [s] per motor type (assumption: coreless DC motors
# of 16-22 mm have winding constants of 10-30 s and motor constants of 5-15 min)
TIME_CONSTANTS = {1: (25.0, 750.0), 2: (15.0, 500.0), 3: (15.0, 500.0)}

# The firmware's stiffness limit by reported temperature: (deg C, max stiffness), linear between.
HEAT_LIMIT_TABLE = ((70.0, 1.0), (90.0, 0.7), (110.0, 0.5), (120.0, 0.0))


_LIMIT_XS = np.array([t for t, _ in HEAT_LIMIT_TABLE])
_LIMIT_YS = np.array([s for _, s in HEAT_LIMIT_TABLE])


def heat_limit(temperature: np.ndarray) -> np.ndarray:
    """Maximum stiffness the firmware allows at a reported temperature (piecewise linear; 1 below
    the first threshold)."""
    return np.interp(temperature, _LIMIT_XS, _LIMIT_YS, left=1.0)


@dataclass(frozen=True)
class MotorFigures:
    """Electrical and thermal constants of the 25 motors (MOTORS order)."""

    i_stall: np.ndarray  # [A] at 25 C
    r25: np.ndarray  # [Ohm] terminal resistance at 25 C
    r_wh: np.ndarray  # [K/W] winding to housing
    r_ha: np.ndarray  # [K/W] housing to ambient
    c_w: np.ndarray  # [J/K] winding
    c_h: np.ndarray  # [J/K] housing

    @classmethod
    def nominal(cls) -> "MotorFigures":
        rows = [motor_figures(name) for name in MOTORS]
        return cls(*(np.array([r[k] for r in rows]) for k in range(6)))


def motor_figures(joint: str) -> tuple[float, float, float, float, float, float]:
    """(I_stall, R_25, R_wh, R_ha, C_w, C_h) of the motor driving `joint` (see the module docstring)."""
    mt = F.joint(joint)["motor"]["type"]
    m = F.figures()["actuators"]["motor_types"][f"type{mt}"]
    w0 = m["no_load_speed_rpm"] * 2.0 * np.pi / 60.0
    kt = BATTERY_V / w0  # V s/rad = N m/A
    i_stall = m["stall_torque"] / kt
    r25 = BATTERY_V / i_stall
    i_cont = m["continuous_torque_max"] / kt
    r_hot = r25 * (1.0 + ALPHA_CU * (WINDING_MAX_C - 25.0))
    r_total = (WINDING_MAX_C - RATING_AMBIENT_C) / (i_cont * i_cont * r_hot)
    r_wh, r_ha = WINDING_SHARE * r_total, (1.0 - WINDING_SHARE) * r_total
    tau_w, tau_h = TIME_CONSTANTS[mt]
    c_w, c_h = tau_w / r_wh, tau_h / r_ha  # the motor's heat capacities (free-air time constants)
    return i_stall, r25, r_wh, SHELL_FACTOR * r_ha, c_w, c_h


@numba.njit(cache=True)
def thermal_step(t_w, t_h, torque_sq, amps_per_nm_sq, r25, r_wh, r_ha, c_w, c_h, ambient, dt) -> None:
    """Advance both nodes in place by `dt` [s]; torque_sq: mean squared joint torque [N^2 m^2]."""
    for i in range(t_w.shape[0]):
        r = r25[i] * (1.0 + ALPHA_CU * (t_w[i] - 25.0))
        p = torque_sq[i] * amps_per_nm_sq[i] * r
        q_wh = (t_w[i] - t_h[i]) / r_wh[i]
        q_ha = (t_h[i] - ambient) / r_ha[i]
        t_w[i] += dt * (p - q_wh) / c_w[i]
        t_h[i] += dt * (q_wh - q_ha) / c_h[i]


class Thermal:
    """The winding and housing temperatures of the 25 motors, heated by their torques."""

    def __init__(self, figures: MotorFigures, amps_per_nm: np.ndarray, start: np.ndarray, ambient: float) -> None:
        self.m = figures
        self.ambient = float(ambient)
        self.winding = np.asarray(start, float).copy()
        self.housing = self.winding.copy()
        self._apn_sq = np.asarray(amps_per_nm, float) ** 2

    @property
    def reported(self) -> np.ndarray:
        """What the NAO's firmware reports: the winding's computed temperature."""
        return self.winding

    def torque_factor(self) -> np.ndarray:
        """Stall torque of the hot winding relative to its 25 C figure: R_25 / R(T_w)."""
        return 1.0 / (1.0 + ALPHA_CU * (self.winding - 25.0))

    def step(self, torque_sq: np.ndarray, dt: float) -> None:
        m = self.m
        thermal_step(self.winding, self.housing, np.asarray(torque_sq, float), self._apn_sq, m.r25, m.r_wh, m.r_ha,
                     m.c_w, m.c_h, self.ambient, dt)
