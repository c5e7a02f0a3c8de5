"""The engine's state machine on synthetic frames, and the whole loop in the simulator."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from getup_core import selection
from getup_core.engine import EngineConfig, GetUpEngine
from getup_core.joints import INDEX, N_MOTORS
from services import motion_loader
from tests.helpers import STAND_LEGS, frame, hot_knees, pose

MOTIONS = motion_loader.load_dir()
LIM = motion_loader.limits()


def engine(**kw):
    return GetUpEngine(MOTIONS, LIM, EngineConfig(**kw))


# ------------------------------------------------------------------ choosing what to do
@pytest.mark.parametrize("kw, situation, motion", [
    (dict(pitch_deg=2, q=pose(**STAND_LEGS)), "upright", "stand"),
    (dict(pitch_deg=10, q=pose(LKneePitch=120, RKneePitch=120, LHipPitch=-50, RHipPitch=-50)), "sitting", "sit_to_stand"),
    (dict(pitch_deg=-20, q=pose(LHipYawPitch=-65, LKneePitch=75, RKneePitch=75), feet=0), "split", "split_entry"),
    (dict(pitch_deg=0, roll_deg=88, feet=0), "side", "side_roll"),
    (dict(pitch_deg=92, feet=0, q=pose(LShoulderPitch=40, LShoulderRoll=-18, LElbowYaw=-60, LElbowRoll=-65,
                                          RShoulderPitch=90, RShoulderRoll=-14)), "prone_on_arm", "lying_on_arm"),
    (dict(pitch_deg=-90, feet=0, q=pose(LShoulderPitch=-100, RShoulderPitch=90)), "supine_arm_stretched", "arm_stretched_back"),
    (dict(pitch_deg=90, feet=0, q=pose(LShoulderPitch=-100, LShoulderRoll=15, RShoulderPitch=90, RShoulderRoll=-14)),
     "prone_arm_stretched", "arm_stretched"),
    (dict(pitch_deg=91, feet=0, q=pose(LShoulderPitch=90, RShoulderPitch=90, LShoulderRoll=14, RShoulderRoll=-14)), "prone", "front_fast"),
    (dict(pitch_deg=-89, feet=0, q=pose(LShoulderPitch=90, RShoulderPitch=90, LShoulderRoll=14, RShoulderRoll=-14)), "supine", "back"),
])
def test_state_choice_from_synthetic_frames(kw, situation, motion):
    c = selection.choose(frame(**kw), 1, [], set(MOTIONS))
    assert (c.situation, c.motion) == (situation, motion)


def test_side_and_arm_choices_mirror():
    assert selection.choose(frame(roll_deg=-88, feet=0), 1, [], set(MOTIONS)).mirrored is True
    assert selection.choose(frame(roll_deg=88, feet=0), 1, [], set(MOTIONS)).mirrored is False
    q = pose(RShoulderPitch=40, RShoulderRoll=18, RElbowYaw=60, RElbowRoll=65, LShoulderPitch=90, LShoulderRoll=14)
    c = selection.choose(frame(pitch_deg=92, feet=0, q=q), 1, [], set(MOTIONS))
    assert c.motion == "lying_on_arm" and c.mirrored


def test_front_after_a_failed_front_fast():
    f = frame(pitch_deg=91, feet=0, q=pose(LShoulderPitch=90, RShoulderPitch=90))
    assert selection.choose(f, 2, ["front_fast"], set(MOTIONS)).motion == "front"
    assert selection.choose(f, 3, ["front"], set(MOTIONS)).motion == "front_fast"


# ------------------------------------------------------------------ the state machine
def _settle_lying(e, pitch=-90.0, frames=30):
    out = None
    for k in range(frames):
        out = e.step(frame(pitch_deg=pitch, feet=0, t=k * 0.01, n=k))
    return out


def test_lying_robot_starts_a_get_up_once_at_rest():
    e = engine()
    req, st = e.step(frame(pitch_deg=-90, feet=0, gyro=(0, 1.0, 0)))
    assert st.state == "falling"
    req, st = _settle_lying(e)
    assert st.state == "getting_up" and st.motion == "back" and st.attempt == 1


def test_bad_frame_is_rejected_and_the_last_request_held():
    e = engine()
    good_req, _ = _settle_lying(e)
    bad = frame(pitch_deg=-90, feet=0)
    bad.q[3] = float("nan")
    req, st = e.step(bad)
    assert st.frame_errors == 1
    assert np.array_equal(req.angles, good_req.angles) and np.array_equal(req.stiffness, good_req.stiffness)
    bad = frame(pitch_deg=-90, feet=0)
    bad.gyro[0] = 1e6
    req, st = e.step(bad)
    assert st.frame_errors == 2 and np.array_equal(req.angles, good_req.angles)


_FIELDS = {"q": N_MOTORS, "gyro": 3, "accel": 3, "fsr_left": 4, "fsr_right": 4}
_EDGES = [b + e for b in (math.pi, -math.pi, 40.0, -40.0, 60.0, -60.0, -1.0, 100.0) for e in (-0.01, 0.0, 0.01)] + \
    [math.nan, math.inf, -math.inf]


def _check_both(name, i, value, pitch=None):
    f = frame(pitch_deg=-90, feet=5)
    getattr(f, name)[i % _FIELDS[name]] = value
    if pitch is not None:
        f.torso_pitch = pitch
    fast, slow = GetUpEngine.check_frame(f), GetUpEngine._frame_problem(f)
    assert fast == slow, (name, i, value, pitch)


def test_the_fast_frame_check_agrees_at_every_bound():
    """check_frame's one-comparison fast path must accept exactly what the slow path accepts."""
    for name in _FIELDS:
        for value in _EDGES:
            _check_both(name, 0, value)
    for pitch in (math.pi - 1e-3, math.pi + 1e-3, math.nan):
        _check_both("q", 0, 0.0, pitch)


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(sorted(_FIELDS)), st.integers(0, N_MOTORS - 1),
       st.floats(allow_nan=True, allow_infinity=True), st.floats(-4, 4))
def test_the_fast_frame_check_agrees_on_any_value(name, i, value, pitch):
    _check_both(name, i, value, pitch)


def test_a_frame_of_the_wrong_size_is_rejected_by_name():
    f = frame(pitch_deg=-90, feet=0)
    f.q = f.q[:-1]
    assert GetUpEngine.check_frame(f) == f"q has shape ({N_MOTORS - 1},), expected ({N_MOTORS},)"


def test_abort_goes_soft_with_the_head_away_and_retries():
    e = engine()
    _settle_lying(e, pitch=-90)
    # back's bounds forbid pitching forward past +10 deg while lying: a violent forward tip aborts
    req, st = e.step(frame(pitch_deg=60, feet=0, t=0.3, n=30))
    assert st.state == "aborting" and "pitch 60 >" in st.last_abort
    assert np.all(req.stiffness[2:] == pytest.approx(0.2))
    assert req.angles[INDEX["HeadPitch"]] == pytest.approx(math.radians(-25))  # falling forward: head back
    for k in range(199):
        req, st = e.step(frame(pitch_deg=-90, feet=0, t=0.31 + k * 0.01, n=31 + k))
    assert st.state == "aborting"
    req, st = e.step(frame(pitch_deg=-90, feet=0, t=2.3, n=230))
    assert st.state == "getting_up" and st.attempt == 2


def _abort_then_lie(e, n: int, lie_frames: int):
    """A violent forward tip (back's bounds forbid it while lying) aborts the running attempt; then
    the robot lies on its back for lie_frames frames. Returns (n, req, status) after the last."""
    n += 1
    req, st = e.step(frame(pitch_deg=60, feet=0, n=n))
    assert st.state == "aborting"
    for _ in range(lie_frames):
        n += 1
        req, st = e.step(frame(pitch_deg=-90, feet=0, n=n))
    return n, req, st


@pytest.mark.parametrize("right, left, expected", [
    (30, 30, None), (69, 40, None), (100, 75, True), (75, 100, False), (100, 96, None), (96, 100, None)])
def test_spare_side_mirrors_only_for_a_derated_knee_clearly_hotter_than_the_other(right, left, expected):
    assert selection.spare_side(hot_knees(frame(), right, left), "RKneePitch") is expected
    assert selection.spare_side(hot_knees(frame(), right, left), None) is None


@pytest.mark.parametrize("right, left, first", [
    (30, 30, "back"), (100, 75, "back (mirrored)"), (75, 100, "back"), (100, 97, "back")])
def test_the_back_spares_a_hot_right_knee_on_its_first_run_and_retries_on_the_other_side(right, left, first):
    """back (and from_split after it) alternates sides, so a knee too hot to pull its leg into the
    split is not asked again on the next attempt; with back.yaml's spare_when_hot: RKneePitch the
    first run is mirrored when the right knee is the hot one (the plain split pulls it)."""
    e = engine()
    for k in range(30):
        e.step(hot_knees(frame(pitch_deg=-90, feet=0, t=k * 0.01, n=k), right, left))
    n, motions = 30, []
    for attempt in range(1, 4):
        n += 1
        req, st = e.step(hot_knees(frame(pitch_deg=-90, feet=0, n=n), right, left))
        motions.append(st.motion)
        n, req, st = _abort_then_lie(e, n, 200)
    other = "back" if first == "back (mirrored)" else "back (mirrored)"
    assert motions == [first, other, first]


@pytest.mark.parametrize("right, left, first", [
    (30, 30, "front_slow"), (100, 75, "front_slow (mirrored)"), (75, 100, "front_slow")])
def test_the_slow_front_spares_a_hot_right_knee_on_its_first_run(right, left, first):
    """front_slow's right leg tucks under and straightens the pike (RightTuck_3, Pike_4), which a
    hot right knee cannot; with front_slow.yaml's spare_when_hot: RKneePitch the left leg does it
    when the right knee is the hot one, judged from the reported temperatures at the start."""
    e = GetUpEngine(MOTIONS, LIM, EngineConfig(), first_motion="front_slow")
    st = None
    for k in range(31):
        _, st = e.step(hot_knees(frame(pitch_deg=90, feet=0, t=k * 0.01, n=k), right, left))
        if st.motion is not None:
            break
    assert st.motion == first


def test_a_fall_from_standing_starts_a_new_series():
    """A fall from standing starts a new series of attempts: the attempt count, the failed motions
    and the sides kept (getup_core/sides.py) start afresh, so the knees are read again."""
    back = MOTIONS["back"]
    e = engine()
    e.sides.decide(back, hot_knees(frame(pitch_deg=-90, feet=0), 100, 60), False, attempt=1)
    e.status.state, e.status.attempt, e.failed = "standing", 2, ["front_fast"]
    e.step(frame(pitch_deg=-90, feet=0, n=1))
    assert e.status.state == "falling"
    assert (e.status.attempt, e.failed, e.sides.spare) == (0, [], {})


def test_a_robot_stood_up_out_of_help_starts_a_new_series():
    """After the last attempt the engine asks for help; once someone stands the robot up, that is a
    new series: attempt 1, no failed motions remembered, no side kept from the old series."""
    e = engine()
    _settle_lying(e, pitch=-90)
    n = 30
    for attempt in range(1, 5):
        n, req, st = _abort_then_lie(e, n, 201)
    assert st.state == "help" and e.failed and e.sides.spare
    req, st = e.step(frame(q=pose(**STAND_LEGS), n=n + 1))
    assert st.state != "help"
    assert (st.attempt, e.failed, set(e.sides.spare) <= {st.motion}) == (1, [], True)


def test_help_state_after_the_last_attempt_is_soft():
    e = engine()
    _settle_lying(e, pitch=-90)
    n = 30
    for attempt in range(1, 5):
        n, req, st = _abort_then_lie(e, n, 201)
    assert st.state == "help"
    assert np.all(req.stiffness <= 0.1 + 1e-9)


def test_residual_sway_after_standing_does_not_restart_a_get_up():
    e = engine()
    up = pose(**STAND_LEGS)
    for k in range(300):
        sway = 25.0 * math.sin(k * 0.2)  # large sway, but below the 45 deg fall threshold
        req, st = e.step(frame(pitch_deg=sway, q=up, n=k))
        assert st.state == "standing"
    req, st = e.step(frame(pitch_deg=60, q=up, n=301))
    assert st.state == "falling"


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-180, 180), st.floats(-90, 90), st.floats(-3, 3)), min_size=5, max_size=60),
       st.lists(st.floats(-2.2, 2.2), min_size=N_MOTORS, max_size=N_MOTORS))
def test_no_request_ever_leaves_the_joint_limits(seq, q):
    e = engine()
    for k, (p, r, w) in enumerate(seq):
        req, _ = e.step(frame(pitch_deg=p, roll_deg=r, q=np.array(q), gyro=(w, w, 0), feet=abs(w) * 10, n=k))
        assert LIM.violations(req.angles) == 0
        assert np.all((req.stiffness >= 0) & (req.stiffness <= 1))


# ------------------------------------------------------------------ defects a harder robot exposes
def test_a_robot_left_on_its_side_does_not_loop_for_ever_it_asks_for_help():
    """It used to loop side_roll -> settling -> standing -> falling: 63 motions in 60 s, attempt 1."""
    e = engine()
    states = set()
    for k in range(6000):  # 60 s on its side, at rest: no motion gets it off
        req, st = e.step(frame(roll_deg=88, feet=0, t=k * 0.01, n=k))
        states.add(st.state)
    assert st.state == "help"
    assert "standing" not in states and "settling" not in states
    assert len(e.log_motions) <= 3 * e.cfg.abort.max_attempts


def test_a_tilted_torso_on_unloaded_feet_is_never_reported_standing():
    """A motion that ends with the torso at 20 deg and no weight on the feet (held in the air) is
    not standing: settling needs loaded feet (it used to settle on pitch alone)."""
    for pitch in (20.0, -20.0):
        e = engine()
        knees = pose(LKneePitch=120, RKneePitch=120, LHipPitch=-50, RHipPitch=-50)
        for k in range(30):  # squatting on loaded feet: sit_to_stand
            req, st = e.step(frame(pitch_deg=5, q=knees, t=k * 0.01, n=k))
        assert st.motion == "sit_to_stand"
        seen = set()
        for k in range(30, 1500):
            req, st = e.step(frame(pitch_deg=pitch, q=pose(**STAND_LEGS), feet=0, t=k * 0.01, n=k))
            seen.add(st.state)
        assert "standing" not in seen and "settling" not in seen


def test_a_standing_robot_lifted_off_its_feet_is_lifted_not_standing():
    e = engine()
    up = pose(**STAND_LEGS)
    for k in range(50):
        req, st = e.step(frame(q=up, t=k * 0.01, n=k))
    assert st.state == "standing"
    for k in range(50, 120):
        req, st = e.step(frame(q=up, feet=0, t=k * 0.01, n=k))
    assert st.state == "lifted"
    req, st = e.step(frame(q=up, t=1.2, n=120))
    assert st.state == "standing"


def test_settling_eases_into_the_stand_pose_without_a_jump():
    """After a get-up the request used to jump 3.6 deg in LKneePitch and 0.35 in stiffness in one
    frame (the last keyframe's pose and stiffness to the stand motion's)."""
    e = engine()
    knees = pose(LKneePitch=120, RKneePitch=120, LHipPitch=-50, RHipPitch=-50)
    for k in range(30):
        e.step(frame(pitch_deg=5, q=knees, t=k * 0.01, n=k))
    reqs, states = [], []
    for k in range(30, 600):  # upright on loaded feet through the motion, settling and standing
        req, st = e.step(frame(pitch_deg=2, q=pose(**STAND_LEGS), t=k * 0.01, n=k))
        reqs.append(req)
        states.append(st.state)
    assert "settling" in states and states[-1] == "standing"
    k0 = states.index("settling")
    knee = INDEX["LKneePitch"]
    dq = max(abs(math.degrees(b.angles[knee] - a.angles[knee])) for a, b in zip(reqs[k0:], reqs[k0 + 1:]))
    ds = max(float(np.max(np.abs(b.stiffness - a.stiffness))) for a, b in zip(reqs[k0:], reqs[k0 + 1:]))
    assert dq < 0.5 and ds < 0.05, (dq, ds)
    stand = MOTIONS["stand"].keyframes()[-1]
    assert reqs[-1].angles[knee] == pytest.approx(stand.targets[knee])


def test_duplicated_frames_are_answered_with_the_last_request_and_lost_frames_are_caught_up():
    """The engine keeps to the robot's clock: a stale frame number gets the last request again;
    after lost frames the motion is where it would be had they arrived."""
    steady, gappy = engine(), engine()
    for k in range(30):
        r1, _ = steady.step(frame(pitch_deg=-90, feet=0, t=k * 0.01, n=k))
        r2, _ = gappy.step(frame(pitch_deg=-90, feet=0, t=k * 0.01, n=k))
    assert steady.status.state == "getting_up"
    again, st = gappy.step(frame(pitch_deg=-90, feet=0, t=0.29, n=29))  # duplicate
    assert st.stale_frames == 1 and np.array_equal(again.angles, r2.angles)
    for k in range(30, 45):
        r1, _ = steady.step(frame(pitch_deg=-90, feet=0, t=k * 0.01, n=k))
    r2, st = gappy.step(frame(pitch_deg=-90, feet=0, t=0.44, n=44))  # frames 30-43 lost
    assert st.lost_frames == 14
    assert np.allclose(r1.angles, r2.angles) and np.allclose(r1.stiffness, r2.stiffness)


def test_a_motion_that_ends_during_an_fsr_dip_settles_instead_of_starting_a_new_attempt():
    """At the end of sit_to_stand the feet read unloaded for a few frames (the robot rocks): the
    engine waits up to on_feet_grace_s for loaded feet before it calls the motion a failure."""
    e = GetUpEngine(MOTIONS, motion_loader.limits(), EngineConfig(), first_motion="sit_to_stand")
    sit = pose(LKneePitch=120, RKneePitch=120, LHipPitch=-50, RHipPitch=-50)
    n = 0
    e.step(frame(pitch_deg=10, q=sit, feet=0, n=n))  # not upright: falling ... at rest: the forced motion
    while e.status.state != "getting_up":
        n += 1
        e.step(frame(pitch_deg=10, q=sit, feet=0, n=n, t=n * 0.01))
    attempt = e.status.attempt
    end = n + sum(k.frames for k in MOTIONS["sit_to_stand"].keyframes())  # the motion's last frame
    while e.status.state == "getting_up" and n < 400:
        n += 1
        feet = 0.0 if end - 1 <= n <= end + 8 else 30.0  # unloaded for 10 frames around the end
        e.step(frame(pitch_deg=2, q=pose(**STAND_LEGS), feet=feet, n=n, t=n * 0.01))
    assert e.status.state == "settling", e.status
    assert e.status.attempt == attempt


@pytest.mark.parametrize("pitch, frames", [(-15.0, 80), (-5.0, 40)])
def test_from_split_rises_slower_while_the_trunk_still_leans_back(pitch, frames):
    """from_split's first keyframe takes 0.8 s when FromSplit starts with the trunk at or behind
    -12 deg (a weak sit-up, downhill: a slower rise adds less backward momentum), else 0.4 s."""
    e = GetUpEngine(MOTIONS, LIM, EngineConfig(), first_motion="from_split")
    names = []
    for k in range(300):
        _, st = e.step(frame(pitch_deg=pitch, feet=5, t=k * 0.01, n=k))
        if st.motion == "from_split":
            names.append(st.keyframe_name)
    assert "HalfSplitt_1" in names
    assert abs(names.count("HalfSplitt_0") - frames) <= 1
