"""Joint compensation: threshold, cap, ramp, sign, which delayed request is used, prediction, mirroring."""
import math
from collections import deque

import numpy as np
import pytest

from getup_core.compensation import Compensator, Entry, lag
from getup_core.joints import INDEX, N_MOTORS

HYP = INDEX["LHipYawPitch"]
ENTRY = Entry("LHipYawPitch", 1.0, 10.0, (("LHipPitch", 1.0), ("RHipPitch", 0.5)))


def test_nothing_below_the_minimum_a_ramp_up_to_the_maximum_then_the_cap():
    assert ENTRY.correction(0.5) == 0.0
    assert ENTRY.correction(1.0) == 0.0
    assert ENTRY.correction(5.5) == pytest.approx(5.0)  # halfway up the ramp: half of max
    assert ENTRY.correction(10.0) == pytest.approx(10.0)
    assert ENTRY.correction(25.0) == pytest.approx(10.0)  # capped at max


def test_a_positive_range_ignores_negative_lags_and_a_negative_range_acts_on_them():
    assert ENTRY.correction(-8.0) == 0.0
    neg = Entry("LHipYawPitch", -1.0, -10.0, (("LHipPitch", 1.0),))
    assert neg.correction(-5.5) == pytest.approx(-5.0)
    assert neg.correction(8.0) == 0.0


def _history(values_deg):
    h = deque(maxlen=12)
    for v in values_deg:
        r = np.zeros(N_MOTORS)
        r[HYP] = math.radians(v)
        h.append(r)
    return h


def test_the_lag_compares_the_request_three_frames_back_with_the_measurement():
    h = _history([-30, -20, -10, 0])  # the newest request is 0, three back is -20
    q = np.zeros(N_MOTORS)
    q[HYP] = math.radians(-25.0)
    assert lag(h, q, "LHipYawPitch") == pytest.approx(5.0)  # -20 - (-25)
    assert lag(h, q, "LHipYawPitch", delay=1) == pytest.approx(25.0)
    assert lag(_history([0, 0]), q, "LHipYawPitch") is None


def test_the_offsets_land_on_the_targets_with_their_factors():
    c = Compensator()
    h = _history([-20, -20, -20])
    q = np.zeros(N_MOTORS)
    q[HYP] = math.radians(-40.0)  # lag 20: capped at 10
    off = c.step((ENTRY,), h, q)
    assert math.degrees(off[INDEX["LHipPitch"]]) == pytest.approx(10.0)
    assert math.degrees(off[INDEX["RHipPitch"]]) == pytest.approx(5.0)
    assert np.count_nonzero(off) == 2


def test_prediction_backs_off_when_the_joint_catches_up():
    e = (Entry("LHipYawPitch", 0.0, 30.0, (("LHipPitch", 1.0),), predict=True),)  # one keyframe's entries
    c = Compensator()
    h = _history([-20, -20, -20])
    q = np.zeros(N_MOTORS)
    q[HYP] = math.radians(-40.0)
    first = math.degrees(c.step(e, h, q)[INDEX["LHipPitch"]])
    q[HYP] = math.radians(-36.0)  # lag 20 -> 16: catching up, predicted 16 + 3 * (-4) = 4
    second = math.degrees(c.step(e, h, q)[INDEX["LHipPitch"]])
    assert first == pytest.approx(20.0)
    assert second == pytest.approx(4.0)


def test_mirroring_swaps_sides_and_keeps_the_shared_motor():
    m = ENTRY.mirrored()
    assert m.joint == "LHipYawPitch" and (m.min_deg, m.max_deg) == (1.0, 10.0)
    assert dict(m.targets) == {"RHipPitch": 1.0, "LHipPitch": 0.5}
    roll = Entry("LHipRoll", 2.0, 8.0, (("LAnkleRoll", 1.0), ("LAnklePitch", 0.5)))
    r = roll.mirrored()
    assert r.joint == "RHipRoll" and (r.min_deg, r.max_deg) == (-2.0, -8.0)  # a roll lag flips sign
    assert dict(r.targets) == {"RAnkleRoll": 1.0, "RAnklePitch": -0.5}
    assert r.mirrored() == roll
