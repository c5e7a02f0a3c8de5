"""Synthetic data for core tests."""
import math

import numpy as np

from getup_core.joints import INDEX, N_MOTORS
from getup_core.messages import GroundTruth, SensorFrame


def frame(pitch_deg=0.0, roll_deg=0.0, q=None, feet=25.0, gyro=(0.0, 0.0, 0.0), t=0.0, n=0) -> SensorFrame:
    q = np.zeros(N_MOTORS) if q is None else np.asarray(q, float)
    return SensorFrame(frame=n, time=t, q=q, q_request=q.copy(), stiffness=np.ones(N_MOTORS),
                       torque=np.zeros(N_MOTORS), temperature=np.full(N_MOTORS, 30.0), gyro=np.array(gyro, float),
                       accel=np.array([0, 0, 9.81]), torso_pitch=math.radians(pitch_deg),
                       torso_roll=math.radians(roll_deg), fsr_left=np.full(4, feet / 8), fsr_right=np.full(4, feet / 8))


def hot_knees(f: SensorFrame, right: float, left: float) -> SensorFrame:
    """`f` with the knees reporting these temperatures [C] (what `spare_when_hot` reads)."""
    f.temperature[INDEX["RKneePitch"]], f.temperature[INDEX["LKneePitch"]] = right, left
    return f


FEET = ("l_ankle", "r_ankle")


def truth(t=0.0, height=0.31, pitch_deg=0.0, roll_deg=0.0, contacts=FEET, rate=0.0, n=0) -> GroundTruth:
    """The simulator's ground truth for one frame: a torso at `height` [m] with these angles [deg]
    and pitch rate [rad/s], touching the ground with `contacts`."""
    return GroundTruth(time=t, torso_position=np.array([0, 0, height]), torso_quaternion=np.array([0, 0, 0, 1.0]),
                       torso_pitch=math.radians(pitch_deg), torso_roll=math.radians(roll_deg), com=np.zeros(3),
                       contact_links=tuple(contacts), torso_angular_velocity=np.array([0.0, rate, 0.0]), frame=n)


def pose(**deg) -> np.ndarray:
    a = np.zeros(N_MOTORS)
    for k, v in deg.items():
        a[INDEX[k]] = math.radians(v)
    return a


STAND_LEGS = dict(LHipPitch=-23, LKneePitch=52, LAnklePitch=-29, RHipPitch=-23, RKneePitch=52, RAnklePitch=-29)
