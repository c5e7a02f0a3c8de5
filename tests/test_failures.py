"""The failure classifier (getup_core/failures.py): each rule on a recorded failed attempt
(tests/data/failures, made by tools/record_failure_fixtures.py) and on synthetic frames."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from getup_core.failures import CLASSES, Record, classify, lags
from getup_core.joints import INDEX, N_MOTORS

DATA = Path(__file__).parent / "data" / "failures"
FIXTURES = sorted(DATA.glob("*.npz"))


def _load(path):
    d = np.load(path)
    recs = [Record(float(d["pitch"][k]), float(d["roll"][k]), float(d["height"][k]),
                   frozenset(x for x in str(d["contacts"][k]).split(",") if x), d["q"][k].astype(float),
                   d["request"][k].astype(float), d["stiffness"][k].astype(float),
                   str(d["motion"][k]) or None, str(d["keyframe"][k]) or None) for k in range(len(d["pitch"]))]
    return recs, str(d["outcome"]), str(d["expected"]), json.loads(str(d["spec"]))


def test_every_class_has_a_recorded_attempt():
    have = {_load(p)[2] for p in FIXTURES}
    assert have == set(CLASSES), f"missing: {set(CLASSES) - have}"


@pytest.mark.parametrize("path", FIXTURES, ids=[p.stem for p in FIXTURES])
def test_recorded_attempt_is_classified_as_recorded(path):
    recs, outcome, expected, spec = _load(path)
    assert classify(recs, outcome) == expected, spec


def _rec(pitch=0.0, roll=0.0, height=0.31, q=None, request=None, motion="back", keyframe="x", stiff=1.0):
    q = np.zeros(N_MOTORS) if q is None else q
    return Record(math.radians(pitch), math.radians(roll), height, frozenset({"l_ankle", "r_ankle"}), q,
                  q.copy() if request is None else request, np.full(N_MOTORS, stiff), motion, keyframe)


def test_lag_is_the_request_three_frames_earlier_minus_the_measured_angle():
    recs = []
    for k in range(10):
        req = np.zeros(N_MOTORS)
        req[0] = 0.1 * k
        recs.append(_rec(q=np.zeros(N_MOTORS), request=req))
    lag = lags(recs)
    assert lag[3, 0] == pytest.approx(0.0) and lag[9, 0] == pytest.approx(0.6)


def test_a_joint_that_moves_is_not_stuck_and_one_that_does_not_is():
    i = INDEX["RKneePitch"]
    moving, stuck = [], []
    for k in range(60):
        req = np.zeros(N_MOTORS)
        req[i] = math.radians(k)  # 60 deg in 0.6 s
        q_follow = req.copy()
        q_follow[i] = math.radians(max(0, k - 4))
        moving.append(_rec(q=q_follow, request=req, pitch=-80, height=0.1))
        stuck.append(_rec(q=np.zeros(N_MOTORS), request=req, pitch=-80, height=0.1))
    assert classify(moving, "aborted") == "other"
    assert classify(stuck, "aborted") == "stuck_joint"


@pytest.mark.parametrize("joint", ["LElbowRoll", "RShoulderRoll", "RWristYaw"])
@pytest.mark.parametrize("motion", ["front_fast", "back"])
def test_an_arm_held_by_the_body_is_no_stuck_joint(joint, motion):
    """The arm the robot lies on, the hand pressed on the ground, the arm under the trunk: held,
    not stuck (the attempt fails for another reason, or stands)."""
    i = INDEX[joint]
    recs = []
    for k in range(60):
        req = np.zeros(N_MOTORS)
        req[i] = -math.radians(k)  # asked to move 60 deg in 0.6 s; it stays
        recs.append(_rec(q=np.zeros(N_MOTORS), request=req, pitch=-80, height=0.1, motion=motion, keyframe="Splitt_15"))
    assert classify(recs, "aborted") == "other"


def test_backward_forward_and_side_endings():
    rose_and_fell_back = [_rec(pitch=p, height=0.15) for p in np.linspace(-90, -40, 30)] + [_rec(pitch=-60, height=0.1)]
    assert classify(rose_and_fell_back, "aborted") == "tipped_back"
    never_rose = [_rec(pitch=-90, height=0.08)] * 40
    assert classify(never_rose, "timeout") == "other"
    hyp = INDEX["LHipYawPitch"]
    forward = []
    for k in range(40):
        req = np.zeros(N_MOTORS)
        req[hyp] = math.radians(-50)
        q = np.zeros(N_MOTORS)
        q[hyp] = math.radians(-35)  # 15 deg open
        forward.append(_rec(pitch=100 - k, q=q, request=req, motion="front_fast", keyframe="PushingWithArmsFromGround_5"))
    assert classify(forward, "aborted") == "hip_lag"
    assert classify([_rec(roll=85, height=0.1)] * 10, "aborted") == "side_not_resolved"
    assert classify([_rec()] * 10, "fell_after_standing") == "residual_momentum"


def test_a_push_begun_before_the_torso_rose_is_not_risen_and_one_begun_after_is_other():
    """not_risen: PushingWithArmsFromGround began above 70 deg pitch and the attempt ended forwards;
    the same ending after a push begun at 65 deg names no mode (other)."""
    def attempt(push_start_pitch):
        rising = [_rec(pitch=p, motion="front_fast", keyframe="ArmPushing_4") for p in np.linspace(140, push_start_pitch, 20)]
        pushing = [_rec(pitch=p, motion="front_fast", keyframe="PushingWithArmsFromGround_5")
                   for p in np.linspace(push_start_pitch, 80, 20)]
        return rising + pushing
    assert classify(attempt(100), "aborted") == "not_risen"
    assert classify(attempt(65), "aborted") == "other"
    assert classify(attempt(100)[:20], "aborted") == "other"  # never reached the push


def test_an_arm_that_lagged_at_the_push_names_the_attempt_only_if_it_did_not_tip_back():
    """arm_not_forward is a front attempt whose shoulder stayed 30 deg or more behind its request
    for 0.1 s in ArmPushing; one that still rose and then tipped back out of the squat is tipped_back."""
    sh = INDEX["LShoulderPitch"]

    def attempt(end_pitches):
        recs = []
        for k in range(20):  # the push: the shoulder asked to 0 deg, still at 50
            q = np.zeros(N_MOTORS)
            q[sh] = math.radians(50)
            recs.append(_rec(pitch=120 - k, q=q, request=np.zeros(N_MOTORS), motion="front_fast", keyframe="ArmPushing_4"))
        recs += [_rec(pitch=p, motion="front_fast", keyframe="Sit_10") for p in end_pitches]
        return recs
    assert classify(attempt(np.linspace(100, 110, 10)), "aborted") == "arm_not_forward"
    assert classify(attempt(np.linspace(60, -50, 30)), "aborted") == "tipped_back"


def test_attempt_frames_name_each_failed_attempt_from_its_own_frames():
    """AttemptFrames (what campaigns and play use): the first attempt ends on its side, the second
    stands; only the first gets a class, and from its own frames, not the second's."""
    from types import SimpleNamespace

    from getup_core.failures import AttemptFrames
    from getup_core.messages import GroundTruth

    frames = AttemptFrames()
    for k in range(200):
        t = 0.01 * (k + 1)
        roll = 80.0 if t <= 1.0 else 0.0
        gt = GroundTruth(t, np.array([0.0, 0.0, 0.31]), np.array([0.0, 0.0, 0.0, 1.0]), 0.0, math.radians(roll),
                         np.zeros(3), ("l_ankle", "r_ankle"))
        q = np.zeros(N_MOTORS)
        frames.add(gt, SimpleNamespace(q=q), SimpleNamespace(angles=q, stiffness=np.ones(N_MOTORS)),
                   SimpleNamespace(motion="back", keyframe_name="x"))
    outcomes = [{"outcome": "aborted", "start": 0.01, "end": 1.0}, {"outcome": "stood", "start": 1.01, "end": 2.0}]
    named = frames.name(outcomes)
    assert named is outcomes
    assert outcomes[0]["failure_class"] == "side_not_resolved" and "failure_class" not in outcomes[1]
    assert len(frames.window(outcomes[0])) == 100 and len(frames.window(outcomes[1])) == 100
    # the same frames judged as one failed attempt end upright: not on its side
    assert frames.name([{"outcome": "fell", "start": 0.01, "end": 2.0}])[0]["failure_class"] != "side_not_resolved"
