"""The supervisor's attempt tally: per attempt as well as per get-up, for the live system."""
from __future__ import annotations

from getup_core.rules import AttemptTally


def tally(*kinds: str) -> AttemptTally:
    """Events as the supervisor passes them; "penalty:N" is a removal with N attempts failed."""
    t = AttemptTally()
    for k in kinds:
        kind, _, failed = k.partition(":")
        t.event(kind, int(failed) if failed else None)
    return t


def test_a_retry_that_stood_still_counts_its_failed_first_attempt():
    t = tally("fall", "attempt", "stood", "fall", "attempt", "attempt", "stood")
    s = t.summary(open_fall=False)
    assert (s["attempts"], s["attempts_finished"], s["attempts_stood"]) == (3, 3, 2)
    assert s["per_attempt_rate"] == round(2 / 3, 4) and s["first_attempt_successes"] == 1


def test_a_removal_after_two_failed_attempts_counts_both_as_failed_and_not_the_one_it_cut_short():
    s = tally("fall", "attempt", "attempt", "penalty:2").summary(open_fall=False)
    assert (s["attempts_finished"], s["attempts_stood"], s["per_attempt_rate"]) == (2, 0, 0.0)
    # the referee counts attempt 2 failed when attempt 3 begins, and removes the robot in that step
    s = tally("fall", "attempt", "attempt", "attempt", "penalty:2").summary(open_fall=False)
    assert (s["attempts"], s["attempts_finished"], s["attempts_stood"]) == (3, 2, 0)
    s = tally("fall", "penalty:0").summary(open_fall=False)
    assert (s["attempts"], s["per_attempt_rate"]) == (0, None), "removed for not starting: no attempt"


def test_the_attempt_a_run_ended_in_counts_neither_way_the_ones_before_it_failed():
    t = tally("fall", "attempt", "stood", "fall", "attempt", "attempt")
    s = t.summary(open_fall=True)
    assert (s["attempts"], s["attempts_finished"], s["attempts_stood"]) == (3, 2, 1)
    assert s["per_attempt_rate"] == 0.5
    assert tally("fall").summary(open_fall=True)["per_attempt_rate"] is None, "down, no attempt yet"


def test_a_robot_that_stood_without_getting_up_adds_no_attempt():
    s = tally("fall", "stood", "fall", "attempt", "stood").summary(open_fall=False)
    assert (s["attempts"], s["attempts_stood"], s["per_attempt_rate"], s["first_attempt_successes"]) == (1, 1, 1.0, 1)
