"""Integration: front and back stand up in the simulator (fixed seed), judged by ground truth."""
import pytest

from services.runner import EngineOptions, run_trial
from services.sim.factory import TrialSpec


@pytest.mark.parametrize("scenario, max_time", [("front", 3.6), ("back", 4.0)])
def test_get_up_in_the_simulator(scenario, max_time):
    r = run_trial(TrialSpec(scenario=scenario, seed=7))
    assert r["success"], r
    assert r["attempts"] == 1 and r["aborts"] == []
    assert r["time_to_stand_s"] <= max_time
    assert r["limit_violations"] == 0
    assert r["final"]["contact_links"] == ["l_ankle", "r_ankle"]


def test_ablated_run_still_reports_honestly():
    r = run_trial(TrialSpec(scenario="back", seed=7), EngineOptions(ablate=("conditions",)))
    assert r["ablate"] == ["conditions"]
    assert isinstance(r["success"], bool) and r["limit_violations"] == 0


def test_a_lab_robot_stands_with_the_methods_and_fails_without_them():
    """Seed 9094 of `lab` (a HipYawPitch at 86 % on the project room's turf): the first attempt
    stands with the balancer, compensation and conditions, and fails without them (judged by
    ground truth)."""
    spec = TrialSpec(scenario="front", seed=9094, profile="lab")
    on = run_trial(spec, max_seconds=9.0)
    off = run_trial(spec, EngineOptions(ablate=("balancer", "compensation", "conditions")), max_seconds=9.0)
    assert on["attempt_outcomes"][0]["outcome"] == "stood", on["attempt_outcomes"]
    assert off["attempt_outcomes"][0]["outcome"] != "stood", off["attempt_outcomes"]
    assert off["attempt_outcomes"][0]["failure_class"] is not None


@pytest.mark.parametrize("seed, rescue", [(7107, "ArmPush_16"), (7101, "ReSwing_13c")])
def test_the_backs_rescues_lift_a_trunk_that_leans_back_on_a_downhill(seed, rescue):
    """Two `lab` robots on the 2.1 deg downhill (tuning seeds) whose trunk leans back: in 7107 it
    sits still after Splitt_15's wait and the elbows push it forward (ArmPush_16); in 7101 it rolls
    back onto weak elbows in ArmPushing_13 and the legs swing again (ReSwing_13c; docs/methods.md
    traces both rescues; the seeds were 7156 and 7100 at the 5 ms step). Both stand on the first attempt, judged by ground truth, and the rescue
    ran in it."""
    from services.trace import Trace

    spec = TrialSpec(scenario="back", seed=seed, profile="lab", slope_deg=2.1, slope_dir="downhill")
    trace = Trace()
    r = run_trial(spec, trace=trace, max_seconds=12.0)  # the rescue costs time: standing, 1 s hold, 3 s watched
    played = {kf for kf, a in zip(trace.keyframe_name, trace.attempt) if a == 1 and kf}
    assert rescue in played, sorted(played)
    assert r["attempt_outcomes"][0]["outcome"] == "stood", r["attempt_outcomes"]


def test_the_slow_front_tips_over_onto_the_seat_and_stands():
    """The thesis's slow Front (motions/front_slow.yaml, only by --first-motion): a `lab` robot
    (a tuning seed) pikes onto its head and feet, tips back over the feet onto its seat (the true
    torso pitch within 30 deg of upright once the arms go behind the back), sits up into the split and stands
    through FromSplit on the first attempt, judged by ground truth."""
    from services.trace import Trace

    trace = Trace()
    r = run_trial(TrialSpec(scenario="front", seed=7000, profile="lab"), EngineOptions(first_motion="front_slow"),
                  trace=trace, max_seconds=12.0)
    first = r["attempt_outcomes"][0]
    assert first["motion"] == "front_slow -> split_entry -> from_split" and first["outcome"] == "stood", r["attempt_outcomes"]
    played = [kf for kf, a in zip(trace.keyframe_name, trace.attempt) if a == 1 and kf]
    assert "TipOver_5" in played and "HalfSplitt_0" in played and "ArmsAroundLegs" not in played
    seated = [p for p, kf in zip(trace.pitch_true, trace.keyframe_name) if kf == "ArmsBehind_6"]
    assert seated and max(abs(p) for p in seated) < 30.0, "sitting upright before the sit-up"


def test_the_slow_fronts_arm_backup_brings_a_stretched_arm_around_the_legs_and_stands():
    """The thesis's arm backup of the slow Front: a `lab` robot that fell with its left arm
    stretched above its head (a tuning seed whose first attempt tipped back out of FromSplit
    without the backup) sits with that arm still up; the legs open, the arm goes around them
    behind the back, and the robot stands on its first attempt, judged by ground truth. A robot
    whose arms are where they should be never plays it (the front test above)."""
    from services.trace import Trace

    trace = Trace()
    r = run_trial(TrialSpec(scenario="front-arm-stretched", seed=7000, profile="lab"),
                  EngineOptions(first_motion="front_slow"), trace=trace, max_seconds=13.0)
    first = r["attempt_outcomes"][0]
    assert first["outcome"] == "stood", r["attempt_outcomes"]
    played = [kf for kf, a in zip(trace.keyframe_name, trace.attempt) if a == 1 and kf]
    assert "LegsFarAway" in played and "ArmsAroundLegs" in played
