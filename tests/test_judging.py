"""How trials are judged: the per-attempt judge (getup_core/judging.py) on synthetic ground truth and
on recorded trials, the standing criterion, the Wilson interval, the campaign summary."""
from types import SimpleNamespace

import pytest

from getup_core.judging import Judge, fallen, upright_on_feet
from services.evaluate import summarize, wilson
from tests.helpers import FEET, truth


def gt(height=0.31, pitch=0.0, roll=0.0, contacts=FEET):
    return truth(height=height, pitch_deg=pitch, roll_deg=roll, contacts=contacts)


@pytest.mark.parametrize("kw, ok", [
    ({}, True),
    (dict(height=0.27), False),
    (dict(pitch=16), False),
    (dict(roll=-16), False),
    (dict(contacts=("l_ankle", "r_ankle", "l_wrist")), False),  # a hand on the floor is not standing
    (dict(contacts=()), False),  # in the air is not standing
    (dict(contacts=("r_ankle",)), True),  # on one foot still counts
])
def test_standing_criterion_uses_ground_truth_only(kw, ok):
    assert upright_on_feet(gt(**kw)) is ok


def test_wilson_interval():
    lo, hi = wilson(50, 50)
    assert hi == 1.0 and lo == pytest.approx(0.9287, abs=1e-3)
    lo, hi = wilson(0, 20)
    assert lo == 0.0 and hi == pytest.approx(0.1611, abs=1e-3)
    lo, hi = wilson(10, 20)
    assert lo < 0.5 < hi and hi - 0.5 == pytest.approx(0.5 - lo, abs=1e-9)


def test_summary_counts_and_percentiles():
    rs = [{"success": True, "attempts": 1, "time_to_stand_s": 3.0, "time_to_start_s": 0.2, "failure": None, "limit_violations": 0},
          {"success": True, "attempts": 3, "time_to_stand_s": 9.0, "time_to_start_s": 0.3, "failure": None, "limit_violations": 0},
          {"success": False, "attempts": 4, "time_to_stand_s": None, "time_to_start_s": 0.4, "failure": "gave_up", "limit_violations": 0}]
    s = summarize(rs)
    assert s["trials"] == 3 and s["successes"] == 2 and s["success_within_2_attempts"] == 1
    assert s["time_to_stand_s"]["p50"] == pytest.approx(6.0) and s["failures"] == {"gave_up": 1}
    assert s["time_to_start_s"]["max"] == pytest.approx(0.4)


def gt_at(t, height=0.31, pitch=0.0, roll=0.0, contacts=FEET, rate=0.0):
    return truth(t, height, pitch, roll, contacts, rate)


LYING = dict(height=0.08, pitch=-90.0, contacts=("torso", "l_ankle"))


def status(state, attempt=1, motion="back"):
    return SimpleNamespace(state=state, attempt=attempt, motion=motion)


def feed(judge, script):
    """script: (seconds, truth kwargs, status) blocks, fed at 10 ms."""
    t = judge.time
    for seconds, kw, st in script:
        for _ in range(int(round(seconds / 0.01))):
            t = round(t + 0.01, 2)
            judge.step(gt_at(t, **kw), st)
    return judge


def test_an_attempt_that_stands_and_stays_up_is_stood():
    j = feed(Judge(), [(0.5, LYING, status("getting_up")), (1.0, dict(height=0.2, pitch=10, contacts=FEET), status("getting_up")),
                       (4.2, {}, status("settling"))])
    assert j.done and j.success
    assert [a["outcome"] for a in j.outcomes()] == ["stood"]
    assert j.time_to_stand() == pytest.approx(1.5, abs=0.02)


def test_a_fall_in_the_watch_after_the_hold_is_fell_after_standing():
    j = feed(Judge(), [(0.5, LYING, status("getting_up")), (1.5, {}, status("settling")),
                       (1.0, dict(height=0.1, pitch=80, contacts=("torso", "l_ankle")), status("standing"))])
    assert [a["outcome"] for a in j.outcomes()] == ["fell_after_standing"]
    assert not j.success


def test_an_abort_and_a_fall_and_a_timeout_are_told_apart():
    j = Judge()
    feed(j, [(0.5, LYING, status("getting_up", 1)), (0.2, LYING, status("aborting", 1)),
             (2.0, LYING, status("aborting", 1)), (1.0, LYING, status("getting_up", 2)),
             (0.5, LYING, status("getting_up", 3, "front_fast")), (25.0, LYING, status("getting_up", 3, "front_fast"))])
    assert j.done
    j.finish()
    assert [a["outcome"] for a in j.outcomes()] == ["aborted", "fell", "timeout"]
    assert j.outcomes()[2]["motion"] == "front_fast"


def test_a_robot_that_only_briefly_stands_has_not_reached_the_stand():
    j = feed(Judge(), [(0.5, LYING, status("getting_up")), (0.9, {}, status("settling")), (0.5, LYING, status("falling", 0))])
    assert [a["outcome"] for a in j.outcomes()] == ["fell"]


def test_a_stand_after_the_20_s_limit_does_not_make_the_trial_a_success():
    j = feed(Judge(), [(21.5, LYING, status("getting_up")), (4.5, {}, status("settling"))])
    j.finish()
    assert not j.success


def test_time_to_start_runs_from_rest_for_a_fall():
    j = Judge(start="falling")
    feed(j, [(0.5, dict(pitch=60, height=0.2, rate=3.0), status("falling", 0)),
             (0.3, dict(LYING, rate=0.1), status("falling", 0)), (0.2, LYING, status("getting_up"))])
    assert j.t_rest == pytest.approx(0.51, abs=0.02)
    assert j.time_to_start() == pytest.approx(0.29, abs=0.02)


def test_fallen_criterion_and_start_states():
    assert fallen(gt_at(0, pitch=50)) and fallen(gt_at(0, contacts=("torso",))) and not fallen(gt_at(0, pitch=30))
    with pytest.raises(ValueError):
        Judge(start="flying")


@pytest.fixture(scope="module")
def recorded():
    """Recorded trials in the simulator: a nominal back get-up, and the same with a push from behind
    2 s after it stood (inside the 3 s watch)."""
    from services.runner import run_trial
    from services.sim.factory import TrialSpec

    plain = run_trial(TrialSpec(scenario="back", seed=1000))
    t = plain["attempt_outcomes"][0]["stand_from"] + 2.0
    pushed = run_trial(TrialSpec(scenario="back", seed=1000, pushes=((t, "back", 6.0),)))
    return plain, pushed


def test_recorded_trials_get_their_outcomes(recorded):
    plain, pushed = recorded
    assert plain["success"] and [a["outcome"] for a in plain["attempt_outcomes"]] == ["stood"]
    first = pushed["attempt_outcomes"][0]
    assert first["outcome"] == "fell_after_standing" and first["failure_class"] == "residual_momentum"
    assert pushed["first_attempt_success"] is False
    assert len(pushed["attempt_outcomes"]) >= 2, "the robot got up again after the push: a new attempt"


def test_a_frame_belongs_to_an_attempt_from_its_start_to_its_end_inclusive():
    from getup_core.judging import in_attempt
    a = {"start": 0.31, "end": 3.93}
    assert in_attempt(0.31, a) and in_attempt(3.93, a) and in_attempt(2.0, a)
    assert not in_attempt(0.30, a) and not in_attempt(3.94, a)
