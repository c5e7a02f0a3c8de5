"""getup_core/sides.py: the side a motion runs on over a series of attempts."""
from __future__ import annotations

from dataclasses import replace

from hypothesis import given, strategies as st

from getup_core.selection import spare_side
from getup_core.sides import SidePlan
from services import motion_loader
from tests.helpers import frame, hot_knees

MOTIONS = motion_loader.load_dir()


def _knees(right: float, left: float):
    return hot_knees(frame(pitch_deg=-90, feet=0), right, left)


def test_a_motion_the_situation_mirrors_spares_the_mirror_joint():
    """A one-sided situation runs its motion mirrored, and the mirrored motion leans on the mirror
    of the joint the motion names: with the right knee hot, a situation-mirrored back leans on the
    cool left knee already and must stay mirrored (flipping it would load the hot knee)."""
    back = MOTIONS["back"]
    hot_right = _knees(100, 60)
    for situation_mirrored in (True, False):
        plan = SidePlan()
        plan.decide(back, hot_right, situation_mirrored, attempt=1)
        assert plan.mirrored(back, situation_mirrored, attempt=1) is True
        assert plan.mirrored(back, situation_mirrored, attempt=2) is False  # the retry changes sides


def test_the_spared_side_holds_for_the_series():
    """The side a hot knee chose on the first attempt rules the whole series of attempts, even when
    the knees cool meanwhile."""
    back = MOTIONS["back"]
    plan = SidePlan()
    plan.decide(back, _knees(100, 60), False, attempt=1)
    plan.decide(back, _knees(40, 40), False, attempt=3)
    assert [plan.mirrored(back, False, a) for a in (1, 2, 3)] == [True, False, True]


@given(right=st.sampled_from([30.0, 75.0, 100.0]), left=st.sampled_from([30.0, 75.0, 100.0]),
       situation=st.booleans(), first=st.integers(1, 4), later=st.lists(st.integers(1, 6), max_size=4))
def test_the_first_decision_takes_the_spared_side_and_later_attempts_alternate_from_it(
        right, left, situation, first, later):
    """With a hot knee to spare, the deciding attempt runs on the side that spares it (the
    situation's side flipped when the knee it would lean on is the hot one), and every later
    attempt flips once per attempt from there; with none, the side follows the attempt count alone
    (even attempts mirrored). Later decisions in the series change nothing."""
    back = MOTIONS["back"]
    assert back.mirror == "alternate" and back.spare_when_hot == "RKneePitch"
    frame_ = _knees(right, left)
    plan = SidePlan()
    plan.decide(back, frame_, situation, first)
    joint = "LKneePitch" if situation else "RKneePitch"
    prefer = spare_side(frame_, joint)
    if prefer is None:  # nothing to spare: the alternation alone decides, from the plain side on attempt 1
        first, prefer = 1, False
    assert plan.mirrored(back, situation, first) == (situation != prefer)
    for attempt in later:
        plan.decide(back, _knees(left, right), not situation, attempt)  # ignored: already decided
        flips = (attempt - first) % 2 == 1
        assert plan.mirrored(back, situation, attempt) == ((situation != prefer) != flips)


@given(situation=st.booleans(), attempt=st.integers(1, 6))
def test_a_motion_without_alternation_or_spared_joint_keeps_the_situations_side(situation, attempt):
    m = replace(MOTIONS["back"], mirror="none", spare_when_hot=None)
    plan = SidePlan()
    plan.decide(m, _knees(100.0, 30.0), situation, attempt)
    assert plan.mirrored(m, situation, attempt) is situation
    assert plan.mirrored(m, situation, attempt + 1) is situation
