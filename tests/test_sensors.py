"""Sensor pieces: FSR split, IMU fusion against known motions, frame (de)serialisation."""
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from getup_core.imu_fusion import TiltEstimator, angles_from_up
from getup_core.messages import JointRequest, SensorFrame
from services.sim.sensors import fsr_box, fsr_split

FSR = np.array([[0.07, 0.03], [0.07, -0.023], [-0.03, 0.03], [-0.03, -0.019]])


@given(st.floats(-0.1, 0.15), st.floats(-0.05, 0.05), st.floats(0, 50))
def test_fsr_split_conserves_force(x, y, f):
    out = np.asarray(fsr_split([((x, y), f)], fsr_box(FSR)))
    assert out.sum() == pytest.approx(f, abs=1e-9)
    assert (out >= -1e-12).all()


def test_fsr_corner_loads_one_sensor():
    out = np.asarray(fsr_split([((0.07, 0.03), 10.0)], fsr_box(FSR)))
    assert out[0] == pytest.approx(10.0)


def test_angles_from_up_conventions():
    assert math.degrees(angles_from_up(np.array([0, 0, 1.0]))[0]) == pytest.approx(0)
    assert math.degrees(angles_from_up(np.array([-1.0, 0, 0]))[0]) == pytest.approx(90)  # prone
    assert math.degrees(angles_from_up(np.array([1.0, 0, 0]))[0]) == pytest.approx(-90)  # supine
    assert math.degrees(angles_from_up(np.array([0, 1.0, 0]))[1]) == pytest.approx(90)  # on the right side


def test_fusion_tracks_a_rotation_with_a_biased_gyro():
    est = TiltEstimator()
    est.reset(np.array([0, 0, 9.81]))
    rate = math.radians(45)  # pitch forward at 45 deg/s for 2 s -> 90 deg
    pitch = 0.0
    for _ in range(200):
        pitch += rate * 0.01
        up = np.array([-math.sin(pitch), 0.0, math.cos(pitch)])
        p, _ = est.update(np.array([0.0, rate + math.radians(0.5), 0.0]), 9.81 * up)
    assert math.degrees(p) == pytest.approx(90, abs=2)
    for _ in range(300):  # at rest, the bias does not make it drift away
        p, _ = est.update(np.array([0.0, math.radians(0.5), 0.0]), 9.81 * up)
    assert math.degrees(p) == pytest.approx(90, abs=1.5)


def test_sensor_frame_round_trip_and_errors():
    n = 25
    f = SensorFrame(1, 0.01, np.zeros(n), np.zeros(n), np.ones(n), np.zeros(n), np.full(n, 30.0),
                    np.zeros(3), np.array([0, 0, 9.81]), 0.1, -0.2, np.zeros(4), np.ones(4))
    g = SensorFrame.from_dict(f.to_dict())
    assert g.to_dict() == f.to_dict()
    d = f.to_dict()
    d["q"] = d["q"][:3]
    with pytest.raises(ValueError, match="'q'"):
        SensorFrame.from_dict(d)
    with pytest.raises(ValueError, match="missing field 'gyro'"):
        SensorFrame.from_dict({k: v for k, v in f.to_dict().items() if k != "gyro"})
    with pytest.raises(ValueError, match="non-finite"):
        JointRequest.from_dict({"angles": [float("nan")] * n, "stiffness": [1.0] * n})
