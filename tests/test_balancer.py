"""The balancer's arithmetic on synthetic inputs: boost shape, fixed I, rate limit, reset, mirroring."""
import math

import numpy as np
import pytest

from getup_core.balancer import DT, I_GAIN, Axis, Balance, Balancer, BalancerConfig, Boost
from getup_core.joints import INDEX

ANKLES = (("LAnklePitch", 1.0), ("RAnklePitch", 1.0), ("LHipPitch", 0.5))


def test_boost_is_zero_below_and_grows_with_the_error_to_its_cap():
    b = Boost(phi=15.0, theta=2.0, psi=1.0)
    assert b.gain(0.0) == 0.0
    assert b.gain(7.5) == pytest.approx(0.25)  # (7.5/15)^2
    assert b.gain(15.0) == pytest.approx(1.0)
    assert b.gain(60.0) == pytest.approx(1.0)  # capped at psi
    assert Boost(phi=0.0, theta=2.0, psi=3.0).gain(100.0) == 0.0  # phi 0: off


def test_positive_and_negative_errors_use_their_own_boost():
    ax = Axis(p=1.0, d=2.0, p_boost_max=5.0, d_boost_max=0.5, positive=Boost(10.0, 1.0, 4.0), negative=Boost(-40.0, 1.0, 4.0))
    kp, kd = ax.gains(20.0)  # 20/10 = 2
    assert (kp, kd) == pytest.approx((3.0, 2.5))  # d's boost capped at 0.5
    kp, kd = ax.gains(-20.0)  # 20/40 = 0.5
    assert (kp, kd) == pytest.approx((1.5, 2.5))


def _pure_p(p=1.0, joints=ANKLES):
    return Balance((0.0, 0.0), Axis(p=p, joints=joints))


def test_one_frame_is_the_formula_and_lands_on_the_listed_joints():
    cfg = BalancerConfig(smoothing=(1.0, 1.0), rate_deg=(100.0, 100.0))
    b = Balancer(cfg)
    off = b.step(_pure_p(p=2.0), np.zeros(2), np.array([10.0, 0.0]))
    u = (2.0 * 10.0 + I_GAIN * 10.0) * DT  # no D on the first frame
    assert b.out[0] == pytest.approx(u)
    assert math.degrees(off[INDEX["LAnklePitch"]]) == pytest.approx(u)
    assert math.degrees(off[INDEX["LHipPitch"]]) == pytest.approx(0.5 * u)
    assert off[INDEX["LKneePitch"]] == 0.0


def test_the_integral_gain_is_fixed_and_accumulates_the_error():
    cfg = BalancerConfig(smoothing=(1.0, 1.0), rate_deg=(100.0, 100.0))
    b = Balancer(cfg)
    bal = _pure_p(p=0.0)
    for _ in range(50):
        b.step(bal, np.zeros(2), np.array([4.0, 0.0]))
    assert b.integral[0] == pytest.approx(200.0)
    assert b.out[0] == pytest.approx(I_GAIN * 200.0 * DT)


def test_the_d_term_sees_the_change_relative_to_the_setpoint():
    cfg = BalancerConfig(smoothing=(1.0, 1.0), rate_deg=(100.0, 100.0))
    b = Balancer(cfg)
    bal = Balance((0.0, 0.0), Axis(d=1.0, joints=ANKLES))
    b.step(bal, np.array([0.0, 0.0]), np.array([5.0, 0.0]))
    b.step(bal, np.array([2.0, 0.0]), np.array([7.0, 0.0]))  # CoM and setpoint moved together: no D
    assert b.out[0] == pytest.approx(I_GAIN * 10.0 * DT)


def test_the_output_is_rate_limited():
    b = Balancer(BalancerConfig(smoothing=(1.0, 1.0), rate_deg=(1.0, 2.0)))
    bal = _pure_p(p=100.0)
    outs = []
    for _ in range(5):
        b.step(bal, np.zeros(2), np.array([80.0, 0.0]))
        outs.append(b.out[0])
    assert np.allclose(np.diff([0.0] + outs), 1.0)  # 80 deg asked for, 1 deg per frame given


def test_idle_frames_decay_the_output_and_reset_after_20_ms():
    b = Balancer()
    bal = _pure_p(p=2.0)
    for _ in range(30):
        b.step(bal, np.zeros(2), np.array([20.0, 0.0]))
    out = b.out[0]
    assert out > 0 and b.integral[0] > 0
    b.idle()
    b.idle()
    assert b.integral[0] > 0  # 20 ms: not yet
    assert 0 < b.out[0] < out  # decaying, not jumping
    b.idle()
    assert b.integral[0] == 0.0 and b.last_error is None
    for _ in range(200):
        off = b.idle()
    assert b.out[0] == 0.0 and not np.any(off)


def test_mirroring_flips_y_and_swaps_the_roll_boosts():
    bal = Balance((10.0, 5.0), Axis(p=1.0, joints=(("LAnklePitch", 1.0), ("LAnkleRoll", 0.5))),
                  Axis(p=1.0, positive=Boost(20.0, 2.0, 1.0), negative=Boost(-30.0, 2.0, 1.0), joints=(("LAnkleRoll", 1.0),)))
    m = bal.mirrored()
    assert m.setpoint == (10.0, -5.0)
    assert dict(m.pitch.joints) == {"RAnklePitch": 1.0, "RAnkleRoll": -0.5}
    assert dict(m.roll.joints) == {"RAnkleRoll": 1.0}
    assert m.roll.positive == bal.roll.negative and m.roll.negative == bal.roll.positive
    assert m.mirrored() == bal
